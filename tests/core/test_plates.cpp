// Beads and the vibrating base: resting contact without creep, the bouncing bead against an exact
// event-driven reference, and no horizontal forcing from horizontal plates.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <cstdio>

#include "bouncing_bead.hpp"
#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using rodbead::testing::model_with;

TEST(Plates, BeadAtRestOnStillPlateStaysAtRest) {
  const Model m = model_with({{"beads", {{"count", 1}}}, {"plates", {{"amplitude", 0.0}}}});
  State s = rodbead::testing::empty_state(m);
  const Vec3 start(20, 20, m.bead_radius); // base at z = 0 when a0 = 0
  s.beads.position[0] = start;
  Simulator sim(m, s);
  const int steps = int(1.0 / m.dt); // one simulated second
  double worst_drift = 0, worst_speed = 0;
  for (int i = 0; i < steps; ++i) {
    sim.step();
    worst_drift = std::max(worst_drift, (sim.state().beads.position[0] - start).norm());
    worst_speed = std::max(worst_speed, sim.state().beads.velocity[0].norm());
  }
  // Each step gravity opens an overlap of g dt^2 / 2 = 1.2e-7 mm, closed exactly by projection;
  // measured drift 0 and speed 0 (no jitter: approach g dt = 0.05 mm/s is below the threshold).
  EXPECT_LT(worst_drift, 1e-12);
  EXPECT_LT(worst_speed, 1e-12);
}

TEST(Plates, SlidingBeadRollsAtFiveSeventhsOfItsSpeed) {
  // A bead launched sliding (v0, no spin) on a still plate rests on it, so it rides
  // (neighbour_list.hpp). Friction mu m g slows the centre and spins the bead up until the contact
  // point sticks: for a solid sphere the slip falls at (7/2) mu g, so rolling starts at
  // t = 2 v0 / (7 mu g) with v = 5 v0 / 7 and omega = v / r, and stays. The rider's
  // impulses apply m g dt per step exactly, so the time is right to a step; the lever arm is
  // r less the overlap g dt^2 / 2 = 1.2e-7 mm, which moves v and omega r by ~3e-7 relative.
  // (Checked to fail with the lever arm of the wrong sign: the bead spins the wrong way round and
  // its contact point never sticks.)
  const double mu = 0.1, v0 = 20;
  const Model m = model_with({{"beads", {{"count", 1}}},
                              {"plates", {{"amplitude", 0.0}}},
                              {"materials", {{"bead_wall", {{"mu", mu}}}}}});
  State s = rodbead::testing::empty_state(m);
  s.beads.position[0] = Vec3(20, 20, m.bead_radius);
  s.beads.velocity[0] = Vec3(v0, 0, 0);
  Simulator sim(m, s);
  const double rolls_at = 2 * v0 / (7 * mu * m.gravity);
  const int steps = int(2 * rolls_at / m.dt);
  double stuck_at = -1;
  for (int i = 1; i <= steps; ++i) {
    sim.step();
    const State& now = sim.state();
    const double slip =
        now.beads.velocity[0].x() - m.bead_radius * now.beads.angular_velocity[0].y();
    if (stuck_at < 0 && std::abs(slip) < 1e-6 * v0)
      stuck_at = now.time;
  }
  const State& end = sim.state();
  EXPECT_NEAR(stuck_at, rolls_at, 1.01 * m.dt);
  EXPECT_NEAR(end.beads.velocity[0].x(), 5 * v0 / 7, 1e-6 * v0);
  EXPECT_NEAR(m.bead_radius * end.beads.angular_velocity[0].y(), 5 * v0 / 7, 1e-6 * v0);
  EXPECT_NEAR(end.beads.velocity[0].y(), 0, 1e-12);
  EXPECT_NEAR(end.beads.position[0].z(), m.bead_radius, 1e-9);
}

