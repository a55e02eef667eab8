// Reads an engine trajectory in the H5MD layout of docs/h5md.md with the HDF5 C API. Only the
// metadata (counts, box, frame times, scene) is read on opening; per-particle data is read one
// frame at a time as a hyperslab [frame, 0:N, 0:3] of the chunked [T][N][3] datasets, so memory
// stays at one frame whatever the trajectory's length.
#include "trajectory.hpp"

#include <cmath>
#include <numbers>

#include "hdf5_handle.hpp"

namespace rodbead::reader {
namespace {

using h5::Handle;

hid_t as_file(long long id) {
  return static_cast<hid_t>(id);
}

Error file_error(const std::string& path, const std::string& what) {
  return Error(path + ": " + what);
}

Handle open_dataset(hid_t file, const std::string& path, const std::string& dataset) {
  if (!h5::path_exists(file, dataset))
    throw file_error(path, "missing dataset " + dataset);
  Handle handle = h5::dataset_handle(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT));
  if (!handle.valid())
    throw file_error(path, "cannot open dataset " + dataset);
  return handle;
}

template <typename T>
std::vector<T> read_whole(hid_t file, const std::string& path, const std::string& dataset,
                          hid_t memtype) {
  Handle handle = open_dataset(file, path, dataset);
  hsize_t count = 1;
  for (hsize_t d : h5::dataset_dims(handle.get()))
    count *= d;
  std::vector<T> out(count);
  if (count > 0 && H5Dread(handle.get(), memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw file_error(path, "cannot read dataset " + dataset);
  return out;
}

// Rows [frame, 0:count, 0:3] of a [T][N][3] dataset.
template <typename T>
std::vector<std::array<T, 3>> read_frame_rows(hid_t file, const std::string& path,
                                              const std::string& dataset, std::size_t frame,
                                              std::size_t count, hid_t memtype) {
  Handle handle = open_dataset(file, path, dataset);
  const auto dims = h5::dataset_dims(handle.get());
  if (dims.size() != 3 || dims[1] != count || dims[2] != 3 || frame >= dims[0])
    throw file_error(path, "dataset " + dataset + " is not [T][" + std::to_string(count) +
                               "][3] with frame " + std::to_string(frame));
  std::vector<std::array<T, 3>> rows(count);
  Handle file_space = h5::space_handle(H5Dget_space(handle.get()));
  const hsize_t start[3] = {frame, 0, 0};
  const hsize_t extent[3] = {1, count, 3};
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, extent, nullptr);
  Handle memory_space = h5::space_handle(H5Screate_simple(3, extent, nullptr));
  if (count > 0 && H5Dread(handle.get(), memtype, memory_space.get(), file_space.get(), H5P_DEFAULT,
                           rows.data()) < 0)
    throw file_error(path, "cannot read frame " + std::to_string(frame) + " of " + dataset);
  return rows;
}

// A numeric value stored either as a dataset or as an attribute of `group` named `name`.
std::vector<double> read_parameter(hid_t file, const std::string& path, const std::string& group,
                                   const std::string& name) {
  const std::string dataset = group + "/" + name;
  if (h5::path_exists(file, dataset))
    return read_whole<double>(file, path, dataset, H5T_NATIVE_DOUBLE);
  if (!h5::path_exists(file, group) ||
      H5Aexists_by_name(file, group.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
    throw file_error(path, "missing parameter " + dataset);
  Handle attribute = h5::attribute_handle(
      H5Aopen_by_name(file, group.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  Handle space = h5::space_handle(H5Aget_space(attribute.get()));
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  std::vector<double> out(count > 0 ? count : 0);
  if (out.empty() || H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, out.data()) < 0)
    throw file_error(path, "cannot read parameter " + dataset);
  return out;
}

std::string read_root_string(hid_t file, const std::string& path, const std::string& object,
                             const std::string& name) {
  if (!h5::path_exists(file, object) ||
      H5Aexists_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
    throw file_error(path, "missing attribute " + name + " of " + object);
  Handle attribute = h5::attribute_handle(
      H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  try {
    return h5::read_string_attribute(attribute.get());
  } catch (const std::exception& e) {
    throw file_error(path, "attribute " + name + " of " + object + ": " + e.what());
  }
}

void check_h5md(hid_t file, const std::string& path) {
  if (!h5::path_exists(file, "/h5md") ||
      H5Aexists_by_name(file, "/h5md", "version", H5P_DEFAULT) <= 0)
    throw file_error(path, "not an H5MD file (no /h5md group with a version attribute)");
  Handle attribute =
      h5::attribute_handle(H5Aopen_by_name(file, "/h5md", "version", H5P_DEFAULT, H5P_DEFAULT));
  int version[2] = {0, 0};
  Handle space = h5::space_handle(H5Aget_space(attribute.get()));
  if (H5Sget_simple_extent_npoints(space.get()) != 2 ||
      H5Aread(attribute.get(), H5T_NATIVE_INT, version) < 0 || version[0] != 1)
    throw file_error(path, "attribute /h5md version is not H5MD 1.x");
  const std::string creator = read_root_string(file, path, "/h5md/creator", "name");
  if (creator != "rodbead")
    throw file_error(path, "not a rodbead trajectory (/h5md/creator name is '" + creator + "')");
}

// N from /particles/<group>/position/value, checked to be [T][N][3].
std::size_t species_count(hid_t file, const std::string& path, const std::string& group) {
  if (!h5::path_exists(file, group))
    return 0;
  const std::string dataset = group + "/position/value";
  Handle handle = open_dataset(file, path, dataset);
  const auto dims = h5::dataset_dims(handle.get());
  if (dims.size() != 3 || dims[2] != 3)
    throw file_error(path, "dataset " + dataset + " is not [T][N][3]");
  return dims[1];
}

const std::string kRods = "/particles/rods";
const std::string kBeads = "/particles/beads";

} // namespace

std::size_t first_frame_after(const std::vector<double>& times, double transient) {
  std::size_t frame = 0;
  while (frame < times.size() && times[frame] < times.front() + transient)
    ++frame;
  return frame;
}

std::vector<Vec3> SpeciesFrame::unwrapped(double box_length) const {
  if (position.size() != image.size())
    throw Error("unwrapped positions need both the position and the image fields");
  std::vector<Vec3> out(position.size());
  for (std::size_t i = 0; i < position.size(); ++i)
    out[i] = {position[i][0] + image[i][0] * box_length, position[i][1] + image[i][1] * box_length,
              position[i][2]};
  return out;
}

Trajectory::Trajectory(const std::string& path) : path_(path) {
  h5::silence_hdf5_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw file_error(path, "not an HDF5 file (or missing)");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0)
    throw file_error(path, "cannot open");
  try {
    const hid_t file = as_file(file_);
    check_h5md(file, path);
    rods_ = species_count(file, path, kRods);
    beads_ = species_count(file, path, kBeads);
    if (!h5::path_exists(file, kRods) && !h5::path_exists(file, kBeads))
      throw file_error(path, "neither /particles/rods nor /particles/beads is present");
    const std::string group = h5::path_exists(file, kRods) ? kRods : kBeads;
    times_ = read_whole<double>(file, path, group + "/position/time", H5T_NATIVE_DOUBLE);
    steps_ = read_whole<std::int64_t>(file, path, group + "/position/step", H5T_NATIVE_INT64);
    frames_ = times_.size();
    const auto position_dims =
        h5::dataset_dims(open_dataset(file, path, group + "/position/value").get());
    if (steps_.size() != frames_ || position_dims[0] != frames_)
      throw file_error(path, "position/time, position/step and position/value of " + group +
                                 " disagree on the number of frames");
    const auto edges =
        read_whole<double>(file, path, group + "/box/edges/value", H5T_NATIVE_DOUBLE);
    if (edges.size() < 3 || edges[0] != edges[1] || !(edges[0] > 0))
      throw file_error(path, "dataset " + group + "/box/edges/value is not a square box (L, L, w)");
    box_length_ = edges[0];
    gap_ = edges[2];
    const std::string scene_text = read_root_string(file, path, "/parameters", "scene");
    scene_ = nlohmann::json::parse(scene_text, nullptr, false);
    if (scene_.is_discarded())
      throw file_error(path, "attribute scene of /parameters is not valid JSON");
    if (H5Aexists_by_name(file, "/parameters", "seed", H5P_DEFAULT) <= 0)
      throw file_error(path, "missing attribute seed of /parameters");
    Handle seed = h5::attribute_handle(
        H5Aopen_by_name(file, "/parameters", "seed", H5P_DEFAULT, H5P_DEFAULT));
    if (H5Aread(seed.get(), H5T_NATIVE_UINT64, &seed_) < 0)
      throw file_error(path, "cannot read attribute seed of /parameters");
  } catch (...) {
    H5Fclose(as_file(file_));
    throw;
  }
}

Trajectory::~Trajectory() {
  if (file_ >= 0)
    H5Fclose(as_file(file_));
}

SpeciesFrame Trajectory::read_species(const std::string& group, std::size_t count,
                                      std::size_t frame, unsigned fields) const {
  if (frame >= frames_)
    throw file_error(path_, "frame " + std::to_string(frame) + " out of range (" +
                                std::to_string(frames_) + " frames)");
  const hid_t file = as_file(file_);
  SpeciesFrame out;
  out.step = steps_[frame];
  out.time = times_[frame];
  if (count == 0)
    return out;
  const auto rows = [&](const char* name) {
    return read_frame_rows<double>(file, path_, group + "/" + name + "/value", frame, count,
                                   H5T_NATIVE_DOUBLE);
  };
  if (fields & kPosition)
    out.position = rows("position");
  if (fields & kImage)
    out.image = read_frame_rows<std::int32_t>(file, path_, group + "/image/value", frame, count,
                                              H5T_NATIVE_INT32);
  if (fields & kVelocity)
    out.velocity = rows("velocity");
  if ((fields & kOrientation) && group == kRods)
    out.orientation = rows("orientation");
  if (fields & kAngularVelocity)
    out.angular_velocity = rows("angular_velocity");
  return out;
}

SpeciesFrame Trajectory::read_rods(std::size_t frame, unsigned fields) const {
  return read_species(kRods, rods_, frame, fields);
}

SpeciesFrame Trajectory::read_beads(std::size_t frame, unsigned fields) const {
  return read_species(kBeads, beads_, frame, fields);
}

std::vector<std::int64_t> Trajectory::rod_ids() const {
  if (rods_ == 0)
    return {};
  return read_whole<std::int64_t>(as_file(file_), path_, kRods + "/id", H5T_NATIVE_INT64);
}

std::vector<std::int64_t> Trajectory::bead_ids() const {
  if (beads_ == 0)
    return {};
  return read_whole<std::int64_t>(as_file(file_), path_, kBeads + "/id", H5T_NATIVE_INT64);
}

std::vector<double> Trajectory::observable(const std::string& name) const {
  const hid_t file = as_file(file_);
  const std::string object = "/observables/" + name;
  if (h5::path_exists(file, object)) {
    H5O_info_t info;
    if (H5Oget_info_by_name(file, object.c_str(), &info, H5P_DEFAULT) >= 0 &&
        info.type == H5O_TYPE_DATASET)
      return read_whole<double>(file, path_, object, H5T_NATIVE_DOUBLE);
  }
  return read_whole<double>(file, path_, object + "/value", H5T_NATIVE_DOUBLE);
}

RodGeometry Trajectory::rod_geometry() const {
  const hid_t file = as_file(file_);
  const std::string group = "/parameters/rod_geometry";
  const auto scalar = [&](const char* name) { return read_parameter(file, path_, group, name)[0]; };
  RodGeometry g;
  g.sphere_offset = read_parameter(file, path_, group, "sphere_offset_mm");
  g.sphere_radius = read_parameter(file, path_, group, "sphere_radius_mm");
  if (g.sphere_offset.size() != g.sphere_radius.size())
    throw file_error(path_, group + ": sphere_offset_mm and sphere_radius_mm differ in length");
  g.mass = scalar("mass_mg");
  g.inertia_axis = scalar("inertia_axis");
  g.inertia_perp = scalar("inertia_perp");
  g.projected_area = scalar("projected_area_mm2");
  double tail = 0, head = 0;
  for (std::size_t k = 0; k < g.sphere_offset.size(); ++k) {
    tail = std::min(tail, g.sphere_offset[k] - g.sphere_radius[k]);
    head = std::max(head, g.sphere_offset[k] + g.sphere_radius[k]);
  }
  g.length = head - tail;
  return g;
}

std::vector<double> Trajectory::bead_radii() const {
  if (beads_ == 0)
    return {};
  auto radii = read_whole<double>(as_file(file_), path_, kBeads + "/radius", H5T_NATIVE_DOUBLE);
  if (radii.size() != beads_)
    throw file_error(path_, "dataset " + kBeads + "/radius does not have one value per bead");
  return radii;
}

double Trajectory::rod_area_fraction() const {
  if (rods_ == 0)
    return 0;
  return rods_ * rod_geometry().projected_area / (box_length_ * box_length_);
}

double Trajectory::bead_area_fraction() const {
  double area = 0;
  for (double r : bead_radii())
    area += std::numbers::pi * r * r;
  return area / (box_length_ * box_length_);
}

} // namespace rodbead::reader
