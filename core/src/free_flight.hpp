#pragma once
// Free flight between contacts: exact ballistic motion under gravity for every centre of mass,
// and exact torque-free rotation of each rod (a symmetric top: its axis precesses about the
// constant angular momentum L at the rate |L| / I_perp). Beads keep their angular velocity.
#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

void free_flight_rods(const Model& model, RodState& rods, double dt);
void free_flight_beads(const Model& model, BeadState& beads, double dt);

} // namespace rodbead
