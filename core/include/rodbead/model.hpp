#pragma once
// The constant Model of a run (MuJoCo's mjModel): everything that does not change during a
// simulation, built once from a validated scene (scene.hpp) and passed by const reference to
// every stage of the step. Units: mm, s, mg (so g/cm^3 = mg/mm^3, speeds mm/s, energies nJ).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rodbead/rod_geometry.hpp"

namespace rodbead {

// A Coulomb friction coefficient and a coefficient of normal restitution for one class of contact.
struct Material {
  double mu = 0;
  double e = 0;
};

enum class LateralBoundary { none, circle, annulus };
enum class NoiseMode { set, add };
enum class InitialCondition { random, aligned };
// How a plate impact found at the end of its step is solved (solver.late_impacts, docs/physics.md).
enum class LateImpacts { end_of_step, first_order, time_of_impact };
// How rod spheres meet the plates (solver.rod_plate_contact, core/src/soft_plate_contacts.hpp).
enum class RodPlateContact { impulse, soft };

struct Model {
  // Box: periodic in x and y with side box_length when there is no lateral boundary.
  double box_length = 0; // mm
  // Plates: base at z = amplitude cos(2 pi f t) + amplitude, lid at base + gap.
  double gap = 0;
  double frequency = 0; // Hz
  double amplitude = 0; // mm
  bool lid = true;
  double gravity = 0; // mm/s^2, pointing to -z

  // Species. A scene without rods (beads) has rod_count (bead_count) zero and no arrays for them.
  std::size_t rod_count = 0;
  std::size_t bead_count = 0;
  RodGeometry rod; // sphere offsets, radii, union mass and inertia
  double bead_radius = 0, bead_mass = 0, bead_inertia = 0;
  double bead_inverse_mass = 0, bead_inverse_inertia = 0; // 1 / bead_mass, 1 / bead_inertia

  // Table 1 of the paper.
  Material particle_particle, rod_plate, rod_boundary, bead_wall;

  // Rotational noise at rod-plate impacts: omega_z = eps * v_rel * eta, eta = +-1.
  double noise_eps = 0; // 1/mm
  NoiseMode noise_mode = NoiseMode::set;

  LateralBoundary boundary = LateralBoundary::none;
  double boundary_outer_radius = 0, boundary_inner_radius = 0; // mm, centred in the box

  InitialCondition initial = InitialCondition::random;

  // Time stepping and the contact solver.
  double dt = 0, duration = 0, output_interval = 0; // s
  std::int64_t steps_per_frame = 0, total_frames = 0;
  int max_sweeps = 0;               // cap on Gauss-Seidel sweeps per island and phase
  int position_sweeps = 0;          // overlap projection sweeps
  double velocity_tolerance = 0;    // mm/s: a contact approaching slower than this is resolved
  double restitution_threshold = 0; // mm/s: impacts slower than this are perfectly inelastic
  double neighbour_skin = 0;        // mm
  // Plate impacts found at the end of their step: solved at the end of the step; as they
  // happened, to first order in the lateness (wall_impact, core/src/contact_solver.hpp; the
  // default with the soft rod-plate contact); or, for a rod touching nothing but the plates, at
  // their own time (core/src/rod_impacts.hpp), the others to first order (the default).
  LateImpacts late_impacts = LateImpacts::time_of_impact;
  // With time_of_impact: the resting contacts of a rod touching only the plates are solved at
  // this many sub-steps of its step (core/src/rod_impacts.hpp); 1 = at the end of the step.
  int rod_plate_substeps = 1;
  // s: a plate that one of a rod's spheres penetrates also takes, as touching now, the rod's
  // spheres that would reach it within this time (core/src/contacts.cpp, rod_plate_contacts);
  // 0 = only the penetrating spheres.
  double rod_plate_window = 0;
  // Rod-plate contacts as instantaneous impulses (the default) or as a spring-dashpot of
  // duration rod_plate_contact_time (s), resolved in sub-steps (core/src/soft_plate_contacts.hpp).
  RodPlateContact rod_plate_contact = RodPlateContact::impulse;
  double rod_plate_contact_time = 2e-5;
  int rod_plate_contact_substeps = 50; // sub-steps per contact time, at least
  int rod_plate_contact_passes = 1;    // predictor (Newton) passes per sub-step's kick
  // The rods' budgets (core/src/neighbour_list.hpp, "Rods' budgets"; not scene keys): how far a
  // rod's velocity and spin may change (mm/s) and its contacts may move it (mm) before its pairs'
  // last tests are carried forward. They change the cost, never the trajectory; tests widen them
  // to check that the allowances alone keep the schedules right.
  double rod_budget_speed = 3.0, rod_budget_jump = 1e-5;
  // Validation only (not a scene key; tests set it): each step also tests every listed pair and
  // every sphere's walls, and counts in WorkCounters::schedule_misses the contacts that the
  // narrow phase's schedules skipped (always zero if the schedules are right). O(N) per step.
  bool check_schedule = false;

  std::uint64_t seed = 0;
  nlohmann::json scene; // the full scene with every default filled in (written into outputs)

  bool periodic() const { return boundary == LateralBoundary::none; }
  double omega() const; // 2 pi f
  double gamma() const; // a0 omega^2 / g
  double base_height(double t) const;
  double base_velocity(double t) const;
  // Both at once from one sincos (the soft rod-plate contact's sub-steps need both at every
  // kick); the values may differ from the two above in the last bit.
  struct PlateMotion {
    double height, velocity;
  };
  PlateMotion base_motion(double t) const;
  double max_sphere_radius() const;
};

} // namespace rodbead
