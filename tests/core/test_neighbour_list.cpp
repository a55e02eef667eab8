// The broad phase: the Verlet list finds exactly the overlapping pairs that a brute-force
// minimum-image search finds, and collisions work across the periodic boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "contact_solver.hpp"
#include "contacts.hpp"
#include "neighbour_list.hpp"
#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"
#include <string>

using namespace rodbead;
using nlohmann::json;
using rodbead::testing::model_with;

namespace {

std::set<std::pair<int, int>> brute_force_overlaps(const Model& m, const Spheres& s) {
  std::set<std::pair<int, int>> found;
  const double box = m.box_length;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (s.body(i) == s.body(j))
        continue;
      const Centre a = s.centre(i), b = s.centre(j);
      double dx = a[0] - b[0], dy = a[1] - b[1];
      dx -= box * std::round(dx / box);
      dy -= box * std::round(dy / box);
      const double dz = a[2] - b[2], reach = s.radius(i) + s.radius(j);
      if (dx * dx + dy * dy + dz * dz < reach * reach)
        found.insert({int(i), int(j)});
    }
  return found;
}

} // namespace

TEST(NeighbourList, FindsExactlyTheBruteForceOverlaps) {
  // Rods and beads scattered at random (overlapping freely), some far outside the primary box
  // (unwrapped coordinates), then moved by less than half the skin in the plane and anywhere in
  // height: the list built before the move must still hold every pair that overlaps after it.
  const Model m =
      model_with({{"box", {{"L", 8}}}, {"rods", {{"count", 60}}}, {"beads", {{"count", 400}}}});
  State s = rodbead::testing::empty_state(m);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  auto place = [&](Vec3& p) {
    p = Vec3((u(rng) * 3 - 1) * m.box_length, (u(rng) * 3 - 1) * m.box_length, 0.4 + 0.4 * u(rng));
  };
  for (std::size_t r = 0; r < m.rod_count; ++r) {
    place(s.rods.position[r]);
    const double a = 6.283 * u(rng);
    s.rods.axis[r] = Vec3(std::cos(a), std::sin(a), 0.05 * (u(rng) - 0.5)).normalized();
  }
  for (auto& p : s.beads.position)
    place(p);
  Spheres spheres;
  NeighbourList list;
  init_spheres(m, spheres, s.step);
  init_neighbour_list(m, list);
  update_spheres(m, s, spheres);
  ASSERT_EQ(refresh_neighbour_list(m, s, spheres, list, 0), ListRefresh::rebuilt);
  for (auto& p : s.beads.position)
    p += 0.45 * m.neighbour_skin * Vec3(u(rng) - 0.5, u(rng) - 0.5, 0).normalized() +
         Vec3(0, 0, 0.4 * (u(rng) - 0.5));
  update_spheres(m, s, spheres);
  // every body is at rest
  ASSERT_EQ(refresh_neighbour_list(m, s, spheres, list, 0), ListRefresh::kept);
  std::vector<Contact> contacts;
  ContactOrder order;
  ContactScratch scratch;
  ContactCounts counts;
  std::vector<Contact> lone_plate; // none: the plates are far away
  std::vector<RestingContact> resting;
  find_contacts(m, spheres, list, -1e3, 1e3, 0, contacts, lone_plate, resting, order, scratch,
                counts);
  std::set<std::pair<int, int>> from_list;
  for (const auto& c : contacts)
    from_list.insert({c.sphere_a, c.sphere_b});
  const auto expected = brute_force_overlaps(m, spheres);
  EXPECT_GT(expected.size(), 100u);
  EXPECT_EQ(from_list, expected);
}

// The dense stirred mixture with rods that the schedule tests run, with Model::check_schedule:
// periodic, in a circle, in an annulus, and without a lid.
struct StirredCase {
  const char* boundary;
  bool lid;
  std::string name() const { return std::string(boundary) + (lid ? "" : ", no lid"); }
};
constexpr StirredCase kStirredCases[] = {
    {"none", true}, {"circle", true}, {"annulus", true}, {"none", false}};

