// Cost follows the scene, read from the State's work counters after stepping a Simulator: no
// rods no rod work, no beads no bead work, no lid no lid pass, eps = 0 no random numbers, no
// lateral boundary no boundary pass (and with one, particles stay inside it).
#include <gtest/gtest.h>

#include <cmath>

#include "rodbead/scene.hpp"
#include "rodbead/simulator.hpp"

using namespace rodbead;
using nlohmann::json;

namespace {

// 10 ms at 5 us (the step the counts below were read at), a frame every 1 ms.
json short_run() {
  return {{"dt", 5e-6}, {"duration", 0.01}, {"output_interval", 0.001}};
}

json scene(int rods, int beads) {
  return {{"box", {{"L", 4}}},
          {"rods", {{"count", rods}}},
          {"beads", {{"count", beads}}},
          {"time", short_run()}};
}

json with(json s, const json& patch) {
  s.merge_patch(patch);
  return s;
}

// Steps a simulator built from the scene's initial condition; returns its final state.
State stepped(const json& s, int steps) {
  Simulator sim(build_model(s, "cost scene"));
  for (int i = 0; i < steps; ++i)
    sim.step();
  sim.synchronise(); // as at a frame: every bead brought to now
  sim.check_health();
  return sim.state();
}

// Two plate periods at the scene's 5 us step: every rod is thrown off the base and lands again.
constexpr int kPeriods2 = 2000;

} // namespace

TEST(Cost, BeadsOnlyDoesNoRodWork) {
  const int steps = 50;
  const State s = stepped(scene(0, 20), steps);
  EXPECT_EQ(s.rods.size(), 0u);
  EXPECT_TRUE(s.rods.position.empty() && s.rods.velocity.empty() && s.rods.axis.empty() &&
              s.rods.angular_velocity.empty() && s.rods.plate_impacts.empty());
  EXPECT_EQ(s.work.rod_flights, 0u);
  EXPECT_GT(s.work.bead_flights, 0u);
  EXPECT_EQ(s.work.noise_draws, 0u); // eps is the default 0.015, but there are no rods
  EXPECT_EQ(s.beads.size(), 20u);
  EXPECT_GT(s.work.plate_checks, 0u);
}

TEST(Cost, RodsOnlyDoesNoBeadWork) {
  const int steps = 50;
  const State s = stepped(scene(3, 0), steps);
  EXPECT_EQ(s.beads.size(), 0u);
  EXPECT_TRUE(s.beads.position.empty() && s.beads.velocity.empty() &&
              s.beads.angular_velocity.empty());
  EXPECT_EQ(s.work.bead_flights, 0u);
  EXPECT_GT(s.work.rod_flights, 0u);
  EXPECT_GT(s.work.plate_checks, 0u);
}

TEST(Cost, NoLidNoLidPass) {
  const int steps = 50;
  const State without = stepped(with(scene(3, 20), {{"plates", {{"lid", false}}}}), steps);
  EXPECT_EQ(without.work.lid_checks, 0u);
  EXPECT_GT(without.work.plate_checks, 0u);
  const State with_lid = stepped(scene(3, 20), steps);
  EXPECT_GT(with_lid.work.lid_checks, 0u);
}

TEST(Cost, ZeroNoiseDrawsNoRandomNumbers) {
  const State quiet = stepped(with(scene(3, 20), {{"noise", {{"eps", 0.0}}}}), kPeriods2);
  EXPECT_EQ(quiet.work.noise_draws, 0u);
  for (std::size_t r = 0; r < quiet.rods.size(); ++r)
    EXPECT_EQ(quiet.rods.plate_impacts[r], 0u);
  // The same scene with noise: the rods hit the plates and each impact draws one number.
  const State noisy = stepped(scene(3, 20), kPeriods2);
  EXPECT_GT(noisy.work.noise_draws, 0u);
  std::uint64_t impacts = 0;
  for (std::size_t r = 0; r < noisy.rods.size(); ++r)
    impacts += noisy.rods.plate_impacts[r];
  EXPECT_EQ(impacts, noisy.work.noise_draws);
}

TEST(Cost, NoLateralBoundaryNoBoundaryPass) {
  const State s = stepped(scene(3, 20), 50);
  EXPECT_EQ(s.work.boundary_checks, 0u);
}

TEST(Cost, CircleAndAnnulusBoundariesArePassed) {
  const State circle = stepped(with(scene(3, 20), {{"boundary", {{"type", "circle"}}}}), 50);
  EXPECT_GT(circle.work.boundary_checks, 0u);
  const State annulus =
      stepped(with(scene(3, 20), {{"box", {{"L", 6}}},
                                  {"boundary", {{"type", "annulus"}, {"inner_diameter", 4.0}}}}),
              50);
  EXPECT_GT(annulus.work.boundary_checks, 0u);
}

