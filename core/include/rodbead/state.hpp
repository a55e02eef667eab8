#pragma once
// The mutable State of a run (MuJoCo's mjData): positions, velocities and counters of every body,
// in contiguous arrays per species (structure of arrays of Vec3). Global particle ids are the
// array indices in a single-process run: rods 0..Nr-1, beads Nr..Nr+Nb-1; they are written to
// every output and key the random numbers, so that results never depend on loop order.
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace rodbead {

using Vec3 = Eigen::Vector3d;

struct RodState {
  std::vector<Vec3> position;               // centre of mass, unwrapped (mm)
  std::vector<Vec3> velocity;               // mm/s
  std::vector<Vec3> axis;                   // unit vector, tail -> head
  std::vector<Vec3> angular_velocity;       // rad/s, world frame
  std::vector<std::uint64_t> plate_impacts; // counter keying the rod's noise draws
  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
};

struct BeadState {
  std::vector<Vec3> position; // unwrapped (mm)
  std::vector<Vec3> velocity;
  std::vector<Vec3> angular_velocity;
  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
};

// Numerical health, accumulated between output frames and then reset (counted as data).
struct Diagnostics {
  double max_overlap_over_diameter = 0;
  std::uint64_t unresolved_contacts = 0;
  int max_solver_sweeps = 0;
  std::uint64_t contact_steps = 0; // sum over steps of the number of active contacts
  std::uint64_t energy_clamps = 0; // restitution phases scaled back so as not to gain energy
  std::uint64_t steps = 0;
  void reset() { *this = Diagnostics{}; }
};

// Work counters per stage: tests read them to check that cost follows the scene.
struct WorkCounters {
  // Rods flown one step each; beads brought forward in closed form (at contacts and frames).
  std::uint64_t rod_flights = 0, bead_flights = 0;
  std::uint64_t pair_checks = 0, plate_checks = 0, lid_checks = 0, boundary_checks = 0;
  std::uint64_t neighbour_rebuilds = 0, noise_draws = 0, solver_sweeps = 0;
  std::uint64_t drift_measurements = 0; // the list's drift bound measured instead of a rebuild
  std::uint64_t schedule_misses = 0;    // counted only with Model::check_schedule
  // Phases of contacts alone in their island that Coulomb's law had no exact solution for
  // (Painleve's case) and Gauss-Seidel resolved instead (contact_solver.cpp).
  std::uint64_t coulomb_fallbacks = 0;
  // solver.late_impacts = "time_of_impact" (rod_impacts.hpp): rod-plate impacts solved at their
  // own time, and rods whose search stopped at the cap of impacts per step.
  std::uint64_t rod_impacts_in_time = 0, rod_impact_caps = 0;
  // solver.rod_plate_contact = "soft" (soft_plate_contacts.hpp): rod steps redone with the soft
  // contact, and rods in soft contact whose plate contacts went to the impulse solver instead
  // (they touched something else too).
  std::uint64_t soft_plate_rods = 0, soft_plate_fallbacks = 0;
  // Rods touched by a contact, and those of them whose pairs were carried forward (the others
  // were within their budget: neighbour_list.hpp, "Rods' budgets").
  std::uint64_t rod_touches = 0, rod_pair_carries = 0;
};

struct State {
  double time = 0;
  std::int64_t step = 0;
  RodState rods;
  BeadState beads;
  Diagnostics diagnostics;
  WorkCounters work;
};

} // namespace rodbead
