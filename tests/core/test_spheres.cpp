// Spheres as the tests see them (core/src/spheres.hpp), in particular the ballistic beads: a bead
// that touches nothing is not stepped, its centre is evaluated on its parabola from its anchor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"
#include "spheres.hpp"

using namespace rodbead;
using rodbead::testing::model_with;

namespace {

// A lone bead thrown upwards in a tall gap (still plates, no lid): it touches nothing for the
// whole run.
Model free_bead_model() {
  return model_with({{"beads", {{"count", 1}}},
                     {"plates", {{"lid", false}, {"amplitude", 0}}},
                     {"box", {{"L", 4}}}});
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

} // namespace

TEST(Spheres, AFreeBeadIsOnItsParabola) {
  // x(t) = x0 + v0 t - g t^2 / 2 e_z and v(t) = v0 - g t e_z exactly, up to the rounding of one
  // evaluation (1e-12 mm on coordinates of ~10 mm, 1e-12 mm/s), after 4000 steps of 5 us with no
  // contact: the bead is never stepped, and nothing accumulates per step.
  const Model m = free_bead_model();
  State s = rodbead::testing::empty_state(m);
  const Vec3 x0(5, 7, 3), v0(20, -10, 150);
  s.beads.position[0] = x0;
  s.beads.velocity[0] = v0;
  Simulator sim(m, s);
  const int steps = 4000;
  for (int i = 0; i < steps; ++i)
    sim.step();
  const double t = steps * m.dt;
  const Vec3 expected = x0 + v0 * t - 0.5 * m.gravity * t * t * Vec3::UnitZ();
  const State& now = sim.state();
  ASSERT_EQ(now.diagnostics.contact_steps, 0u) << "the bead was meant to fly freely";
  EXPECT_LT((now.beads.position[0] - expected).norm(), 1e-12);
  EXPECT_LT((now.beads.velocity[0] - (v0 - m.gravity * t * Vec3::UnitZ())).norm(), 1e-12);
  EXPECT_EQ(now.work.bead_flights, 0u) << "no bead was brought forward: none was stepped";
}

TEST(Spheres, LookingAtARunDoesNotChangeIt) {
  // Simulator::state() brings the beads to the current step in a copy: a stirred bead bed whose
  // state is read at every step ends bitwise where the same bed ends unobserved. (Checked to fail
  // when state() brings the beads forward in place instead.)
  Model m = model_with({{"box", {{"L", 4}}}, {"beads", {{"area_fraction", 0.5}}}});
  State start = make_initial_state(m);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> kick(0, 20);
  for (auto& v : start.beads.velocity)
    v = Vec3(kick(rng), kick(rng), kick(rng));
  Simulator watched(m, start), unwatched(m, start);
  double sum = 0;
  for (int i = 0; i < 2000; ++i) {
    watched.step();
    unwatched.step();
    sum += watched.state().beads.position[0].z();
  }
  EXPECT_GT(sum, 0);
  EXPECT_GT(unwatched.state().diagnostics.contact_steps, 1000u);
  EXPECT_TRUE(same_bits(watched.state().beads.position, unwatched.state().beads.position));
  EXPECT_TRUE(same_bits(watched.state().beads.velocity, unwatched.state().beads.velocity));
}

TEST(Spheres, SynchroniseChangesOnlyTheRounding) {
  // Bringing every bead forward in place (as the run loop does at each frame) re-anchors the
  // parabolas: the same physics with other rounding. A free bead synchronised every 100 steps
  // ends within round-off (1e-10 mm, 1e-10 mm/s) of the unsynchronised one.
  const Model m = free_bead_model();
  State s = rodbead::testing::empty_state(m);
  s.beads.position[0] = Vec3(5, 7, 3);
  s.beads.velocity[0] = Vec3(20, -10, 150);
  Simulator plain(m, s), synced(m, s);
  for (int i = 1; i <= 4000; ++i) {
    plain.step();
    synced.step();
    if (i % 100 == 0)
      synced.synchronise();
  }
  EXPECT_EQ(synced.state().work.bead_flights, 40u);
  EXPECT_LT((synced.state().beads.position[0] - plain.state().beads.position[0]).norm(), 1e-10);
  EXPECT_LT((synced.state().beads.velocity[0] - plain.state().beads.velocity[0]).norm(), 1e-10);
}

TEST(Spheres, RodExtremesHoldTheLowestBottomAndTheHighestTop) {
  // Spheres::rod_extremes keeps, per radius, the least and the greatest offset; the plate test
  // takes the least for the bottom when a_z >= 0, the greatest when a_z < 0 (and the reverse for
  // the top). Over 20,000 random axes (and a_z = 0, +-1 exactly) the lowest bottom and highest top
  // so found are bitwise those of all spheres, as rod_sphere_centre rounds them: the paper's rod,
  // and a rod whose tail radius comes back at the head (sections 1.1, 0.72, 1.1 mm: one entry for
  // both runs of 1.1 mm). Checked to fail when the bottom always takes the least offset.
  // (NeighbourList.PlateTestFollowsARodsTurn checks the plate test itself through a sign change.)
  const nlohmann::json rods = {{"count", 1}};
  for (const nlohmann::json& rod :
       {nlohmann::json::object(),
        nlohmann::json{{"sphere_counts", {3, 4, 3}}, {"sphere_diameters", {1.1, 0.72, 1.1}}}}) {
    const Model m = model_with({{"rods", rods}, {"rod", rod}, {"plates", {{"gap", 5.0}}}});
    State s = rodbead::testing::empty_state(m);
    Spheres spheres;
    init_spheres(m, spheres, 0);
    const Spheres::RodExtremes& e = spheres.rod_extremes;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> gauss;
    for (int trial = 0; trial < 20003; ++trial) {
      Vec3 axis(gauss(rng), gauss(rng), gauss(rng));
      axis = trial < 20000 ? axis.normalized() : Vec3(0, 0, double(trial - 20001)); // 0, +-1
      if (axis.z() == 0)
        axis = Vec3(1, 0, 0);
      s.rods.position[0] = Vec3(7, 3, 2.5 + 0.37 * gauss(rng));
      s.rods.axis[0] = axis;
      update_spheres(m, s, spheres);
      double lowest = INFINITY, highest = -INFINITY;
      for (std::size_t k = 0; k < spheres.per_rod; ++k) {
        const double z = spheres.rod_sphere_centre(0, k).c[2];
        lowest = std::min(lowest, z - spheres.rod_radius[k]);
        highest = std::max(highest, z + spheres.rod_radius[k]);
      }
      const double z = s.rods.position[0].z(), a_z = axis.z();
      double lowest_e = INFINITY, highest_e = -INFINITY;
      for (std::size_t j = 0; j < e.radius.size(); ++j) {
        const double down = a_z >= 0 ? e.least_offset[j] : e.greatest_offset[j];
        const double up = a_z >= 0 ? e.greatest_offset[j] : e.least_offset[j];
        lowest_e = std::min(lowest_e, z + down * a_z - e.radius[j]);
        highest_e = std::max(highest_e, z + up * a_z + e.radius[j]);
      }
      ASSERT_EQ(lowest_e, lowest) << "axis " << axis.transpose();
      ASSERT_EQ(highest_e, highest) << "axis " << axis.transpose();
    }
    EXPECT_EQ(e.radius.size(), rod.empty() ? 3u : 2u) << "one entry per distinct radius";
  }
}
