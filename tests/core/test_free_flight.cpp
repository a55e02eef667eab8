// Free flight of the rods (core/src/free_flight.cpp) against the exact torque-free symmetric top:
// the angular momentum L is constant, the axis turns rigidly about L at the rate |L| / I_perp
// (Rodrigues' formula), the kinetic energy is constant, and the centre follows its parabola.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bodies.hpp"
#include "free_flight.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using rodbead::testing::model_with;

namespace {

Model one_rod_model() {
  return model_with({{"rods", {{"count", 1}}}, {"box", {{"L", 4}}}});
}

// v turned about the unit vector n by the angle phi.
Vec3 turned(const Vec3& v, const Vec3& n, double phi) {
  return v * std::cos(phi) + n.cross(v) * std::sin(phi) + n * (n.dot(v) * (1 - std::cos(phi)));
}

struct Flight {
  double spin_along_axis, spin_across; // rad/s: w . a and the part of w perpendicular to a
};

// Flies one rod for `steps` steps of `dt` and returns the largest deviation of its axis from the
// exact one (and checks L, the energy and the centre at the end).
double axis_error(const Flight& f, double dt, int steps) {
  const Model m = one_rod_model();
  RodState rods;
  rods.resize(1);
  const Vec3 a0 = Vec3(0.6, 0.8, 0.05).normalized();
  const Vec3 across = a0.cross(Vec3::UnitZ()).normalized();
  rods.axis[0] = a0;
  rods.angular_velocity[0] = f.spin_along_axis * a0 + f.spin_across * across;
  rods.position[0] = Vec3(3, 4, 0.6);
  rods.velocity[0] = Vec3(10, -20, 30);
  const double ip = m.rod.inertia_perp, ia = m.rod.inertia_axis;
  const Vec3 L0 = rod_angular_momentum(ip, ia, rods.angular_velocity[0], a0);
  const double energy0 = 0.5 * rods.angular_velocity[0].dot(L0);
  const Vec3 n = L0.normalized();
  RodFlights flights;
  std::vector<double> spin(1, -1.0);
  double worst = 0, spin_drift = 0;
  for (int k = 1; k <= steps; ++k) {
    free_flight_rods(m, rods, dt, flights, spin);
    worst = std::max(worst, (rods.axis[0] - turned(a0, n, L0.norm() / ip * k * dt)).norm());
    spin_drift = std::max(spin_drift, std::abs(rods.angular_velocity[0].norm() - spin[0]));
  }
  // |omega| is constant in torque-free flight: the spin taken at the flight's start stands for it
  // in the schedules' bounds. The stepped omega drifts from it by round-off only (measured 8.6e-12
  // and 3.8e-12 relative after the 100,000 steps below, 1e-15 and 1e-14 after the large turns).
  EXPECT_LT(spin_drift, 1e-10 * spin[0]);
  std::printf("spin drift %.3g relative\n", spin_drift / spin[0]);
  const Vec3 L = rod_angular_momentum(ip, ia, rods.angular_velocity[0], rods.axis[0]);
  EXPECT_LT((L - L0).norm(), 1e-12 * L0.norm());
  // The energy, from w and the stepped axis: their round-off (measured 2.2e-12 relative at the
  // fastest spin below).
  EXPECT_NEAR(0.5 * rods.angular_velocity[0].dot(L), energy0, 1e-11 * energy0);
  const double t = steps * dt;
  const Vec3 x = Vec3(3, 4, 0.6) + Vec3(10, -20, 30) * t - Vec3(0, 0, 0.5 * m.gravity * t * t);
  // The centre is stepped (x += v dt): its rounding, ~1e-15 mm per step on coordinates of a few
  // mm, adds up over the steps (measured 1.7e-10 mm after 100,000).
  EXPECT_LT((rods.position[0] - x).norm(), 1e-15 * steps * 10);
  std::printf("axis error %.3g over %d steps of %g s\n", worst, steps, dt);
  return worst;
}

} // namespace

TEST(FreeFlight, SymmetricTopTurnsAboutItsAngularMomentum) {
  // 100,000 steps of 2.5 us (0.25 s) at the spins of a rod in the flock (tens of rad/s, rocking
  // and rolling) and at a fast 1800 rad/s across the axis (a turn of 4.5e-3 rad per step; the
  // Taylor branch's edge is 1e-2). Measured: 1.7e-12 and 1.0e-12 (the axis is a unit vector;
  // round-off growing with the steps). The bound, 1e-10, is below what leaving out the series' x^5
  // term would accumulate at the fast spin (1.5e-9: checked by dropping it).
  EXPECT_LT(axis_error({30, 40}, 2.5e-6, 100000), 1e-10);
  EXPECT_LT(axis_error({800, 1800}, 2.5e-6, 100000), 1e-10);
}

TEST(FreeFlight, LargeTurnsPerStepAreExactToo) {
  // Turns of 0.2 and 0.9 rad per step (beyond the series, where the library's sine is used):
  // still the exact rotation, to round-off (measured 5e-14 and 4e-13).
  EXPECT_LT(axis_error({100, 2000}, 1e-4, 2000), 1e-10);
  EXPECT_LT(axis_error({3000, 9000}, 1e-4, 2000), 1e-10);
}

TEST(FreeFlight, RodsTurnedInPairsAsEachAlone) {
  // free_flight_rods turns the rods two at a time in one SIMD register (an odd one out, and a
  // rod alone, in both lanes): each lane's operations do not depend on the other's, so five rods
  // flown together, one of them not spinning, end bitwise where each ends flown alone. (Checked
  // to fail with the second lane's axis taking one component from the first: rods 1 and 4, the
  // second lanes of the two pairs, differ after 1,000 steps.)
  const Model m = model_with({{"rods", {{"count", 5}}}, {"box", {{"L", 4}}}});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> spin(0, 60);
  RodState together;
  together.resize(5);
  for (std::size_t r = 0; r < 5; ++r) {
    together.axis[r] = Vec3(1.0 + 0.1 * r, 0.3 * r, 0.05).normalized();
    together.angular_velocity[r] =
        r == 2 ? Vec3(Vec3::Zero()) : Vec3(spin(rng), spin(rng), spin(rng));
    together.position[r] = Vec3(r, 1, 0.6);
    together.velocity[r] = Vec3(5, -3, 20);
  }
  const RodState start = together;
  RodFlights flights;
  std::vector<double> spins(5);
  for (int k = 0; k < 1000; ++k)
    free_flight_rods(m, together, 2.5e-6, flights, spins);
  for (std::size_t r = 0; r < 5; ++r) {
    RodState alone;
    alone.resize(1);
    alone.axis[0] = start.axis[r];
    alone.angular_velocity[0] = start.angular_velocity[r];
    alone.position[0] = start.position[r];
    alone.velocity[0] = start.velocity[r];
    RodFlights own;
    std::vector<double> own_spin(1);
    for (int k = 0; k < 1000; ++k)
      free_flight_rods(m, alone, 2.5e-6, own, own_spin);
    EXPECT_EQ(alone.axis[0], together.axis[r]) << "rod " << r;
    EXPECT_EQ(alone.angular_velocity[0], together.angular_velocity[r]) << "rod " << r;
    EXPECT_EQ(alone.position[0], together.position[r]) << "rod " << r;
  }
}
