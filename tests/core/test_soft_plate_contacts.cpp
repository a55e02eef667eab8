// Soft rod-plate contact (solver.rod_plate_contact = "soft", core/src/soft_plate_contacts.hpp):
// a lone eccentric contact against the rigid impact it tends to, a nearly flat landing whose
// outcome is continuous in the tilt (the impulses' is not), a rod resting on a still plate, a rod
// squeezed between the vibrating plates, energy never gained, and a resumed run continuing
// bitwise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using rodbead::testing::model_with;

namespace {

nlohmann::json soft_scene(double contact_time, double dt, double e, double mu, double gravity) {
  return {{"rods", {{"count", 1}}},
          {"plates", {{"amplitude", 0.0}, {"lid", false}}},
          {"gravity", gravity},
          {"materials", {{"rod_plate", {{"mu", mu}, {"e", e}}}}},
          {"noise", {{"eps", 0.0}}},
          {"solver",
           {{"rod_plate_contact", "soft"},
            {"rod_plate_contact_time", contact_time},
            {"restitution_threshold", 0.01}}},
          {"time", {{"dt", dt}, {"duration", 0.01}, {"output_interval", 0.01}}}};
}

// A rod with its axis in the x-z plane at `tilt` (the head up), its lowest sphere `height` above
// the base, falling at `speed`.
State falling_rod(const Model& m, double tilt, double height, double speed) {
  State s = rodbead::testing::empty_state(m);
  s.rods.axis[0] = Vec3(std::cos(tilt), 0, std::sin(tilt));
  const double tail_z = m.rod.offset.front() * s.rods.axis[0].z();
  s.rods.position[0] = Vec3(5, 5, height + m.rod.radius.front() - tail_z);
  s.rods.velocity[0] = Vec3(0, 0, -speed);
  return s;
}

State run(const Model& m, State start, double duration) {
  Simulator sim(m, std::move(start));
  const long steps = std::lround(duration / m.dt);
  for (long i = 0; i < steps; ++i)
    sim.step();
  return sim.state();
}

} // namespace

TEST(SoftPlateContacts, LoneEccentricContactTendsToTheRigidImpact) {
  // The tail sphere alone hits a still base (no gravity, frictionless) with the rod at 30
  // degrees. Rigid, Newton: j = (1 + e) u / (1 / M + x^2 / I_perp), x = s_0 cos(theta) its lever
  // along the plate; then v_z = -u + j / M, omega_y = -x j / I_perp (x < 0: the rod turns head
  // down). The soft contact gives that up to its sub-steps' error and the rod's turn during the
  // contact (omega T <= 5e-4 rad). Measured errors of v_z / u and omega_y (relative), e = 0.1,
  // dt = T / 8, the default one Newton pass: 1.4e-4 / 2.6e-4 at 50 sub-steps per contact time (T
  // = 20 us), 2.5e-5 / 4.9e-5 at 800; T = 2 us: 2.2e-4 / 4.2e-4 and 2.9e-6 / 5.6e-6 (the plain
  // fixed-point pass of before: 1.3e-4 / 2.6e-4, 2.4e-5 / 4.6e-5, 7.2e-5 / 1.4e-4, 1.4e-6 / 2.8e-6;
  // two of them 1.5e-4 / 2.8e-4 at 50). (Before each kick's
  // force was integrated over the part of its window in contact: 2.1e-3 / 4.0e-3 at 50, 6.1e-5 /
  // 1.2e-4 at 800.) At e = 0 the contact, critically damped, lasts longer and the rod turns more
  // during it: 1.6e-4 / 3.6e-4 at 50 and 800, T = 20 us.
  const double tilt = M_PI / 6, u = 50;
  for (const double e : {0.1, 0.5, 0.0})
    for (const double T : {2e-5, 2e-6})
      for (const int substeps : {50, 800}) {
        nlohmann::json scene = soft_scene(T, T / 8, e, 0.0, 0.0);
        scene["solver"]["rod_plate_contact_substeps"] = substeps;
        const Model m = model_with(scene);
        const State s = run(m, falling_rod(m, tilt, 1e-4, u), 1e-4 / u + 4 * T);
        const double x = m.rod.offset.front() * std::cos(tilt);
        const double j = (1 + e) * u / (1 / m.rod.mass + x * x * m.rod.inverse_inertia_perp);
        const double vz = -u + j / m.rod.mass, wy = -x * j * m.rod.inverse_inertia_perp;
        const double tolerance = substeps == 50 ? 1e-3 : 3e-4;
        EXPECT_NEAR(s.rods.velocity[0].z(), vz, tolerance * u)
            << "e " << e << " T " << T << " n " << substeps;
        EXPECT_NEAR(s.rods.angular_velocity[0].y(), wy, 2 * tolerance * std::abs(wy))
            << "e " << e << " T " << T << " n " << substeps;
      }
}

