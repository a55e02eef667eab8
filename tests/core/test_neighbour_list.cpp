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

using namespace rodbead;
using rodbead::testing::model_with;

namespace {

std::set<std::pair<int, int>> brute_force_overlaps(const Model& m, const Spheres& s) {
  std::set<std::pair<int, int>> found;
  const double box = m.box_length;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (s.body[i] == s.body[j])
        continue;
      const SphereCentre &a = s.centre[i], &b = s.centre[j];
      double dx = a.x - b.x, dy = a.y - b.y;
      dx -= box * std::round(dx / box);
      dy -= box * std::round(dy / box);
      const double dz = a.z - b.z, reach = a.radius + b.radius;
      if (dx * dx + dy * dy + dz * dz < reach * reach)
        found.insert({int(i), int(j)});
    }
  return found;
}

} // namespace

TEST(NeighbourList, FindsExactlyTheBruteForceOverlaps) {
  // Rods and beads scattered at random (overlapping freely), some far outside the primary box
  // (unwrapped coordinates), then moved by less than half the skin: the list built before the
  // move must still hold every pair that overlaps after it.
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
  init_spheres(m, spheres);
  init_neighbour_list(m, list);
  update_spheres(m, s, spheres);
  ASSERT_TRUE(refresh_neighbour_list(spheres, list));
  for (auto& p : s.beads.position)
    p += 0.45 * m.neighbour_skin * Vec3(u(rng) - 0.5, u(rng) - 0.5, 0).normalized();
  update_spheres(m, s, spheres);
  ASSERT_FALSE(refresh_neighbour_list(spheres, list)); // moved less than half the skin
  std::vector<Contact> contacts;
  ContactCounts counts;
  find_contacts(m, spheres, list, -1e3, 1e3, contacts, counts);
  std::set<std::pair<int, int>> from_list;
  for (const auto& c : contacts)
    from_list.insert({c.sphere_a, c.sphere_b});
  const auto expected = brute_force_overlaps(m, spheres);
  EXPECT_GT(expected.size(), 100u);
  EXPECT_EQ(from_list, expected);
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
