// Checkpoints as small HDF5 files, written to a temporary name and renamed, so that a checkpoint
// on disk is always complete. Doubles are stored bit for bit, with the impact counters that key
// the noise, so a resumed run continues exactly.
#include <cstdio>
#include <filesystem>

#include "hdf5_util.hpp"
#include "rodbead/run.hpp"

namespace rodbead {
namespace {

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int d = 0; d < 3; ++d)
      out[3 * i + d] = v[i][d];
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& flat, std::size_t n,
                            const std::string& what) {
  if (flat.size() != 3 * n)
    throw h5::Error("checkpoint: " + what + " has the wrong size");
  std::vector<Vec3> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return out;
}

} // namespace

void write_checkpoint(const std::string& path, const Model& m, const State& s,
                      std::int64_t frames) {
  const std::string temporary = path + ".tmp";
  {
    h5::Handle file = h5::create_file(temporary);
    h5::write_attribute(file, "scene", m.scene.dump());
    h5::write_attribute(file, "step", std::int64_t(s.step));
    h5::write_attribute(file, "frames", frames);
    h5::write_array(file, "rod_position", flatten(s.rods.position));
    h5::write_array(file, "rod_velocity", flatten(s.rods.velocity));
    h5::write_array(file, "rod_axis", flatten(s.rods.axis));
    h5::write_array(file, "rod_angular_velocity", flatten(s.rods.angular_velocity));
    h5::write_array(file, "rod_plate_impacts", s.rods.plate_impacts);
    h5::write_array(file, "bead_position", flatten(s.beads.position));
    h5::write_array(file, "bead_velocity", flatten(s.beads.velocity));
    h5::write_array(file, "bead_angular_velocity", flatten(s.beads.angular_velocity));
  }
  std::filesystem::rename(temporary, path);
}

State read_checkpoint(const std::string& path, const Model& m, std::int64_t& frames) {
  h5::Handle file = h5::open_file(path, false);
  if (h5::read_string_attribute(file, "scene") != m.scene.dump())
    throw h5::Error(path + ": checkpoint of a different scene; cannot resume");
  State s;
  const std::int64_t step = h5::read_int_attribute(file, "step");
  frames = h5::read_int_attribute(file, "frames");
  s.step = step;
  s.time = step * m.dt;
  s.rods.position = unflatten(h5::read_array<double>(file, "rod_position"), m.rod_count, "rods");
  s.rods.velocity = unflatten(h5::read_array<double>(file, "rod_velocity"), m.rod_count, "rods");
  s.rods.axis = unflatten(h5::read_array<double>(file, "rod_axis"), m.rod_count, "rods");
  s.rods.angular_velocity =
      unflatten(h5::read_array<double>(file, "rod_angular_velocity"), m.rod_count, "rods");
  s.rods.plate_impacts = h5::read_array<std::uint64_t>(file, "rod_plate_impacts");
  s.beads.position =
      unflatten(h5::read_array<double>(file, "bead_position"), m.bead_count, "beads");
  s.beads.velocity =
      unflatten(h5::read_array<double>(file, "bead_velocity"), m.bead_count, "beads");
  s.beads.angular_velocity =
      unflatten(h5::read_array<double>(file, "bead_angular_velocity"), m.bead_count, "beads");
  return s;
}

} // namespace rodbead