TEST(SoftPlateContacts, NearlyFlatLandingIsContinuousInTheTilt) {
  // The rigid impulses give a frictionless rod landing at 50 mm/s a spin of 15.4 rad/s at every
  // tilt from 1e-6 to 1e-3 rad when its spheres are taken one at a time, and none when they are
  // taken together (tests/core/test_contacts.cpp): no limit as the tilt goes to zero. With a
  // contact of 20 us the spin after the landing grows with the tilt from the flat landing's.
  // Measured (omega_y, rad/s, at tilt 0, 1e-6, 1e-5, 1e-4, 1e-3 rad; one Newton pass, the
  // default): 800 sub-steps per contact time 0.289, 0.376, 1.180, 9.156, 13.32; 3200: 0.288,
  // 0.376, 1.180, 9.155, 13.32; 200: 0.308, 0.391, 1.192, 9.164, 13.32; 100: 0.321, 0.391, 1.228,
  // 9.190, 13.32; the default 50: 0.723, 0.836, 1.450, 9.287, 13.33; 25: 0.820, 0.901, 1.650,
  // 9.513, 13.35 (the plain fixed-point pass of before: 800 0.286, ..., 13.320; 50 0.075, 0.233,
  // 0.874, 8.750, its passes converging in alternation to 0.649 at tilt 0). The error of n
  // sub-steps per contact time is in docs/ACCURACY.md (iv j). Flat, the seven
  // contacts act as one and are overdamped together (each has the damping that makes it alone
  // restitute e, so together they have sqrt(7) times a lone contact's damping ratio): the rod lands
  // nearly dead (0.8 mm/s back).
  const double u = 50;
  const double tilts[5] = {0.0, 1e-6, 1e-5, 1e-4, 1e-3};
  double spin[5];
  for (int i = 0; i < 5; ++i) {
    nlohmann::json scene = soft_scene(2e-5, 2.5e-6, 0.1, 0.0, 0.0);
    scene["solver"]["rod_plate_contact_substeps"] = 800;
    const Model m = model_with(scene);
    spin[i] = run(m, falling_rod(m, tilts[i], 1e-4, u), 2e-4).rods.angular_velocity[0].y();
  }
  std::printf("spin after landing at tilt 0, 1e-6, 1e-5, 1e-4, 1e-3 rad: %.4g %.4g %.4g %.4g %.4g "
              "rad/s\n",
              spin[0], spin[1], spin[2], spin[3], spin[4]);
  EXPECT_LT(std::abs(spin[0]), 0.5);
  EXPECT_LT(std::abs(spin[1] - spin[0]), 0.3);
  for (int i = 1; i < 5; ++i)
    EXPECT_GT(spin[i], spin[i - 1]) << tilts[i];
  EXPECT_LT(spin[4], 15.0);
}

TEST(SoftPlateContacts, RodAtRestOnAStillPlateStaysAtRest) {
  // Flat on its tail spheres, at rest, with gravity and the default friction: it sinks into the
  // springs by about M g / (7 k) ~ 7e-8 mm, tips by 6e-8 rad (the springs' centroid is not under
  // the centre of mass) and stays: 2.3e-9 mm of creep over 0.05 s (0.05 nm/s). With the plain
  // fixed-point predictor of before, the regularised friction chattered at the sub-steps and let
  // it creep 1.2-1.5e-6 mm (25-31 nm/s) along the axis; with mu = 0 the pose is fixed to
  // round-off.
  const Model m = model_with(soft_scene(2e-5, 2.5e-6, 0.1, 0.03, 9810.0));
  Simulator sim(m, falling_rod(m, 0.0, 0.0, 0.0));
  for (int i = 0; i < 20000; ++i)
    sim.step();
  const Vec3 x = sim.state().rods.position[0], axis = sim.state().rods.axis[0];
  for (int i = 0; i < 20000; ++i)
    sim.step();
  const State& s = sim.state();
  EXPECT_LT(s.rods.velocity[0].norm(), 1e-3);
  EXPECT_LT(s.rods.angular_velocity[0].norm(), 1e-3);
  EXPECT_LT((s.rods.position[0] - x).norm(), 1e-7);
  EXPECT_LT((s.rods.axis[0] - axis).norm(), 1e-9);
  EXPECT_NEAR(s.rods.position[0].z(), m.rod.radius.front(), 1e-6);
  EXPECT_NEAR(s.rods.axis[0].z(), 0.0, 1e-6);
}

