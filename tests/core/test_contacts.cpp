// The narrow phase's rod-plate window (solver.rod_plate_window, core/src/contacts.cpp): a nearly
// flat rod falling onto a still base, frictionless. Its seven tail spheres reach the base within
// 3.6 us of one another. Without a window, the first one is an eccentric impact alone, and the
// spheres near the centre of mass still approach the base after it. With a window wider than
// that spread, the seven are one simultaneous impact, and the rigid body's answer is then
// determined (two planar degrees of freedom, seven targets u_k' = -e u_k on a line that a
// translation meets): the rod bounces as a whole, at e times its approach speed, without turning.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using rodbead::testing::model_with;

namespace {

constexpr double kApproach = 50; // mm/s
constexpr double kTilt = 1e-4;   // rad, the tail end lowest
constexpr int kTailSpheres = 7;

Model falling_rod_model(double window) {
  return model_with({{"rods", {{"count", 1}}},
                     {"plates", {{"amplitude", 0.0}, {"lid", false}}},
                     {"materials", {{"rod_plate", {{"mu", 0.0}, {"e", 0.3}}}}},
                     {"noise", {{"eps", 0.0}}},
                     {"solver", {{"rod_plate_window", window}, {"late_impacts", "first_order"}}},
                     {"time", {{"dt", 2.5e-7}, {"duration", 0.001}, {"output_interval", 0.001}}}});
}

// The rod, its lowest tail sphere 10 nm above the base, falling at kApproach.
State falling_rod(const Model& m) {
  State s = rodbead::testing::empty_state(m);
  s.rods.axis[0] = Vec3(std::cos(kTilt), 0, std::sin(kTilt)); // the head up: the tail lowest
  const double tail_z = m.rod.offset.front() * s.rods.axis[0].z();
  s.rods.position[0] = Vec3(5, 5, 1e-5 + m.rod.radius.front() - tail_z);
  s.rods.velocity[0] = Vec3(0, 0, -kApproach);
  return s;
}

// The vertical velocity (mm/s) of the contact point of tail sphere k, once the rod has left the
// base after its first impact.
struct Rebound {
  double vz, spin; // the rod's vertical velocity and |omega|
  double slowest;  // the least vertical velocity of a tail sphere's lowest point
};

Rebound rebound(double window) {
  const Model m = falling_rod_model(window);
  Simulator sim(m, falling_rod(m));
  for (int i = 0; i < 80; ++i) // 20 us: the impact (after 0.2 us of fall) and its aftermath
    sim.step();
  const State& s = sim.state();
  Rebound r{s.rods.velocity[0].z(), s.rods.angular_velocity[0].norm(), INFINITY};
  const Vec3 axis_rate = s.rods.angular_velocity[0].cross(s.rods.axis[0]);
  for (int k = 0; k < kTailSpheres; ++k)
    r.slowest =
        std::min(r.slowest, s.rods.velocity[0].z() + m.rod.offset[std::size_t(k)] * axis_rate.z());
  return r;
}

} // namespace

TEST(Contacts, RodPlateWindowMakesANearlyFlatImpactSimultaneous) {
  ASSERT_EQ(falling_rod_model(0).rod.radius[kTailSpheres - 1], falling_rod_model(0).rod.radius[0]);
  // The spread of the tail spheres' arrival: 6 spacings times the tilt, at kApproach.
  const Model m = falling_rod_model(0);
  const double spread =
      (m.rod.offset[kTailSpheres - 1] - m.rod.offset[0]) * std::sin(kTilt) / kApproach;
  EXPECT_NEAR(spread, 3.59e-6, 0.01e-6);

  // With a window of 10 us, the rod leaves as a whole at e u, less gravity's pull over the 20 us
  // (0.196 mm/s), and does not turn: the seven contacts' first-order lateness corrections
  // (wall_impact: g tau_k, tau_k up to the 3.6 us spread) differ by up to 0.035 mm/s, which
  // over their 1.8 mm of lever allows 0.02 rad/s (measured: 14.7956 mm/s, 0.0077 rad/s).
  const Rebound together = rebound(1e-5);
  EXPECT_NEAR(together.vz, 0.3 * kApproach - m.gravity * 2e-5, 0.02);
  EXPECT_LT(together.spin, 0.02);
  EXPECT_GT(together.slowest, 0);

  // Without a window, the impacts come one at a time; after 20 us they have left the rod
  // spinning fast, at a different vertical speed.
  const Rebound sequence = rebound(0);
  std::printf("together: vz %.4f mm/s, |omega| %.3g rad/s; in sequence: vz %.4f, |omega| %.3g\n",
              together.vz, together.spin, sequence.vz, sequence.spin);
  EXPECT_GT(sequence.spin, 1.0);
  EXPECT_GT(std::abs(sequence.vz - together.vz), 1.0);
}