namespace {

std::vector<double> engine_impacts(double dt, double h0, int count,
                                   const char* late_impacts = "end_of_step") {
  const Model m = model_with({{"beads", {{"count", 1}}},
                              {"plates", {{"lid", false}}},
                              {"solver", {{"late_impacts", late_impacts}}},
                              {"time", {{"dt", dt}, {"output_interval", 0.01}}}});
  Simulator sim = rodbead::testing::released_bead(m, h0);
  return rodbead::testing::engine_impacts(sim, count);
}

double worst_error(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

} // namespace

namespace {

// Appends to `errors` the worst impact-time error over the first three impacts of a bead released
// 0.2 mm above the vibrating base, against the exact event-driven reference, at each dt of kSteps
// (later impacts chatter: intervals shrink and errors are amplified).
constexpr double kSteps[] = {8e-6, 4e-6, 2e-6, 1e-6};

void impact_time_errors(const char* late_impacts, std::vector<double>& errors) {
  const Model m = model_with({{"beads", {{"count", 1}}}, {"plates", {{"lid", false}}}});
  const double h0 = 0.2;
  const int impacts = 3;
  const auto reference = rodbead::testing::reference_impacts(m, h0, impacts);
  for (double dt : kSteps) {
    const auto engine = engine_impacts(dt, h0, impacts, late_impacts);
    ASSERT_EQ(engine.size(), reference.size()) << "dt " << dt;
    errors.push_back(worst_error(engine, reference));
    std::printf("%s, dt %g s: worst impact-time error %.3g s\n", late_impacts, dt, errors.back());
  }
}

} // namespace

TEST(Plates, BouncingBeadMatchesEventDrivenReference) {
  // An impact is resolved at the end of the step in which the overlap opens, with the plate's
  // position and velocity of that moment: an O(dt) error in the next flight, amplified by the
  // bounce sequence. Measured worst errors over the first three impacts: 30, 7.0, 7.0, 3.8 us
  // for dt = 8, 4, 2, 1 us (which step an impact falls in makes single halvings noisy).
  std::vector<double> errors;
  ASSERT_NO_FATAL_FAILURE(impact_time_errors("end_of_step", errors));
  for (std::size_t i = 0; i < errors.size(); ++i)
    EXPECT_LT(errors[i], 5 * kSteps[i]) << "dt " << kSteps[i];
  // First order overall: 8x smaller dt, error down by 8 (measured); require at least 4.
  EXPECT_LT(errors.back(), 0.25 * errors.front());
}

TEST(Plates, LateImpactsSolvedAsTheyHappenedAreSecondOrder) {
  // solver.late_impacts = "first_order": an impact found at the end of its step is solved as it
  // happened, tau = -gap / approach earlier (wall_impact, core/src/contact_solver.hpp): against
  // the plate's velocity of that moment less g tau, and the bead left where its rebound has
  // carried it. What is left is second order in dt. Measured worst errors over the first three
  // impacts: 0.20, 0.020, 0.020, 0.0040 us for dt = 8, 4, 2, 1 us, 150 to 1,000 times below
  // end_of_step's (the test above).
  std::vector<double> errors;
  ASSERT_NO_FATAL_FAILURE(impact_time_errors("first_order", errors));
  for (std::size_t i = 0; i < errors.size(); ++i)
    EXPECT_LT(errors[i], 0.1 * kSteps[i]) << "dt " << kSteps[i];
  // Second order overall: 8x smaller dt, error down by 50 (measured); require at least 16.
  EXPECT_LT(errors.back(), errors.front() / 16);
}

TEST(Plates, HorizontalPlatesNeverPushSideways) {
  // Beads between the vibrating plates with a small horizontal velocity (or none). Normal
  // impulses from horizontal plates pass through a sphere's centre along z, so they never touch
  // v_xy or omega; friction only dissipates. Hence E_h = m |v_xy|^2 / 2 + I |omega|^2 / 2 never
  // grows (the speed alone may: a bead with top-spin is thrown forward by the base), and a bead
  // without horizontal motion never moves sideways.
  const Model m = model_with({{"beads", {{"count", 2}}}, {"box", {{"L", 20}}}});
  State s = rodbead::testing::empty_state(m);
  s.beads.position[0] = Vec3(20, 20, m.base_height(0) + m.bead_radius + 0.1);
  s.beads.position[1] = Vec3(60, 60, m.base_height(0) + m.bead_radius + 0.05);
  s.beads.velocity[0] = Vec3(1.0, -0.5, 0);
  Simulator sim(m, s);
  auto horizontal_energy = [&](const State& st) {
    const Vec3& v = st.beads.velocity[0];
    return 0.5 * m.bead_mass * (v.x() * v.x() + v.y() * v.y()) +
           0.5 * m.bead_inertia * st.beads.angular_velocity[0].squaredNorm();
  };
  double energy = horizontal_energy(sim.state());
  const double start = energy;
  for (int i = 0; i < 100000; ++i) {
    sim.step();
    const double now = horizontal_energy(sim.state());
    ASSERT_LE(now, energy * (1 + 1e-12)) << "step " << i;
    energy = now;
  }
  EXPECT_LT(energy, start); // friction did act
  EXPECT_EQ(sim.state().beads.position[1].x(), 60.0);
  EXPECT_EQ(sim.state().beads.position[1].y(), 60.0);
}