TEST(SoftPlateContacts, RodSqueezedBetweenVibratingPlatesStaysPhysical) {
  // Across the gap from base to lid: the tail's bottom on the base, the head's top near the lid,
  // at the default vibration, e and mu, with noise: 0.2 s.
  Model m = model_with({{"rods", {{"count", 1}}},
                        {"solver", {{"rod_plate_contact", "soft"}}},
                        {"time", {{"dt", 2.5e-6}, {"duration", 0.2}, {"output_interval", 0.2}}}});
  // The tilt at which the rod's highest sphere top is 1e-5 mm under the lid with the tail's
  // bottom on the base (bisection: the highest top grows with the tilt).
  auto top = [&](double tilt) {
    double highest = -1e9;
    for (std::size_t k = 0; k < m.rod.radius.size(); ++k)
      highest = std::max(highest, m.rod.radius.front() +
                                      (m.rod.offset[k] - m.rod.offset.front()) * std::sin(tilt) +
                                      m.rod.radius[k]);
    return highest;
  };
  double lo = 0, hi = 0.5;
  for (int i = 0; i < 60; ++i)
    (top(0.5 * (lo + hi)) < m.gap - 1e-5 ? lo : hi) = 0.5 * (lo + hi);
  State s0 = rodbead::testing::empty_state(m);
  s0.rods.axis[0] = Vec3(std::cos(lo), 0, std::sin(lo));
  s0.rods.position[0] = Vec3(
      5, 5, m.base_height(0) + m.rod.radius.front() - m.rod.offset.front() * s0.rods.axis[0].z());
  Simulator sim(m, s0);
  double deepest = 0;
  for (int i = 0; i < 80000; ++i) {
    sim.step();
    deepest = std::max(deepest, sim.state().diagnostics.max_overlap_over_diameter);
    if (i % 1000 == 0) {
      ASSERT_NO_THROW(sim.check_health()) << "step " << i;
    }
  }
  const State& s = sim.state();
  EXPECT_TRUE(s.rods.velocity[0].allFinite());
  EXPECT_LT(s.rods.velocity[0].norm(), 500.0); // mm/s: ten times the plate's peak speed
  // The springs' overlap at the plates' 6.44 g: ~1e-4 of a diameter.
  EXPECT_LT(deepest, 1e-2);
  EXPECT_GT(s.work.soft_plate_rods, 0u);
}

TEST(SoftPlateContacts, NeverGainsEnergyBetweenStillPlates) {
  // A tilted, spinning rod dropped between still plates, with friction: its energy (kinetic and
  // gravitational) at the steps where no sphere touches a plate never grows (to 1e-9 relative:
  // the leapfrog's error over a contact is far smaller).
  Model m = model_with({{"rods", {{"count", 1}}},
                        {"plates", {{"amplitude", 0.0}}},
                        {"noise", {{"eps", 0.0}}},
                        {"solver", {{"rod_plate_contact", "soft"}}},
                        {"time", {{"dt", 2.5e-6}, {"duration", 0.1}, {"output_interval", 0.1}}}});
  State s0 = falling_rod(m, 0.02, 0.05, 30); // every sphere clear of the lid
  s0.rods.angular_velocity[0] = Vec3(3, -40, 20);
  s0.rods.velocity[0] += Vec3(12, -7, 0);
  Simulator sim(m, s0);
  auto energy = [&](const State& s) {
    return rodbead::testing::rod_energy(m, s) + m.rod.mass * m.gravity * s.rods.position[0].z();
  };
  double last = energy(sim.state());
  const double start = last;
  int free_samples = 0;
  for (int i = 0; i < 40000; ++i) {
    sim.step();
    const State& s = sim.state();
    bool touching = false;
    for (std::size_t k = 0; k < m.rod.radius.size(); ++k) {
      const double z = s.rods.position[0].z() + m.rod.offset[k] * s.rods.axis[0].z();
      touching |= z - m.rod.radius[k] < m.base_height(s.time) + 1e-9 ||
                  z + m.rod.radius[k] > m.base_height(s.time) + m.gap - 1e-9;
    }
    if (touching)
      continue;
    const double now = energy(s);
    ASSERT_LE(now, last + 1e-9 * start) << "step " << i;
    last = now;
    ++free_samples;
  }
  EXPECT_GT(free_samples, 1000);
  EXPECT_LT(last, 0.9 * start); // it did dissipate (measured: to 0.70 of its start)
}

TEST(SoftPlateContacts, ResumedRunContinuesBitwise) {
  // Rods alone at the paper's density, vibrated, with noise: a run restarted from its state at
  // step 4,000 (fresh workspace: the rods in contact measured afresh) against the uninterrupted.
  const Model m =
      model_with({{"rods", {{"area_fraction", 0.11}}},
                  {"box", {{"L", 4}}},
                  {"solver", {{"rod_plate_contact", "soft"}}},
                  {"time", {{"dt", 2.5e-6}, {"duration", 0.02}, {"output_interval", 0.02}}}});
  Simulator whole(m);
  for (int i = 0; i < 4000; ++i)
    whole.step();
  whole.synchronise(); // as at a frame, where checkpoints are written
  Simulator resumed(m, whole.state());
  for (int i = 0; i < 4000; ++i) {
    whole.step();
    resumed.step();
  }
  const State &a = whole.state(), &b = resumed.state();
  ASSERT_GT(a.work.soft_plate_rods, 0u);
  for (std::size_t r = 0; r < a.rods.size(); ++r) {
    EXPECT_EQ(a.rods.position[r], b.rods.position[r]) << r;
    EXPECT_EQ(a.rods.velocity[r], b.rods.velocity[r]) << r;
    EXPECT_EQ(a.rods.angular_velocity[r], b.rods.angular_velocity[r]) << r;
  }
}