// Runs case `c` for 4000 steps (20 ms: four plate periods), with `adjust` applied to the model.
template <class Adjust> Simulator run_stirred(const StirredCase& c, Adjust adjust) {
  json boundary_json = {{"type", c.boundary}};
  const bool annulus = std::string(c.boundary) == "annulus";
  if (annulus)
    boundary_json["inner_diameter"] = 4.0; // rod lengths, in a 6-rod-length box
  Model m = model_with({{"box", {{"L", annulus ? 6 : 4}}},
                        {"boundary", boundary_json},
                        {"plates", {{"lid", c.lid}}},
                        {"rods", {{"area_fraction", 0.15}}},
                        {"beads", {{"area_fraction", 0.45}}},
                        {"time", {{"dt", 5e-6}}}});
  m.check_schedule = true;
  adjust(m);
  State s = make_initial_state(m);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> kick(0, 20);
  for (auto& v : s.beads.velocity)
    v = Vec3(kick(rng), kick(rng), kick(rng));
  for (auto& w : s.rods.angular_velocity)
    w = Vec3(0, 0, kick(rng));
  Simulator sim(m, s);
  for (int i = 0; i < 4000; ++i)
    sim.step();
  return sim;
}

TEST(NeighbourList, SchedulesMissNoContact) {
  // The narrow phase tests a pair or a wall only when its schedule says it could touch. With
  // Model::check_schedule every step also tests everything and counts the contacts the schedule
  // skipped, and the spheres that moved farther in the plane than the list's drift bound: over a
  // dense stirred mixture with rods (periodic, in a circle, in an annulus, and without a lid)
  // there must be none, while the schedules skip most tests. (Checked to fail, misses over the
  // four cases: the pairs' radial closing at 0.7x, 8,700-17,000; the plates' acceleration left
  // out of the base bound, 11,600-36,000, or out of the lid's, 0-6,600; the plate's velocity
  // left out of the base bound, 15,500-41,000; the drift growing at 0.3x, 326,000-376,000; a
  // pair's last test carried past a contact without the velocity change, 9,900-23,000; riders'
  // pairs tested without the rider allowance, 607-680 (in the two periodic cases, the only ones
  // with riders), or with its vertical part at 0.1 of the pair's share, 499 and 75 (0.3, none), or
  // carried forward without it when a bead starts to ride, 26. Without
  // the projection's move it still passes: those moves, ~1e-5 mm, are far below the gaps.)
  for (const StirredCase& c : kStirredCases) {
    const Simulator sim = run_stirred(c, [](Model&) {});
    const Model& m = sim.model();
    const WorkCounters& work = sim.state().work;
    EXPECT_EQ(work.schedule_misses, 0u) << c.name();
    EXPECT_GT(sim.state().diagnostics.contact_steps, 10000u) << c.name();
    const double spheres = double(m.rod_count * m.rod.radius.size() + m.bead_count);
    EXPECT_LT(double(work.plate_checks), 0.5 * spheres * 4000) << c.name();
    // Both ways a drift bound past half the skin is dealt with ran: rebuilds that keep the
    // tests of the pairs they had, and measured moves that kept the list. (Checked to fail:
    // misses over the four cases with a kept pair's due step 40 steps late, 4,600-14,400; with
    // the measured moves halved, 36,000-46,000.)
    EXPECT_GT(work.neighbour_rebuilds, 2u) << c.name();
    EXPECT_GT(work.drift_measurements, 0u) << c.name();
  }
}

TEST(NeighbourList, SchedulesMissNoContactWithSoftRodPlateContact) {
  // The soft rod-plate contact (core/src/soft_plate_contacts.hpp) redoes a rod's step in
  // sub-steps and moves it where the impulses would not: its rods must still be touched and
  // rescheduled, also those whose contact goes on from the last step without a contact found now
  // (with budgets of zero, so that every touch carries a rod's pairs forward). Not shown to be
  // sensitive to that last part: leaving those rods untouched did not make it fail (they are
  // leaving the plate, and the spring's last push changes their velocity little).
  for (const StirredCase& c : kStirredCases) {
    const Simulator sim = run_stirred(c, [](Model& m) {
      m.rod_plate_contact = RodPlateContact::soft;
      m.rod_budget_speed = 1e-9; // every touch carries the rod's pairs forward
      m.rod_budget_jump = 1e-12;
    });
    EXPECT_EQ(sim.state().work.schedule_misses, 0u) << c.name();
    EXPECT_GT(sim.state().work.soft_plate_rods, 1000u) << c.name();
  }
}

