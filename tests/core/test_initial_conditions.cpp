// Initial placement, checked against geometry: no two spheres of different bodies overlap in 3D
// (brute force over every pair, minimum image in the periodic box), every sphere inside the gap
// and the lateral walls, the requested counts, everything at rest; the same seed gives the same
// state to the bit and another seed another; `random` headings are isotropic, `aligned` ones all
// +x; the paper's densest state points are placed (RSA and lattice, rod compression, bead
// deposition) and an impossible one is refused with the key to lower.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using nlohmann::json;

namespace {

struct Sphere {
  Vec3 centre;
  double radius;
  std::size_t body;
};

std::vector<Sphere> spheres_of(const Model& m, const State& s) {
  std::vector<Sphere> out;
  for (std::size_t i = 0; i < s.rods.size(); ++i)
    for (std::size_t k = 0; k < m.rod.offset.size(); ++k)
      out.push_back({s.rods.position[i] + m.rod.offset[k] * s.rods.axis[i], m.rod.radius[k], i});
  for (std::size_t i = 0; i < s.beads.size(); ++i)
    out.push_back({s.beads.position[i], m.bead_radius, s.rods.size() + i});
  return out;
}

// The smallest surface-to-surface distance between spheres of different bodies (every pair).
double smallest_gap(const Model& m, const State& s) {
  const std::vector<Sphere> all = spheres_of(m, s);
  const double side = m.box_length;
  double gap = 1e300;
  for (std::size_t a = 0; a < all.size(); ++a)
    for (std::size_t b = a + 1; b < all.size(); ++b) {
      if (all[a].body == all[b].body)
        continue;
      Vec3 d = all[a].centre - all[b].centre;
      if (m.periodic()) {
        d.x() -= side * std::round(d.x() / side);
        d.y() -= side * std::round(d.y() / side);
      }
      gap = std::min(gap, d.norm() - all[a].radius - all[b].radius);
    }
  return gap;
}

// Every sphere inside the gap (at t = 0) and inside the lateral walls; rods flat with their
// tail spheres on the base; beads in the lower half of the gap; all at rest.
void expect_valid(const Model& m, const State& s) {
  ASSERT_EQ(s.rods.size(), m.rod_count);
  ASSERT_EQ(s.beads.size(), m.bead_count);
  const double base = m.base_height(0), lid = base + m.gap, c = 0.5 * m.box_length;
  std::size_t outside = 0;
  for (const Sphere& sp : spheres_of(m, s)) {
    outside += sp.centre.z() - sp.radius < base - 1e-12 || sp.centre.z() + sp.radius > lid + 1e-12;
    if (!m.periodic()) {
      const double rho = std::hypot(sp.centre.x() - c, sp.centre.y() - c);
      outside += rho + sp.radius > m.boundary_outer_radius;
      outside +=
          m.boundary == LateralBoundary::annulus && rho - sp.radius < m.boundary_inner_radius;
    }
  }
  EXPECT_EQ(outside, 0u);
  for (std::size_t i = 0; i < s.rods.size(); ++i) {
    EXPECT_NEAR(s.rods.axis[i].norm(), 1.0, 1e-12);
    EXPECT_EQ(s.rods.axis[i].z(), 0.0);
    EXPECT_DOUBLE_EQ(s.rods.position[i].z(), base + m.rod.radius.front());
    EXPECT_EQ(s.rods.velocity[i], Vec3::Zero());
    EXPECT_EQ(s.rods.angular_velocity[i], Vec3::Zero());
    EXPECT_EQ(s.rods.plate_impacts[i], 0u);
  }
  for (std::size_t i = 0; i < s.beads.size(); ++i) {
    EXPECT_LE(s.beads.position[i].z(), base + m.bead_radius + 0.5 * (m.gap - 2 * m.bead_radius));
    EXPECT_EQ(s.beads.velocity[i], Vec3::Zero());
    EXPECT_EQ(s.beads.angular_velocity[i], Vec3::Zero());
  }
  // Spheres of different bodies do not touch: the placement keeps 0.01 mm of clearance.
  EXPECT_GT(smallest_gap(m, s), 0.0099);
}

Model model(double L, double phi_r, double phi_b, const json& extra = json::object()) {
  json patch = {{"box", {{"L", L}}},
                {"rods", {{"area_fraction", phi_r}}},
                {"beads", {{"area_fraction", phi_b}}}};
  patch.merge_patch(extra);
  return rodbead::testing::model_with(patch);
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

bool same_state(const State& a, const State& b) {
  return bitwise_equal(a.rods.position, b.rods.position) &&
         bitwise_equal(a.rods.axis, b.rods.axis) &&
         bitwise_equal(a.beads.position, b.beads.position);
}

// |<n>| and |<exp(2 i theta)>| of the rods' headings.
std::pair<double, double> polar_and_nematic(const State& s) {
  std::complex<double> p = 0, q = 0;
  for (const Vec3& a : s.rods.axis) {
    const double theta = std::atan2(a.y(), a.x());
    p += std::polar(1.0, theta);
    q += std::polar(1.0, 2 * theta);
  }
  const double n = double(s.rods.size());
  return {std::abs(p) / n, std::abs(q) / n};
}

} // namespace

// The paper's densest state points in a small periodic box: Figs. 2d-e, 8 and 3a's last point
// (lattice or deposition of beads around RSA rods), and Fig. 17's rods without beads (RSA in a
// larger box, then compression).
TEST(InitialConditions, PaperDenseStatePointsArePlaced) {
  const double points[][2] = {{0.15, 0.60}, {0.19, 0.51}, {0.21, 0.50}, {0.11, 0.60},
                              {0.11, 0.65}, {0.03, 0.72}, {0.60, 0.00}};
  for (double L : {5.0, 8.0})
    for (const auto& p : points) {
      SCOPED_TRACE("L = " + std::to_string(L) + ", Phi_r = " + std::to_string(p[0]) +
                   ", Phi_b = " + std::to_string(p[1]));
      const Model m = model(L, p[0], p[1]);
      expect_valid(m, make_initial_state(m));
    }
}

TEST(InitialConditions, DenseStatesInsideCircleAndAnnulus) {
  const json circle = {{"boundary", {{"type", "circle"}}}};
  const json annulus = {{"boundary", {{"type", "annulus"}, {"inner_diameter", 12.0}}}};
  for (const json& walls : {circle, annulus})
    for (const auto& p : {std::pair{0.15, 0.60}, std::pair{0.21, 0.50}, std::pair{0.60, 0.0}}) {
      SCOPED_TRACE(walls.dump() + " Phi_r = " + std::to_string(p.first));
      const Model m = model(8, p.first, p.second, walls);
      expect_valid(m, make_initial_state(m));
    }
}

TEST(InitialConditions, AlignedHeadingsAreAllPlusX) {
  for (const auto& p : {std::pair{0.19, 0.51}, std::pair{0.60, 0.0}}) {
    const Model m = model(6, p.first, p.second, {{"initial", {{"type", "aligned"}}}});
    const State s = make_initial_state(m);
    expect_valid(m, s);
    for (const Vec3& a : s.rods.axis)
      EXPECT_EQ(a, Vec3(1, 0, 0));
  }
}

// For N independent uniform headings, N |<n>|^2 and N |<exp(2 i theta)>|^2 are exponential
// with mean 1: |.| > 3.5 / sqrt(N) has probability exp(-12.25) ~ 5e-6 per draw, and the mean over
// ten seeds has standard deviation 0.32 (RSA's excluded volume aligns close neighbours a little,
// which raises the nematic one; the bounds are 2.5 to 3.5 standard deviations wide).
TEST(InitialConditions, RandomHeadingsAreIsotropic) {
  double sum_p2 = 0, sum_q2 = 0;
  const int seeds = 10;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Model m = model(28, 0.06, 0.0, {{"seed", seed}});
    const State s = make_initial_state(m);
    const double n = double(s.rods.size());
    const auto [p, q] = polar_and_nematic(s);
    EXPECT_LT(p, 3.5 / std::sqrt(n)) << "seed " << seed;
    EXPECT_LT(q, 3.5 / std::sqrt(n)) << "seed " << seed;
    sum_p2 += n * p * p;
    sum_q2 += n * q * q;
  }
  EXPECT_GT(sum_p2 / seeds, 0.2);
  EXPECT_LT(sum_p2 / seeds, 2.1);
  EXPECT_GT(sum_q2 / seeds, 0.2);
  EXPECT_LT(sum_q2 / seeds, 2.1);
  // Compressed to Phi_r = 0.6 the rods align locally, but keep no polar direction.
  for (int seed = 1; seed <= 3; ++seed) {
    const Model m = model(8, 0.60, 0.0, {{"seed", seed}});
    const State s = make_initial_state(m);
    EXPECT_LT(polar_and_nematic(s).first, 3.5 / std::sqrt(double(s.rods.size())))
        << "seed " << seed;
  }
}

// The same seed gives the same state to the bit, another seed another, on every path: RSA and
// lattice, rod compression, bead deposition.
TEST(InitialConditions, SeedDeterminesTheStateBitwise) {
  const double points[][2] = {{0.11, 0.30}, {0.60, 0.0}, {0.15, 0.60}};
  for (const auto& p : points) {
    SCOPED_TRACE("Phi_r = " + std::to_string(p[0]) + ", Phi_b = " + std::to_string(p[1]));
    const State a = make_initial_state(model(6, p[0], p[1], {{"seed", 7}}));
    const State b = make_initial_state(model(6, p[0], p[1], {{"seed", 7}}));
    const State c = make_initial_state(model(6, p[0], p[1], {{"seed", 8}}));
    EXPECT_TRUE(same_state(a, b));
    EXPECT_FALSE(same_state(a, c));
  }
}

// Beads cannot fill a dense rod packing: refused before any step, naming the key to lower.
TEST(InitialConditions, ImpossibleDensityNamesTheKeyToLower) {
  const Model m = model(6, 0.25, 0.58);
  try {
    make_initial_state(m);
    FAIL() << "placed Phi_r = 0.25, Phi_b = 0.58";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/beads/area_fraction"), std::string::npos) << e.what();
  }
}
