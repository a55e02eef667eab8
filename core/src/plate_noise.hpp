#pragma once
// The paper's rotational noise: each time a rod hits the base or the lid it gets
//     omega_z = eps * v_rel * eta,   eta = +-1 with equal probability,
// with v_rel the normal approach speed at the contact (mm/s) and eps in 1/mm, so omega_z is in
// rad/s. "Hits" means an impact (approach speed above the restitution threshold), not resting
// contact. A rod with several plate impacts in one step gets one kick, with the largest v_rel.
// With mode `set` (the default, the paper's wording "supply the rods with noisy angular velocity
// omega_z = ...") the kick replaces the z component of the angular velocity; with `add` it is
// added. eta comes from Philox keyed by (seed, rod id, the rod's impact counter): no loop-order
// dependence. With eps = 0 nothing is drawn.
#include <vector>

#include "contact_solver.hpp"

namespace rodbead {

struct NoiseScratch {
  std::vector<double> max_speed; // per rod, zero between steps
  std::vector<int> kicked;       // rods with an impact this step, in contact order
};

// `approach_speed` holds each contact's normal approach speed before the solve (same order as
// `contacts`; SolverWorkspace::approach_speed). Returns the number of random draws.
std::uint64_t apply_plate_noise(const Model& model, State& state,
                                const std::vector<Contact>& contacts,
                                const std::vector<double>& approach_speed, NoiseScratch& scratch);

// The z spin of rod `rod`, now wz, after its kick for an impact at normal approach speed
// `approach` (mm/s): one draw, counted in the rod's impact counter in `state`.
double kicked_spin(const Model& model, State& state, std::size_t rod, double approach, double wz);

} // namespace rodbead