TEST(NeighbourList, RodBudgetsMissNoContact) {
  // Within its budget a touched rod's pairs are not carried forward: the allowances that every
  // pair test adds for its rods (closing 2 B dt per step, gap less J) keep the schedule right
  // instead. With budgets far wider than the default (B = 100 mm/s against 3, J = 1e-3 mm
  // against 1e-5) nearly every rod contact is left uncarried, and no contact may be missed.
  // (Checked to fail: without the speed allowance in the pair tests, 3, 259, 203 and 0 misses in
  // the four cases. Not caught here, the bounds' slack covers them: the jump allowance left out
  // (the projection's moves are ~1e-6 mm a step), and gravity left in the budget's velocity
  // change, at B = 5 to 100 mm/s.)
  for (const StirredCase& c : kStirredCases) {
    const Simulator sim = run_stirred(c, [](Model& m) {
      m.rod_budget_speed = 100;
      m.rod_budget_jump = 1e-3;
    });
    const WorkCounters& work = sim.state().work;
    EXPECT_EQ(work.schedule_misses, 0u) << c.name();
    EXPECT_GT(work.rod_touches, 500u) << c.name();
    EXPECT_LT(double(work.rod_pair_carries), 0.1 * double(work.rod_touches)) << c.name();
  }
}

TEST(NeighbourList, WallTestFollowsAVelocityChange) {
  // Bead 0 floats at rest (no gravity, still plates) 0.3 mm below the lid, so its lid test is
  // scheduled a full horizon (255 steps) ahead. Bead 1, right below it, comes up at 500 mm/s and
  // (e = 1) hands it its velocity: bead 0 must now meet the lid within 120 steps. Only bringing
  // its wall test forward after the collision catches the lid contact (bead 0 comes back down at
  // e times 500 mm/s) with no contact missed. (Checked to fail, 115 misses, without it; the
  // dense mixture above then misses 87.)
  Model m = model_with({{"beads", {{"count", 2}}},
                        {"gravity", 0},
                        {"plates", {{"gap", 3.0}, {"amplitude", 0}}},
                        {"materials", {{"particle_particle", {{"mu", 0}, {"e", 1}}}}}});
  m.check_schedule = true;
  State s = rodbead::testing::empty_state(m);
  const double lid = m.base_height(0) + m.gap, r = m.bead_radius;
  s.beads.position[0] = Vec3(30, 30, lid - r - 0.3);
  s.beads.position[1] = Vec3(30, 30, lid - r - 0.3 - 2 * r - 0.05);
  s.beads.velocity[1] = Vec3(0, 0, 500);
  Simulator sim(m, s);
  for (int i = 0; i < 300; ++i)
    sim.step();
  EXPECT_NEAR(sim.state().beads.velocity[0].z(), -m.bead_wall.e * 500, 1e-6)
      << "bead 0 did not meet the lid once";
  EXPECT_LE(sim.state().beads.position[0].z(), lid - r + 1e-6);
  EXPECT_EQ(sim.state().work.schedule_misses, 0u);
}

