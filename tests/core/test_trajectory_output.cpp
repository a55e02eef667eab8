// The H5MD trajectory (docs/h5md.md), read back with the HDF5 C API: layout, units, hard links,
// ids, times; bitwise reproducibility of a run; a run interrupted and resumed from its checkpoint
// writes bitwise the datasets of the uninterrupted run.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "rodbead/run.hpp"
#include "rodbead/scene.hpp"

namespace fs = std::filesystem;
using namespace rodbead;
using nlohmann::json;

namespace {

// ---------------------------------------------------------------- small HDF5 readers

struct H5 {
  hid_t id;
  herr_t (*close)(hid_t);
  H5(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~H5() {
    if (id >= 0)
      close(id);
  }
  H5(const H5&) = delete;
  operator hid_t() const { return id; }
};

bool exists(hid_t file, const std::string& path) {
  // Checks every prefix, as H5Lexists requires.
  std::string prefix;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty())
      continue;
    prefix += "/" + part;
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
  }
  return true;
}

std::vector<hsize_t> shape(hid_t file, const std::string& path) {
  H5 ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds < 0)
    return {};
  H5 space(H5Dget_space(ds), H5Sclose);
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

template <class T> std::vector<T> read(hid_t file, const std::string& path, hid_t memtype) {
  H5 ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds < 0)
    return {};
  H5 space(H5Dget_space(ds), H5Sclose);
  std::vector<T> values(H5Sget_simple_extent_npoints(space));
  if (!values.empty())
    H5Dread(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  return values;
}
std::vector<double> doubles(hid_t f, const std::string& p) {
  return read<double>(f, p, H5T_NATIVE_DOUBLE);
}
std::vector<std::int64_t> int64s(hid_t f, const std::string& p) {
  return read<std::int64_t>(f, p, H5T_NATIVE_INT64);
}
std::vector<std::int32_t> int32s(hid_t f, const std::string& p) {
  return read<std::int32_t>(f, p, H5T_NATIVE_INT32);
}