namespace {

// Largest distance from the box centre reached by any sphere of any particle (centre distance
// plus radius), and the smallest (centre distance minus radius).
struct Reach {
  double outer = 0, inner = 1e300;
};

Reach reach(const Model& m, const State& s) {
  const double c = m.box_length / 2;
  Reach out;
  auto visit = [&](const Vec3& p, double radius) {
    const double d = std::hypot(p.x() - c, p.y() - c);
    out.outer = std::max(out.outer, d + radius);
    out.inner = std::min(out.inner, d - radius);
  };
  for (std::size_t i = 0; i < s.rods.size(); ++i)
    for (std::size_t k = 0; k < m.rod.offset.size(); ++k)
      visit(s.rods.position[i] + m.rod.offset[k] * s.rods.axis[i], m.rod.radius[k]);
  for (std::size_t i = 0; i < s.beads.size(); ++i)
    visit(s.beads.position[i], m.bead_radius);
  return out;
}

// The initial condition with every particle thrown radially at `speed` (mm/s), outward for even
// ids and inward for odd ones when `alternate`, and rods spinning: the walls are hit within ms.
State thrown(const Model& m, double speed, bool alternate) {
  State s = make_initial_state(m);
  const double c = m.box_length / 2;
  auto radial = [&](const Vec3& p, std::size_t id) {
    Vec3 d(p.x() - c, p.y() - c, 0);
    const double sign = alternate && id % 2 ? -1.0 : 1.0;
    return Vec3(sign * speed * d / d.norm());
  };
  for (std::size_t i = 0; i < s.rods.size(); ++i) {
    s.rods.velocity[i] = radial(s.rods.position[i], i);
    s.rods.angular_velocity[i] = Vec3(0, 0, 40);
  }
  for (std::size_t i = 0; i < s.beads.size(); ++i)
    s.beads.velocity[i] = radial(s.beads.position[i], s.rods.size() + i);
  return s;
}

Reach worst_reach(const Model& m, State start, int steps) {
  Simulator sim(m, std::move(start));
  Reach worst = reach(m, sim.state());
  for (int i = 0; i < steps; ++i) {
    sim.step();
    const Reach r = reach(m, sim.state());
    worst.outer = std::max(worst.outer, r.outer);
    worst.inner = std::min(worst.inner, r.inner);
  }
  sim.check_health();
  EXPECT_GT(sim.state().work.boundary_checks, 0u);
  return worst;
}

json disk_scene(double phi_r, double phi_b) {
  return {{"box", {{"L", 4}}},
          {"boundary", {{"type", "circle"}}},
          {"rods", {{"area_fraction", phi_r}}},
          {"beads", {{"area_fraction", phi_b}}},
          {"time", short_run()}};
}

} // namespace

TEST(Cost, InitialConditionInsideTheDisk) {
  const Model m = build_model(disk_scene(0.15, 0.45), "disk");
  EXPECT_LE(reach(m, make_initial_state(m)).outer, m.boundary_outer_radius);
}

TEST(Cost, NothingLeavesTheDisk) {
  // Sparse (3 rods, 51 beads in an 18 mm disk), every particle thrown outward at 300 mm/s: over
  // 10 ms they travel 3 mm, so those near the wall hit it; no sphere may cross it.
  const Model m = build_model(disk_scene(0.05, 0.10), "sparse disk");
  const Reach worst = worst_reach(m, thrown(m, 300, false), kPeriods2);
  EXPECT_LE(worst.outer, m.boundary_outer_radius + 1e-6)
      << "a sphere reached " << worst.outer << " mm from the centre, wall at "
      << m.boundary_outer_radius;
  EXPECT_GT(worst.outer, m.boundary_outer_radius - 1e-3) << "the wall was never reached";
  // Dense (9 rods, 228 beads) thrown outward: the crowd is squeezed against the wall; residual
  // overlap after projection is allowed up to 2.5% of a bead diameter (measured 0.011 mm).
  const Model dense = build_model(disk_scene(0.15, 0.45), "dense disk");
  const Reach crowd = worst_reach(dense, thrown(dense, 300, false), kPeriods2);
  EXPECT_LE(crowd.outer, dense.boundary_outer_radius + 0.02)
      << "a sphere reached " << crowd.outer << " mm from the centre, wall at "
      << dense.boundary_outer_radius;
}

TEST(Cost, NothingEntersTheAnnulusCoreOrLeavesIt) {
  const json s = {{"box", {{"L", 6}}},
                  {"boundary", {{"type", "annulus"}, {"inner_diameter", 4.0}}},
                  {"rods", {{"area_fraction", 0.05}}},
                  {"beads", {{"area_fraction", 0.10}}},
                  {"time", short_run()}};
  const Model m = build_model(s, "annulus");
  ASSERT_GT(m.rod_count, 0u);
  const Reach start = reach(m, make_initial_state(m));
  EXPECT_GE(start.inner, m.boundary_inner_radius);
  EXPECT_LE(start.outer, m.boundary_outer_radius);
  const Reach worst = worst_reach(m, thrown(m, 300, true), kPeriods2);
  // Thrown at 300 mm/s (six times the plate's peak speed) some sphere ends up to 0.0105 mm inside
  // a wall (measured), where it is squeezed between a wall and other particles and the overlap
  // projection hits its sweep cap; the diagnostics record it (max_overlap_over_diameter). Bound:
  // 2.5 % of a bead diameter, as for the dense disk.
  EXPECT_LE(worst.outer, m.boundary_outer_radius + 0.02);
  EXPECT_GE(worst.inner, m.boundary_inner_radius - 0.02);
  // Both walls were reached.
  EXPECT_GT(worst.outer, m.boundary_outer_radius - 1e-3);
  EXPECT_LT(worst.inner, m.boundary_inner_radius + 1e-3);
}
