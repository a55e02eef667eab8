#pragma once
// Free flight of the rods between contacts over one step: exact ballistic motion of the centre
// of mass under gravity and exact torque-free rotation (a symmetric top: its axis precesses
// about the constant angular momentum L at the rate |L| / I_perp). Beads are not stepped: they
// fly in closed form from their anchors (spheres.hpp).
#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

void free_flight_rods(const Model& model, RodState& rods, double dt);

} // namespace rodbead
