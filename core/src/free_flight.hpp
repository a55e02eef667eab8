#pragma once
// Free flight of the rods between contacts over one step: exact ballistic motion of the centre
// of mass under gravity and exact torque-free rotation (a symmetric top: its axis precesses
// about the constant angular momentum L at the rate |L| / I_perp). Beads are not stepped: they
// fly in closed form from their anchors (spheres.hpp).
#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

#include <cstdint>
#include <vector>

namespace rodbead {

// What a rod's free flight over one step needs that does not change until its next contact: the
// unit angular momentum and the sine and versine (1 - cos) of the step's rotation angle. A rod's
// entry is computed at its first flight after `forget` (a contact, a projection or a change from
// outside changes its angular velocity or axis, and with them L).
struct RodFlights {
  struct Flight {
    Vec3 unit_momentum;
    double momentum = 0, sine = 0, versine = 0;
    bool known = false;
  };
  std::vector<Flight> flight;
  std::vector<std::int32_t> turning; // scratch of free_flight_rods: the rods with L != 0
  void forget(std::size_t rod) { flight[rod].known = false; }
  void forget_all() {
    for (Flight& f : flight)
      f.known = false;
  }
};

// Flies every rod over dt. At a rod's first flight after `forget` its |omega| is written to
// spin[rod], for the schedules' swing bounds until the rod's next contact: |omega| is constant
// in torque-free flight, and the axis turns by the same angle at every step of the flight; the
// stepped omega drifts from it by round-off only (tests/core/test_free_flight.cpp).
void free_flight_rods(const Model& model, RodState& rods, double dt, RodFlights& flights,
                      std::vector<double>& spin);

// One rod's pose and velocities.
struct RodMotion {
  Vec3 position, velocity, axis, angular_velocity;
};
// The same free flight for one rod over any duration t (negative: back in time), with L computed
// afresh (rod_impacts.hpp flies a rod to and between its impact times).
RodMotion fly_rod(const Model& model, const RodMotion& rod, double t);

} // namespace rodbead