TEST(NeighbourList, PlateTestFollowsARodsTurn) {
  // A rod stands on its tail in a tall gap (7 mm, still plates, no gravity) and turns end over
  // end about a horizontal axis. Its head sphere starts with no vertical velocity and reaches
  // the base after about 190 steps, when the rod lies flat. The contact must be found when it
  // happens, with no list rebuild to test it anyway. (A rod's plate tests skip the rod when its
  // extreme spheres, Spheres::rod_extremes, are clear of the plates; checked to fail with only the
  // tail sphere as a candidate: the contact is never found. It failed in the same way when the
  // spheres' plate tests were scheduled without the bound |s| |omega|^2 on their acceleration
  // about the rod's centre.)
  // first_order: time_of_impact would redo the step of the impact and leave no contact at its
  // end for the diagnostics to count.
  Model m = model_with({{"rods", {{"count", 1}}},
                        {"gravity", 0},
                        {"plates", {{"gap", 7.0}, {"amplitude", 0}}},
                        {"solver", {{"late_impacts", "first_order"}}},
                        {"time", {{"dt", 2e-5}}}});
  m.check_schedule = true;
  m.neighbour_skin = 20; // no list rebuild (which tests every wall) over the turn
  State s = rodbead::testing::empty_state(m);
  const double s_head = m.rod.offset.back(), r_head = m.rod.radius.back();
  const double s_tail = m.rod.offset.front(), r_tail = m.rod.radius.front();
  const double base = m.base_height(0);
  // Head up; after a half turn it is 0.01 mm into the base.
  s.rods.position[0] = Vec3(30, 30, base + s_head + r_head - 0.01);
  s.rods.axis[0] = Vec3::UnitZ();
  ASSERT_GT(s.rods.position[0].z() + s_tail - r_tail, base + 0.1) << "the tail starts clear";
  const double spin = 3.0 / (200 * m.dt); // a half turn in about 210 steps
  s.rods.angular_velocity[0] = Vec3(0, spin, 0);
  Simulator sim(m, s);
  int first_contact = 0;
  for (int i = 1; i <= 255 && first_contact == 0; ++i) {
    sim.step();
    if (sim.state().diagnostics.contact_steps > 0)
      first_contact = i;
  }
  EXPECT_NE(first_contact, 0) << "the head's contact with the base was never found";
  EXPECT_GT(first_contact, 150) << "the head met the base too early: not the scene meant";
  EXPECT_EQ(sim.state().work.schedule_misses, 0u);
}

TEST(NeighbourList, StepsToReachIsTheQuadraticBoundsFirstRoot) {
  // The wait before a plate test is the floor of the first root of gap + rate n - accel n^2 / 2:
  // at every step before it the bound is positive, and the step after it is not (the wait is
  // not shorter than it need be). Checked by evaluating the quadratic over random gaps, rates
  // and accelerations (per step), including a separating start (rate > 0) and no acceleration.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> gap(1e-6, 0.3), rate(-0.01, 0.01), accel(0, 2e-5);
  for (int trial = 0; trial < 2000; ++trial) {
    const double g = gap(rng), v = rate(rng), a = trial % 10 == 0 ? 0.0 : accel(rng);
    const std::int64_t n = steps_to_reach(g, v, a);
    auto bound = [&](double k) { return g + v * k - 0.5 * a * k * k; };
    if (n >= TimingWheel::kHorizon) {
      for (int k = 0; k <= TimingWheel::kHorizon; ++k)
        ASSERT_GT(bound(k), 0) << g << " " << v << " " << a;
      continue;
    }
    for (std::int64_t k = 0; k <= n; ++k)
      ASSERT_GE(bound(double(k)), -1e-15) << g << " " << v << " " << a << " step " << k;
    ASSERT_LT(bound(double(n + 1)), 0) << g << " " << v << " " << a;
  }
  EXPECT_EQ(steps_to_reach(0.0, 1.0, 1.0), 0);
  EXPECT_EQ(steps_to_reach(-1.0, 1.0, 1.0), 0);
}

TEST(NeighbourList, CollisionAcrossThePeriodicBoundary) {
  // Two equal beads straddling x = 0 = L, approaching head-on, e = 1 and mu = 0: they swap
  // velocities exactly as they would in the middle of the box.
  const Model m = model_with({{"beads", {{"count", 2}}},
                              {"gravity", 0},
                              {"plates", {{"lid", false}}},
                              {"materials", {{"particle_particle", {{"mu", 0}, {"e", 1}}}}}});
  State s = rodbead::testing::empty_state(m);
  const double L = m.box_length;
  s.beads.position[0] = Vec3(0.39, 30, 5);
  s.beads.position[1] = Vec3(L - 0.39, 30, 5); // 0.78 apart through the boundary
  s.beads.velocity[0] = Vec3(-10, 0, 0);
  s.beads.velocity[1] = Vec3(10, 0, 0);
  Simulator sim(m, s);
  sim.step();
  EXPECT_NEAR(sim.state().beads.velocity[0].x(), 10, 1e-9);
  EXPECT_NEAR(sim.state().beads.velocity[1].x(), -10, 1e-9);
  // And they keep going apart: no second collision through the other side.
  for (int i = 0; i < 1000; ++i)
    sim.step();
  EXPECT_NEAR(sim.state().beads.velocity[0].x(), 10, 1e-9);
}