std::string string_attribute(hid_t file, const std::string& object, const std::string& name) {
  if (H5Aexists_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
    return "<absent>";
  H5 attr(H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  H5 type(H5Aget_type(attr), H5Tclose);
  if (H5Tget_class(type) != H5T_STRING)
    return "<not a string>";
  if (H5Tis_variable_str(type) > 0) {
    char* text = nullptr;
    H5 memtype(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memtype, H5T_VARIABLE);
    H5Aread(attr, memtype, &text);
    std::string out = text ? text : "";
    H5free_memory(text);
    return out;
  }
  std::string out(H5Tget_size(type), '\0');
  H5Aread(attr, type, out.data());
  while (!out.empty() && out.back() == '\0')
    out.pop_back();
  return out;
}

std::vector<int> int_attribute(hid_t file, const std::string& object, const std::string& name) {
  if (H5Aexists_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
    return {};
  H5 attr(H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  H5 space(H5Aget_space(attr), H5Sclose);
  std::vector<int> values(H5Sget_simple_extent_npoints(space));
  H5Aread(attr, H5T_NATIVE_INT, values.data());
  return values;
}

// The object's identity in the file (hard links to one object share it) and its times.
struct ObjectInfo {
  std::string address;
  unsigned refcount = 0;
  long long atime = 0, mtime = 0, ctime = 0, btime = 0;
};

ObjectInfo object_info(hid_t file, const std::string& path) {
  ObjectInfo out;
#if H5_VERSION_GE(1, 12, 0)
  H5O_info2_t info;
  if (H5Oget_info_by_name3(file, path.c_str(), &info, H5O_INFO_BASIC | H5O_INFO_TIME, H5P_DEFAULT) <
      0)
    return out;
  char* text = nullptr;
  H5Otoken_to_str(file, &info.token, &text);
  out.address = text ? text : "";
  H5free_memory(text);
#else
  H5O_info_t info;
  if (H5Oget_info_by_name2(file, path.c_str(), &info, H5O_INFO_BASIC | H5O_INFO_TIME, H5P_DEFAULT) <
      0)
    return out;
  out.address = std::to_string(info.addr);
#endif
  out.refcount = info.rc;
  out.atime = info.atime, out.mtime = info.mtime, out.ctime = info.ctime, out.btime = info.btime;
  return out;
}

// Every link path in the file (hard links to one object appear under each of their names).
#if H5_VERSION_GE(1, 12, 0)
herr_t collect(hid_t, const char* name, const H5L_info2_t*, void* data) {
#else
herr_t collect(hid_t, const char* name, const H5L_info_t*, void* data) {
#endif
  static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
  return 0;
}

std::vector<std::string> all_paths(hid_t file) {
  std::vector<std::string> paths;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, collect, &paths);
  return paths;
}

bool is_dataset(hid_t file, const std::string& path) {
  H5 obj(H5Oopen(file, path.c_str(), H5P_DEFAULT), H5Oclose);
  return obj >= 0 && H5Iget_type(obj) == H5I_DATASET;
}

// Raw bytes of a dataset in its file type, with its type and shape (so equal bytes mean equal
// datasets).
std::string dataset_bytes(hid_t file, const std::string& path) {
  H5 ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  H5 type(H5Dget_type(ds), H5Tclose);
  H5 space(H5Dget_space(ds), H5Sclose);
  const std::size_t size = H5Tget_size(type) * H5Sget_simple_extent_npoints(space);
  std::string bytes(size, '\0');
  if (size)
    H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
  std::ostringstream head;
  head << "class " << H5Tget_class(type) << " size " << H5Tget_size(type) << " shape";
  for (hsize_t d : shape(file, path))
    head << " " << d;
  return head.str() + "\n" + bytes;
}

// Every attribute of the object, name -> raw bytes.
herr_t collect_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  H5 attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  H5 type(H5Aget_type(attr), H5Tclose);
  H5 space(H5Aget_space(attr), H5Sclose);
  std::string bytes(H5Tget_size(type) * H5Sget_simple_extent_npoints(space), '\0');
  H5Aread(attr, type, bytes.data());
  (*static_cast<std::map<std::string, std::string>*>(data))[name] = bytes;
  return 0;
}

std::map<std::string, std::string> attributes(hid_t file, const std::string& path) {
  std::map<std::string, std::string> out;
  H5 obj(H5Oopen(file, path.c_str(), H5P_DEFAULT), H5Oclose);
  hsize_t index = 0;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &index, collect_attribute, &out);
  return out;
}

// path -> bytes for every dataset, and path + "@" + name -> bytes for every attribute.
std::map<std::string, std::string> contents(const std::string& filename) {
  std::map<std::string, std::string> out;
  H5 file(H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file < 0)
    return out;
  for (const auto& path : all_paths(file)) {
    if (is_dataset(file, path))
      out[path] = dataset_bytes(file, path);
    for (const auto& [name, bytes] : attributes(file, path))
      out[path + "@" + name] = bytes;
  }
  for (const auto& [name, bytes] : attributes(file, "/"))
    out["/@" + name] = bytes;
  return out;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Reports the first differing entries of two contents() maps; true when equal.
::testing::AssertionResult same_contents(const std::map<std::string, std::string>& a,
                                         const std::map<std::string, std::string>& b) {
  if (a.empty())
    return ::testing::AssertionFailure() << "first file is empty or unreadable";
  std::ostringstream diff;
  int differences = 0;
  for (const auto& [path, bytes] : a) {
    const auto other = b.find(path);
    if (other == b.end())
      diff << "  only in the first: " << path << "\n", ++differences;
    else if (other->second != bytes)
      diff << "  differs: " << path << "\n", ++differences;
  }
  for (const auto& [path, bytes] : b)
    if (!a.count(path))
      diff << "  only in the second: " << path << "\n", ++differences;
  if (differences)
    return ::testing::AssertionFailure() << differences << " differences:\n" << diff.str();
  return ::testing::AssertionSuccess();
}

// ---------------------------------------------------------------- scenes and runs

json scene(int rods, int beads, double duration = 0.004) {
  return {{"box", {{"L", 4}}},
          {"rods", {{"count", rods}}},
          {"beads", {{"count", beads}}},
          {"time", {{"duration", duration}, {"output_interval", 0.001}}}};
}

class Trajectory : public ::testing::Test {
public:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("rodbead_test_h5md_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `s` to completion into dir_/name; returns the file name.
  std::string run(const json& s, const std::string& name) {
    const Model m = build_model(s, name + ".json");
    RunOptions options;
    options.output = path(name);
    const RunSummary summary = run_simulation(m, options);
    EXPECT_TRUE(summary.complete);
    EXPECT_EQ(summary.frames, m.total_frames + 1);
    return options.output;
  }

  fs::path dir_;
};

} // namespace

// ---------------------------------------------------------------- layout

TEST_F(Trajectory, H5mdHeader) {
  const std::string out = run(scene(3, 20), "both.h5");
  H5 file(H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file, 0);
  EXPECT_EQ(int_attribute(file, "/h5md", "version"), (std::vector<int>{1, 1}));
  EXPECT_EQ(string_attribute(file, "/h5md/creator", "name"), "rodbead");
  EXPECT_NE(string_attribute(file, "/h5md/creator", "version"), "<absent>");
  EXPECT_NE(string_attribute(file, "/h5md/author", "name"), "<absent>");
  // The full scene, defaults filled in, is stored and parses back to the model's scene.
  const json stored = json::parse(string_attribute(file, "/parameters", "scene"), nullptr, false);
  ASSERT_FALSE(stored.is_discarded());
  EXPECT_EQ(stored, build_model(scene(3, 20), "x").scene);
}

TEST_F(Trajectory, SpeciesGroupsFollowTheScene) {
  struct Case {
    int rods, beads;
  };
  for (const Case c : {Case{3, 20}, Case{0, 20}, Case{3, 0}}) {
    SCOPED_TRACE("rods " + std::to_string(c.rods) + " beads " + std::to_string(c.beads));
    const std::string out = run(scene(c.rods, c.beads), std::string("r") + std::to_string(c.rods) +
                                                            "b" + std::to_string(c.beads) + ".h5");
    H5 file(H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(file, 0);
    EXPECT_EQ(exists(file, "/particles/rods"), c.rods > 0);
    EXPECT_EQ(exists(file, "/particles/beads"), c.beads > 0);
    EXPECT_EQ(exists(file, "/observables/polar_order/value"), c.rods > 0);
    EXPECT_TRUE(exists(file, "/observables/diagnostics/nan_count/value"));
  }
}

TEST_F(Trajectory, PositionShapeUnitsAndHardLinks) {
  const int rods = 3, beads = 20;
  const Model m = build_model(scene(rods, beads), "x");
  const std::string out = run(scene(rods, beads), "both.h5");
  H5 file(H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file, 0);
  const hsize_t T = hsize_t(m.total_frames + 1);
  EXPECT_EQ(T, 5u);
  for (const auto& [group, n] : {std::pair<std::string, hsize_t>{"/particles/rods", rods},
                                 std::pair<std::string, hsize_t>{"/particles/beads", beads}}) {
    SCOPED_TRACE(group);
    EXPECT_EQ(shape(file, group + "/position/value"), (std::vector<hsize_t>{T, n, 3}));
    EXPECT_EQ(string_attribute(file, group + "/position/value", "unit"), "mm");
    EXPECT_EQ(string_attribute(file, group + "/position/time", "unit"), "s");
    EXPECT_EQ(shape(file, group + "/position/step"), (std::vector<hsize_t>{T}));
    EXPECT_EQ(shape(file, group + "/position/time"), (std::vector<hsize_t>{T}));
    EXPECT_EQ(shape(file, group + "/velocity/value"), (std::vector<hsize_t>{T, n, 3}));
    EXPECT_EQ(string_attribute(file, group + "/velocity/value", "unit"), "mm s-1");
    EXPECT_EQ(shape(file, group + "/angular_velocity/value"), (std::vector<hsize_t>{T, n, 3}));
    EXPECT_EQ(shape(file, group + "/image/value"), (std::vector<hsize_t>{T, n, 3}));
    EXPECT_EQ(shape(file, group + "/box/edges/value"), (std::vector<hsize_t>{T, 3}));
    EXPECT_EQ(string_attribute(file, group + "/box/edges/value", "unit"), "mm");
    EXPECT_EQ(int_attribute(file, group + "/box", "dimension"), (std::vector<int>{3}));
    // box/edges/{step,time} are the very objects position/{step,time}, not copies.
    for (const char* series : {"step", "time"}) {
      const ObjectInfo position = object_info(file, group + "/position/" + series);
      const ObjectInfo edges = object_info(file, group + "/box/edges/" + series);
      ASSERT_FALSE(position.address.empty());
      EXPECT_EQ(edges.address, position.address) << series;
      EXPECT_GE(position.refcount, 2u) << series;
      for (const char* element : {"image", "velocity", "angular_velocity"})
        EXPECT_EQ(object_info(file, group + "/" + element + "/" + series).address, position.address)
            << element << "/" << series;
    }
    // Edges: (L, L, w) every frame.
    const auto edges = doubles(file, group + "/box/edges/value");
    ASSERT_EQ(edges.size(), 3 * T);
    for (hsize_t t = 0; t < T; ++t) {
      EXPECT_DOUBLE_EQ(edges[3 * t], m.box_length);
      EXPECT_DOUBLE_EQ(edges[3 * t + 1], m.box_length);
      EXPECT_DOUBLE_EQ(edges[3 * t + 2], m.gap);
    }
    // Wrapped x, y in [0, L).
    const auto position = doubles(file, group + "/position/value");
    for (std::size_t k = 0; k < position.size(); ++k)
      if (k % 3 < 2) {
        EXPECT_GE(position[k], 0.0);
        EXPECT_LT(position[k], m.box_length);
      }
  }
  // Only rods have an orientation: unit vectors.
  EXPECT_EQ(shape(file, "/particles/rods/orientation/value"), (std::vector<hsize_t>{T, 3, 3}));
  EXPECT_FALSE(exists(file, "/particles/beads/orientation"));
  const auto axis = doubles(file, "/particles/rods/orientation/value");
  for (std::size_t k = 0; k + 2 < axis.size(); k += 3)
    EXPECT_NEAR(axis[k] * axis[k] + axis[k + 1] * axis[k + 1] + axis[k + 2] * axis[k + 2], 1.0,
                1e-9);
  // The polar order: one value per frame, in [0, 1].
  EXPECT_EQ(shape(file, "/observables/polar_order/value"), (std::vector<hsize_t>{T}));
  for (double p : doubles(file, "/observables/polar_order/value")) {
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0 + 1e-12);
  }
}

TEST_F(Trajectory, IdsSpeciesAndTimes) {
  const int rods = 3, beads = 20;
  const Model m = build_model(scene(rods, beads), "x");
  const std::string out = run(scene(rods, beads), "both.h5");
  H5 file(H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file, 0);
  std::vector<std::int64_t> rod_ids(rods), bead_ids(beads);
  for (int i = 0; i < rods; ++i)
    rod_ids[i] = i;
  for (int i = 0; i < beads; ++i)
    bead_ids[i] = rods + i;
  EXPECT_EQ(int64s(file, "/particles/rods/id"), rod_ids);
  EXPECT_EQ(int64s(file, "/particles/beads/id"), bead_ids);
  EXPECT_EQ(int32s(file, "/particles/rods/species"), std::vector<std::int32_t>(rods, 0));
  EXPECT_EQ(int32s(file, "/particles/beads/species"), std::vector<std::int32_t>(beads, 1));
  EXPECT_EQ(string_attribute(file, "/particles/rods/mass", "unit"), "mg");
  EXPECT_EQ(string_attribute(file, "/particles/beads/radius", "unit"), "mm");
  for (const char* group :
       {"/particles/rods/position", "/particles/beads/position", "/observables/plate_height"}) {
    SCOPED_TRACE(group);
    const auto steps = int64s(file, std::string(group) + "/step");
    const auto times = doubles(file, std::string(group) + "/time");
    ASSERT_EQ(steps.size(), std::size_t(m.total_frames + 1));
    ASSERT_EQ(times.size(), steps.size());
    for (std::size_t t = 0; t < steps.size(); ++t) {
      EXPECT_EQ(steps[t], std::int64_t(t) * m.steps_per_frame) << t;
      EXPECT_EQ(times[t], double(steps[t]) * m.dt) << t; // exactly step * dt
    }
  }
  // The plate height at each frame is the base's z at that time.
  const auto times = doubles(file, "/observables/plate_height/time");
  const auto heights = doubles(file, "/observables/plate_height/value");
  ASSERT_EQ(heights.size(), times.size());
  for (std::size_t t = 0; t < times.size(); ++t)
    EXPECT_DOUBLE_EQ(heights[t], m.base_height(times[t]));
}

TEST_F(Trajectory, NoModificationTimesStored) {
  const std::string out = run(scene(3, 20), "both.h5");
  H5 file(H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file, 0);
  std::vector<std::string> paths = all_paths(file);
  paths.push_back("/");
  for (const auto& path : paths) {
    const ObjectInfo info = object_info(file, path);
    EXPECT_EQ(info.mtime, 0) << path;
    EXPECT_EQ(info.ctime, 0) << path;
    EXPECT_EQ(info.btime, 0) << path;
    EXPECT_EQ(info.atime, 0) << path;
  }
}

// ---------------------------------------------------------------- reproducibility

TEST_F(Trajectory, SameSceneAndSeedGiveBitwiseIdenticalFiles) {
  const json s = scene(3, 20, 0.006);
  const std::string a = run(s, "a.h5");
  // Cross a second boundary, so that any stored wall-clock time would differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const std::string b = run(s, "b.h5");
  const auto ca = contents(a), cb = contents(b);
  EXPECT_GT(ca.size(), 40u);
  EXPECT_TRUE(same_contents(ca, cb));
  const std::string fa = file_bytes(a), fb = file_bytes(b);
  EXPECT_GT(fa.size(), 0u);
  EXPECT_EQ(fa.size(), fb.size());
  EXPECT_TRUE(fa == fb) << "the two files differ byte for byte although their datasets agree";
}

TEST_F(Trajectory, DifferentSeedGivesDifferentPositions) {
  json s = scene(3, 20);
  const std::string a = run(s, "a.h5");
  s["seed"] = 2;
  const std::string b = run(s, "b.h5");
  H5 fa(H5Fopen(a.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  H5 fb(H5Fopen(b.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  for (const char* path : {"/particles/rods/position/value", "/particles/beads/position/value"}) {
    const auto pa = doubles(fa, path), pb = doubles(fb, path);
    ASSERT_EQ(pa.size(), pb.size());
    ASSERT_FALSE(pa.empty());
    EXPECT_NE(pa, pb) << path;
  }
}

// ---------------------------------------------------------------- checkpoint and restart

namespace {

// Rods, beads and noise over 10 frames (2000 steps = 10 plate periods): rods hit the plates, so
// the per-rod impact counters that key the noise advance before and after the interruptions.
json restart_scene() {
  json s = scene(4, 30, 0.01);
  s["noise"] = {{"eps", 0.05}, {"mode", "add"}};
  s["seed"] = 11;
  return s;
}

} // namespace

TEST_F(Trajectory, InterruptedRunLeavesPartialAndCheckpointOnly) {
  const Model m = build_model(restart_scene(), "restart.json");
  RunOptions options;
  options.output = path("out.h5");
  options.stop_after = 4;
  options.checkpoint_every = 1;
  const RunSummary summary = run_simulation(m, options);
  EXPECT_FALSE(summary.complete);
  EXPECT_EQ(summary.frames, 4);
  EXPECT_EQ(summary.steps, 3 * m.steps_per_frame); // frame 0 is the initial condition
  EXPECT_FALSE(fs::exists(path("out.h5")));
  EXPECT_TRUE(fs::exists(path("out.h5.partial")));
  EXPECT_TRUE(fs::exists(path("out.h5.ckpt")));
  EXPECT_FALSE(fs::exists(path("out.h5.ckpt.tmp")));
  // The partial file is readable and holds the frames written so far.
  H5 file(H5Fopen(path("out.h5.partial").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file, 0);
  EXPECT_EQ(shape(file, "/particles/rods/position/value"), (std::vector<hsize_t>{4, 4, 3}));
}

// Runs `s` into dir_/pieces.h5 in three pieces, interrupted after frames 2 and 6 and resumed
// from the checkpoints, and expects it to hold what the uninterrupted run `whole` holds.
void expect_resumed_run_is_bitwise(const Trajectory& t, const json& s, const std::string& whole) {
  const Model m = build_model(s, "restart.json");
  RunOptions options;
  options.output = t.path("pieces.h5");
  options.checkpoint_every = 1;
  options.stop_after = 3; // interrupted after frame 2
  EXPECT_FALSE(run_simulation(m, options).complete);
  options.resume = true;
  options.stop_after = 7; // interrupted again after frame 6
  options.checkpoint_every = 2;
  EXPECT_FALSE(run_simulation(m, options).complete);
  EXPECT_FALSE(fs::exists(t.path("pieces.h5")));
  options.stop_after = -1; // to the end
  const RunSummary last = run_simulation(m, options);
  EXPECT_TRUE(last.complete);
  EXPECT_EQ(last.frames, m.total_frames + 1);
  ASSERT_TRUE(fs::exists(t.path("pieces.h5")));
  EXPECT_FALSE(fs::exists(t.path("pieces.h5.partial")));
  EXPECT_FALSE(fs::exists(t.path("pieces.h5.ckpt")));
  const auto a = contents(whole), b = contents(t.path("pieces.h5"));
  EXPECT_GT(a.size(), 40u);
  EXPECT_TRUE(same_contents(a, b));
}

TEST_F(Trajectory, ResumedRunIsBitwiseTheUninterruptedRun) {
  const json s = restart_scene();
  const std::string whole = run(s, "whole.h5");
  expect_resumed_run_is_bitwise(*this, s, whole);
  // The scene is not trivial: rods have turned (noise and collisions) by the end.
  H5 file(H5Fopen(whole.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  const auto omega = doubles(file, "/particles/rods/angular_velocity/value");
  double largest = 0;
  for (std::size_t k = 2; k < omega.size(); k += 3)
    largest = std::max(largest, std::abs(omega[k]));
  EXPECT_GT(largest, 0.0);
}

TEST_F(Trajectory, ResumedRunWithImpactsInTimeIsBitwise) {
  // solver.late_impacts = "time_of_impact" redoes a rod's step from the state alone
  // (core/src/rod_impacts.hpp): a resumed run continues bitwise, noise kicks included.
  json s = restart_scene();
  s["solver"] = {{"late_impacts", "time_of_impact"}};
  const std::string whole = run(s, "whole.h5");
  expect_resumed_run_is_bitwise(*this, s, whole);
}

TEST_F(Trajectory, ResumedBedWithRidingBeadsIsBitwise) {
  // Beads resting on the vibrating base ride (core/src/neighbour_list.hpp) for half of every
  // period, and a run resumed from a checkpoint starts with no riders: frames every 3 ms over
  // 30 ms meet beads riding. The resting contact of a bead is solved by the riders' kernel
  // whether it rides or not, so that the resumed run continues bitwise by construction. (Before
  // that was so, a bead riding at a restart went once through the isolated-contact path, which
  // rounds differently; this scene, and a stepped probe of the L = 14 bed restarted at step 3000,
  // happened to give the same bits all the same.)
  json s = scene(0, 40, 0.03);
  s["time"]["output_interval"] = 0.003;
  const std::string whole = run(s, "whole.h5");
  expect_resumed_run_is_bitwise(*this, s, whole);
}

TEST_F(Trajectory, ResumeWithAnotherSceneIsRefused) {
  const Model m = build_model(restart_scene(), "restart.json");
  RunOptions options;
  options.output = path("out.h5");
  options.stop_after = 2;
  EXPECT_FALSE(run_simulation(m, options).complete);
  json other = restart_scene();
  other["seed"] = 12;
  options.resume = true;
  options.stop_after = -1;
  EXPECT_ANY_THROW(run_simulation(build_model(other, "other.json"), options));
  EXPECT_FALSE(fs::exists(path("out.h5")));
}
