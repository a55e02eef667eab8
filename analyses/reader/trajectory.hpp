#pragma once
// The small reader library through which every analysis reads an engine trajectory (the H5MD
// layout of docs/h5md.md). Analyses never include engine headers. Frames are read one at a time,
// so that a trajectory larger than memory can be streamed.
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rodbead::reader {

// Any problem with an input file: the message names the file and the dataset or attribute.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Vec3 = std::array<double, 3>;

// Which per-particle datasets to read for a frame (reading less is faster).
enum Field : unsigned {
  kPosition = 1u << 0,        // wrapped into [0, L) in x and y
  kImage = 1u << 1,           // periodic image counts
  kVelocity = 1u << 2,        // mm/s
  kOrientation = 1u << 3,     // rods only: unit axis, tail -> head
  kAngularVelocity = 1u << 4, // rad/s
  kAllFields = 31u,
};

// One species at one output frame. Vectors not asked for are left empty.
struct SpeciesFrame {
  std::int64_t step = 0;
  double time = 0; // s
  std::vector<Vec3> position;
  std::vector<std::array<std::int32_t, 3>> image;
  std::vector<Vec3> velocity;
  std::vector<Vec3> orientation;
  std::vector<Vec3> angular_velocity;
  // position + image * box edges (x and y); needs kPosition | kImage.
  std::vector<Vec3> unwrapped(double box_length) const;
};

struct RodGeometry {
  std::vector<double> sphere_offset;         // mm, along the axis from the centre of mass, tail < 0
  std::vector<double> sphere_radius;         // mm
  double mass = 0;                           // mg
  double inertia_axis = 0, inertia_perp = 0; // mg mm^2
  double projected_area = 0;                 // mm^2, area of the rod's top-view shadow
  double length = 0;                         // mm, tail end to head end
};

// Index of the first of `times` at or after times.front() + transient (times.size() if none):
// the start of the steady state once a transient of `transient` seconds is discarded.
std::size_t first_frame_after(const std::vector<double>& times, double transient);

class Trajectory {
public:
  // Opens read-only; throws Error naming the file if it is not an rodbead H5MD trajectory.
  explicit Trajectory(const std::string& path);
  ~Trajectory();
  Trajectory(const Trajectory&) = delete;
  Trajectory& operator=(const Trajectory&) = delete;

  const std::string& path() const { return path_; }
  std::size_t frames() const { return frames_; }
  std::size_t rods() const { return rods_; }                  // 0 when the file has no rods group
  std::size_t beads() const { return beads_; }                // 0 when the file has no beads group
  double box_length() const { return box_length_; }           // mm, periodic in x and y
  double gap() const { return gap_; }                         // mm, base to lid
  const std::vector<double>& times() const { return times_; } // s, one per frame

  SpeciesFrame read_rods(std::size_t frame, unsigned fields = kAllFields) const;
  SpeciesFrame read_beads(std::size_t frame, unsigned fields = kAllFields) const;
  std::vector<std::int64_t> rod_ids() const;
  std::vector<std::int64_t> bead_ids() const;

  // Time series under /observables (e.g. "polar_order", "diagnostics/contacts").
  std::vector<double> observable(const std::string& name) const;
  const nlohmann::json& scene() const { return scene_; } // /parameters attribute "scene"
  std::uint64_t seed() const { return seed_; }
  RodGeometry rod_geometry() const;       // from /parameters/rod_geometry
  std::vector<double> bead_radii() const; // mm, /particles/beads/radius (empty with no beads)
  // Phi_r = N_r A_rod / L^2 with A_rod the rod's projected (top-view) area; 0 with no rods.
  double rod_area_fraction() const;
  // Phi_b = sum_i pi r_i^2 / L^2 over the beads; 0 with no beads.
  double bead_area_fraction() const;

private:
  std::string path_;
  long long file_ = -1; // hid_t
  std::size_t frames_ = 0, rods_ = 0, beads_ = 0;
  double box_length_ = 0, gap_ = 0;
  std::vector<double> times_;
  std::vector<std::int64_t> steps_;
  nlohmann::json scene_;
  std::uint64_t seed_ = 0;
  SpeciesFrame read_species(const std::string& group, std::size_t count, std::size_t frame,
                            unsigned fields) const;
};

} // namespace rodbead::reader
