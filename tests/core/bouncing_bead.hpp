#pragma once
// The bouncing bead on the vibrating base, shared by the plate tests and the accuracy study:
// the exact event-driven reference and the sub-step impact time of the engine's trajectory.
#include <vector>

#include "rodbead/model.hpp"
#include "rodbead/simulator.hpp"

namespace rodbead::testing {

// Exact event-driven reference: ballistic flight between impacts on the plate
// z_p(t) = a0 cos(w t) + a0, impact law v+ - V = -e (v- - V). Returns the first `count` impact
// times for a bead released at rest with its bottom h0 above the plate at t = 0.
inline std::vector<double> reference_impacts(const Model& m, double h0, int count) {
  const double g = m.gravity, r = m.bead_radius, e = m.bead_wall.e;
  double t0 = 0, z0 = m.base_height(0) + h0 + r, v0 = 0;
  std::vector<double> impacts;
  auto gap = [&](double t) {
    const double dt = t - t0;
    return z0 + v0 * dt - 0.5 * g * dt * dt - r - m.base_height(t);
  };
  while (int(impacts.size()) < count) {
    double a = t0 + 1e-9, step = 1e-6;
    while (gap(a + step) > 0)
      a += step; // bracket the first crossing
    double b = a + step;
    for (int i = 0; i < 200; ++i) { // bisection to round-off
      const double mid = 0.5 * (a + b);
      (gap(mid) > 0 ? a : b) = mid;
    }
    const double t = 0.5 * (a + b);
    const double v = v0 - g * (t - t0), plate_v = m.base_velocity(t);
    impacts.push_back(t);
    z0 = r + m.base_height(t);
    v0 = plate_v - e * (v - plate_v);
    t0 = t;
  }
  return impacts;
}

// The time within a step starting at t (bead centre height z, vertical velocity vz) at which the
// bead's ballistic flight meets the plate; t itself if it already touched at the start.
inline double impact_time_in_step(const Model& m, double t, double z, double vz) {
  auto gap = [&](double tau) {
    return z + vz * tau - 0.5 * m.gravity * tau * tau - m.bead_radius - m.base_height(t + tau);
  };
  double lo = 0, hi = m.dt;
  if (gap(lo) <= 0)
    return t;
  for (int i = 0; i < 100; ++i)
    (gap(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  return t + hi;
}

// A simulator holding one bead released at rest with its bottom h0 above the plate at t = 0.
inline Simulator released_bead(const Model& m, double h0) {
  State s;
  s.beads.resize(1);
  s.beads.position[0] = Vec3(20, 20, m.base_height(0) + m.bead_radius + h0);
  return Simulator(m, s);
}

// Steps `sim` (one bead) until `count` impacts or 0.2 s; returns the impact times of the engine's
// trajectory: in each step where the vertical velocity jumps up, the time within the step at
// which the ballistic flight from the step's start meets the plate (so that a comparison
// measures the dynamics, not the time grid).
inline std::vector<double> engine_impacts(Simulator& sim, int count) {
  const Model& m = sim.model();
  std::vector<double> impacts;
  while (int(impacts.size()) < count && sim.state().time < 0.2) {
    const double t = sim.state().time, z = sim.state().beads.position[0].z();
    const double vz = sim.state().beads.velocity[0].z();
    sim.step();
    if (sim.state().beads.velocity[0].z() > vz)
      impacts.push_back(impact_time_in_step(m, t, z, vz));
  }
  return impacts;
}

} // namespace rodbead::testing
