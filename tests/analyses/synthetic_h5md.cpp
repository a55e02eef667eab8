// Writes synthetic trajectories in the layout of docs/h5md.md (see synthetic_h5md.hpp). Every
// time-dependent dataset is extendible along T with one frame per chunk, as the engine writes them.
#include "synthetic_h5md.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <stdexcept>

namespace rodbead::synthetic {
namespace {

using h5::Handle;

void check(herr_t status, const std::string& what) {
  if (status < 0)
    throw std::runtime_error("synthetic writer: " + what);
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type = h5::type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  Handle space = h5::space_handle(H5Screate(H5S_SCALAR));
  Handle attribute = h5::attribute_handle(
      H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  const char* text = value.c_str();
  check(H5Awrite(attribute.get(), type.get(), &text), "attribute " + name);
}

template <typename T>
void write_numeric_attribute(hid_t object, const std::string& name, hid_t type,
                             const std::vector<T>& values) {
  const hsize_t count = values.size();
  Handle space = h5::space_handle(H5Screate_simple(1, &count, nullptr));
  Handle attribute = h5::attribute_handle(
      H5Acreate2(object, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  check(H5Awrite(attribute.get(), type, values.data()), "attribute " + name);
}

Handle open_group(hid_t file, const std::string& path) {
  h5::ensure_groups(file, path);
  return h5::group_handle(H5Gopen2(file, path.c_str(), H5P_DEFAULT));
}

template <typename T>
void write_fixed(hid_t file, const std::string& path, hid_t type, const std::vector<T>& values) {
  const hsize_t count = values.size();
  Handle space = h5::space_handle(H5Screate_simple(1, &count, nullptr));
  Handle dcpl = h5::untracked_dataset_plist();
  Handle dataset = h5::dataset_handle(
      H5Dcreate2(file, path.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  check(H5Dwrite(dataset.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path);
}

// An empty [0][inner...] dataset, unlimited along T, chunked one frame (or 256 scalars) at a time.
void create_extendible(hid_t file, const std::string& path, hid_t type,
                       const std::vector<hsize_t>& inner, int deflate_level) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{inner.empty() ? 256u : 1u};
  for (hsize_t d : inner) {
    dims.push_back(d);
    max.push_back(d);
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  Handle space = h5::space_handle(H5Screate_simple(dims.size(), dims.data(), max.data()));
  Handle dcpl = h5::untracked_dataset_plist();
  H5Pset_chunk(dcpl.get(), chunk.size(), chunk.data());
  if (deflate_level > 0)
    H5Pset_deflate(dcpl.get(), deflate_level);
  Handle dataset = h5::dataset_handle(
      H5Dcreate2(file, path.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!dataset.valid())
    throw std::runtime_error("synthetic writer: cannot create " + path);
}

// Writes one frame's slab [frame][inner...] after growing the dataset by one frame.
void append(hid_t file, const std::string& path, hid_t type, std::size_t frame, const void* data) {
  Handle dataset = h5::dataset_handle(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  std::vector<hsize_t> dims = h5::dataset_dims(dataset.get());
  dims[0] = frame + 1;
  check(H5Dset_extent(dataset.get(), dims.data()), "extend " + path);
  Handle file_space = h5::space_handle(H5Dget_space(dataset.get()));
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = frame;
  count[0] = 1;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                      nullptr);
  Handle memory_space = h5::space_handle(H5Screate_simple(count.size(), count.data(), nullptr));
  check(H5Dwrite(dataset.get(), type, memory_space.get(), file_space.get(), H5P_DEFAULT, data),
        "write " + path);
}

void create_species(hid_t file, const std::string& group, std::size_t count, bool rods,
                    const SyntheticHeader& header) {
  const int z = header.deflate_level;
  Handle box = open_group(file, group + "/box");
  write_numeric_attribute<int>(box.get(), "dimension", H5T_NATIVE_INT, {3});
  write_string_attribute(box.get(), "boundary", "[\"periodic\",\"periodic\",\"none\"]");
  open_group(file, group + "/position");
  create_extendible(file, group + "/position/step", H5T_NATIVE_INT64, {}, 0);
  create_extendible(file, group + "/position/time", H5T_NATIVE_DOUBLE, {}, 0);
  std::vector<std::string> per_particle{"position", "image", "velocity", "angular_velocity"};
  if (rods)
    per_particle.push_back("orientation");
  for (const auto& name : per_particle) {
    open_group(file, group + "/" + name);
    create_extendible(file, group + "/" + name + "/value",
                      name == "image" ? H5T_NATIVE_INT32 : H5T_NATIVE_DOUBLE, {count, 3}, z);
  }
  open_group(file, group + "/box/edges");
  create_extendible(file, group + "/box/edges/value", H5T_NATIVE_DOUBLE, {3}, 0);
  per_particle.push_back("box/edges");
  for (const auto& name : per_particle) {
    if (name == "position")
      continue;
    for (const char* link : {"/step", "/time"})
      check(H5Lcreate_hard(file, (group + "/position" + link).c_str(), file,
                           (group + "/" + name + link).c_str(), H5P_DEFAULT, H5P_DEFAULT),
            "hard link " + name);
  }
  const std::size_t first_id = rods ? 0 : header.rods;
  std::vector<std::int64_t> ids(count);
  for (std::size_t i = 0; i < count; ++i)
    ids[i] = static_cast<std::int64_t>(first_id + i);
  write_fixed(file, group + "/id", H5T_NATIVE_INT64, ids);
  write_fixed(file, group + "/species", H5T_NATIVE_INT32, std::vector<int>(count, rods ? 0 : 1));
  const double bead_mass = 2.7 * 4.0 / 3.0 * std::numbers::pi * std::pow(header.bead_radius, 3);
  write_fixed(file, group + "/mass", H5T_NATIVE_DOUBLE,
              std::vector<double>(count, rods ? header.rod_geometry.mass : bead_mass));
  if (!rods)
    write_fixed(file, group + "/radius", H5T_NATIVE_DOUBLE,
                std::vector<double>(count, header.bead_radius));
}

void write_parameters(hid_t file, const SyntheticHeader& header) {
  Handle parameters = open_group(file, "/parameters");
  write_string_attribute(parameters.get(), "scene", header.scene.dump());
  write_numeric_attribute<std::uint64_t>(parameters.get(), "seed", H5T_NATIVE_UINT64,
                                         {header.seed});
  write_string_attribute(parameters.get(), "build_info", "{\"executable\":\"synthetic\"}");
  write_numeric_attribute<double>(parameters.get(), "rod_length_mm", H5T_NATIVE_DOUBLE,
                                  {header.rod_geometry.length});
  write_numeric_attribute<double>(parameters.get(), "box_mm", H5T_NATIVE_DOUBLE,
                                  {header.box_length});
  const auto& g = header.rod_geometry;
  const std::string geometry = "/parameters/rod_geometry";
  open_group(file, geometry);
  write_fixed(file, geometry + "/sphere_offset_mm", H5T_NATIVE_DOUBLE, g.sphere_offset);
  write_fixed(file, geometry + "/sphere_radius_mm", H5T_NATIVE_DOUBLE, g.sphere_radius);
  for (const auto& [name, value] : {std::pair{"mass_mg", g.mass},
                                    {"inertia_axis", g.inertia_axis},
                                    {"inertia_perp", g.inertia_perp},
                                    {"projected_area_mm2", g.projected_area}})
    write_fixed(file, geometry + "/" + name, H5T_NATIVE_DOUBLE, std::vector<double>{value});
}

std::vector<reader::Vec3> or_default(const std::vector<reader::Vec3>& rows, std::size_t count,
                                     reader::Vec3 fallback) {
  if (rows.empty())
    return std::vector<reader::Vec3>(count, fallback);
  if (rows.size() != count)
    throw std::runtime_error("synthetic writer: wrong row count");
  return rows;
}

} // namespace

reader::RodGeometry paper_rod_geometry() {
  reader::RodGeometry g;
  const double length = 4.5;
  for (int k = 0; k < 13; ++k)
    g.sphere_radius.push_back(k < 7 ? 0.55 : (k < 10 ? 0.44 : 0.36));
  const double first = g.sphere_radius.front(), last = length - g.sphere_radius.back();
  const double spacing = (last - first) / 12;
  double centroid = 0, volume = 0;
  for (int k = 0; k < 13; ++k) {
    const double v = std::pow(g.sphere_radius[k], 3);
    centroid += v * (first + k * spacing);
    volume += v;
  }
  centroid /= volume;
  for (int k = 0; k < 13; ++k)
    g.sphere_offset.push_back(first + k * spacing - centroid);
  const double cell = 0.005;
  long covered = 0;
  for (double x = -centroid; x < length - centroid; x += cell)
    for (double y = -0.6; y < 0.6; y += cell)
      for (int k = 0; k < 13; ++k)
        if (std::pow(x + cell / 2 - g.sphere_offset[k], 2) + std::pow(y + cell / 2, 2) <
            g.sphere_radius[k] * g.sphere_radius[k]) {
          ++covered;
          break;
        }
  g.projected_area = covered * cell * cell;
  g.mass = 27.0;
  g.inertia_axis = 3.4;
  g.inertia_perp = 35.0;
  g.length = length;
  return g;
}

SyntheticWriter::SyntheticWriter(const std::string& path, const SyntheticHeader& header)
    : header_(header) {
  h5::silence_hdf5_errors();
  Handle fcpl = h5::plist_handle(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_obj_track_times(fcpl.get(), false);
  // Newer-format chunk indices (extensible arrays) keep appending a frame cheap.
  Handle fapl = h5::plist_handle(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST);
  file_ = h5::file_handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  if (!file_.valid())
    throw std::runtime_error("synthetic writer: cannot create " + path);
  const hid_t file = file_.get();
  Handle h5md = open_group(file, "/h5md");
  write_numeric_attribute<int>(h5md.get(), "version", H5T_NATIVE_INT, {1, 1});
  write_string_attribute(open_group(file, "/h5md/author").get(), "name", "synthetic");
  Handle creator = open_group(file, "/h5md/creator");
  write_string_attribute(creator.get(), "name", header.creator);
  write_string_attribute(creator.get(), "version", "0");
  if (header.rods > 0)
    create_species(file, "/particles/rods", header.rods, true, header);
  if (header.beads > 0)
    create_species(file, "/particles/beads", header.beads, false, header);
  open_group(file, "/observables");
  create_extendible(file, "/observables/time", H5T_NATIVE_DOUBLE, {}, 0);
  create_extendible(file, "/observables/step", H5T_NATIVE_INT64, {}, 0);
  if (header.rods > 0) {
    open_group(file, "/observables/polar_order");
    open_group(file, "/observables/polar_vector");
    create_extendible(file, "/observables/polar_order/value", H5T_NATIVE_DOUBLE, {}, 0);
    create_extendible(file, "/observables/polar_vector/value", H5T_NATIVE_DOUBLE, {2}, 0);
  }
  write_parameters(file, header);
}

void SyntheticWriter::write_species(const std::string& group, std::size_t count, std::size_t frame,
                                    const reader::SpeciesFrame& data) {
  const hid_t file = file_.get();
  const double L = header_.box_length;
  auto position = or_default(data.position, count, {0, 0, 0});
  std::vector<std::array<std::int32_t, 3>> image = data.image;
  if (image.empty()) {
    image.resize(count);
    for (std::size_t i = 0; i < count; ++i)
      for (int d = 0; d < 2; ++d)
        image[i][d] = static_cast<std::int32_t>(std::floor(position[i][d] / L));
  }
  for (auto& p : position)
    for (int d = 0; d < 2; ++d)
      p[d] -= L * std::floor(p[d] / L);
  append(file, group + "/position/value", H5T_NATIVE_DOUBLE, frame, position.data());
  append(file, group + "/image/value", H5T_NATIVE_INT32, frame, image.data());
  append(file, group + "/velocity/value", H5T_NATIVE_DOUBLE, frame,
         or_default(data.velocity, count, {0, 0, 0}).data());
  append(file, group + "/angular_velocity/value", H5T_NATIVE_DOUBLE, frame,
         or_default(data.angular_velocity, count, {0, 0, 0}).data());
  if (group == "/particles/rods")
    append(file, group + "/orientation/value", H5T_NATIVE_DOUBLE, frame,
           or_default(data.orientation, count, {1, 0, 0}).data());
  const double edges[3] = {L, L, header_.gap};
  append(file, group + "/box/edges/value", H5T_NATIVE_DOUBLE, frame, edges);
  append(file, group + "/position/step", H5T_NATIVE_INT64, frame, &data.step);
  append(file, group + "/position/time", H5T_NATIVE_DOUBLE, frame, &data.time);
}

void SyntheticWriter::add_frame(std::int64_t step, double time, const reader::SpeciesFrame& rods,
                                const reader::SpeciesFrame& beads) {
  const hid_t file = file_.get();
  reader::SpeciesFrame r = rods, b = beads;
  r.step = b.step = step;
  r.time = b.time = time;
  if (header_.rods > 0)
    write_species("/particles/rods", header_.rods, frames_, r);
  if (header_.beads > 0)
    write_species("/particles/beads", header_.beads, frames_, b);
  append(file, "/observables/time", H5T_NATIVE_DOUBLE, frames_, &time);
  append(file, "/observables/step", H5T_NATIVE_INT64, frames_, &step);
  if (header_.rods > 0) {
    double sum[2] = {0, 0};
    for (const auto& n : or_default(r.orientation, header_.rods, {1, 0, 0})) {
      const double norm = std::hypot(n[0], n[1]);
      sum[0] += n[0] / norm / header_.rods;
      sum[1] += n[1] / norm / header_.rods;
    }
    const double order = std::hypot(sum[0], sum[1]);
    append(file, "/observables/polar_order/value", H5T_NATIVE_DOUBLE, frames_, &order);
    append(file, "/observables/polar_vector/value", H5T_NATIVE_DOUBLE, frames_, sum);
  }
  ++frames_;
}

std::string temp_path(const std::string& stem) {
  static std::atomic<int> counter{0};
  return (std::filesystem::temp_directory_path() / ("rodbead-test-" + std::to_string(getpid()) +
                                                    "-" + std::to_string(counter++) + "-" + stem))
      .string();
}

void remove_object(const std::string& path, const std::string& object) {
  h5::silence_hdf5_errors();
  Handle file = h5::file_handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  if (!file.valid())
    throw std::runtime_error("remove_object: cannot open " + path);
  check(H5Ldelete(file.get(), object.c_str(), H5P_DEFAULT), "delete " + object);
}

void call_command(const std::function<void(int, const char* const*)>& command,
                  const std::vector<std::string>& args) {
  std::vector<const char*> argv{"rb-test"};
  for (const auto& a : args)
    argv.push_back(a.c_str());
  command(static_cast<int>(argv.size()), argv.data());
}

int run_tool(const std::string& tool, const std::string& args) {
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  const auto exe = self.parent_path().parent_path() / "bin" / tool;
  const int status = std::system((exe.string() + " " + args + " >/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<double> read_dataset(const std::string& path, const std::string& dataset) {
  Handle file = h5::file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  Handle data = h5::dataset_handle(H5Dopen2(file.get(), dataset.c_str(), H5P_DEFAULT));
  if (!data.valid())
    throw std::runtime_error(path + ": no dataset " + dataset);
  hsize_t count = 1;
  for (hsize_t d : h5::dataset_dims(data.get()))
    count *= d;
  std::vector<double> out(count);
  check(H5Dread(data.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
        "read " + dataset);
  return out;
}

double read_number_attribute(const std::string& path, const std::string& object,
                             const std::string& name) {
  Handle file = h5::file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  Handle attribute = h5::attribute_handle(
      H5Aopen_by_name(file.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  double value = 0;
  check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), "attribute " + name);
  return value;
}

std::string read_text_attribute(const std::string& path, const std::string& object,
                                const std::string& name) {
  Handle file = h5::file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  Handle attribute = h5::attribute_handle(
      H5Aopen_by_name(file.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attribute.valid())
    throw std::runtime_error(path + ": no attribute " + name);
  return h5::read_string_attribute(attribute.get());
}

std::vector<reader::Vec3> headings(const std::vector<double>& theta) {
  std::vector<reader::Vec3> out;
  for (double t : theta)
    out.push_back({std::cos(t), std::sin(t), 0.0});
  return out;
}

} // namespace rodbead::synthetic
