// Union mass and inertia of the 13-sphere rod against an independent Monte Carlo estimate, and
// exact cases (one sphere; a union of identical concentric spheres).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "rodbead/rod_geometry.hpp"

using namespace rodbead;

namespace {

RodSpheres paper_rod() {
  RodSpheres r{4.5, {}};
  r.radius.insert(r.radius.end(), 7, 0.55);
  r.radius.insert(r.radius.end(), 3, 0.44);
  r.radius.insert(r.radius.end(), 3, 0.36);
  return r;
}

struct MonteCarlo {
  double volume = 0, com = 0, inertia_axis = 0, inertia_perp = 0, area = 0;
};

// Uniform points in the bounding box; a point is inside if inside any sphere. Independent of the
// 1-D integral used by the engine.
MonteCarlo sample(const RodSpheres& r, int points) {
  const std::size_t n = r.radius.size();
  std::vector<double> centre(n);
  const double span = r.length - r.radius.front() - r.radius.back();
  for (std::size_t k = 0; k < n; ++k)
    centre[k] = r.radius.front() + span * k / double(n - 1);
  const double rmax = 0.55;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> ux(0, r.length), uy(-rmax, rmax);
  double in = 0, sx = 0, sxx = 0, sr2 = 0, s_axis = 0, in2d = 0;
  for (int i = 0; i < points; ++i) {
    const double x = ux(rng), y = uy(rng), z = uy(rng);
    bool inside = false, inside2d = false;
    for (std::size_t k = 0; k < n; ++k) {
      const double dx = x - centre[k];
      inside |= dx * dx + y * y + z * z < r.radius[k] * r.radius[k];
      inside2d |= dx * dx + y * y < r.radius[k] * r.radius[k];
    }
    in2d += inside2d;
    if (!inside)
      continue;
    in += 1, sx += x, sxx += x * x, sr2 += y * y + z * z, s_axis += y * y + z * z;
  }
  const double box = r.length * 4 * rmax * rmax;
  MonteCarlo mc;
  mc.volume = box * in / points;
  mc.com = sx / in;
  const double var_x = sxx / in - mc.com * mc.com;
  mc.inertia_axis = mc.volume * s_axis / in;              // per unit density
  mc.inertia_perp = mc.volume * (var_x + 0.5 * sr2 / in); // about the COM, axis perpendicular
  mc.area = r.length * 2 * rmax * in2d / points;
  return mc;
}

} // namespace

TEST(RodGeometry, TwoOverlappingSpheresAreExact) {
  // Two spheres of radius r at distance d: V = 2 (4/3) pi r^3 - pi (4r + d)(2r - d)^2 / 12, and
  // the shadow of two disks: A = 2 pi r^2 - [2 r^2 acos(d / 2r) - (d/2) sqrt(4 r^2 - d^2)].
  const double r = 0.5, d = 0.3, pi = std::numbers::pi;
  const RodGeometry g = make_rod_geometry({2 * r + d, {r, r}}, 1.0);
  const double lens = pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  EXPECT_NEAR(g.volume, 2 * 4.0 / 3 * pi * r * r * r - lens, 1e-7);
  const double overlap =
      2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
  // The shadow's width has a square-root edge where Simpson converges as h^1.5: 1e-6.
  EXPECT_NEAR(g.projected_area, 2 * pi * r * r - overlap, 1e-6);
  EXPECT_NEAR(g.tail_to_com, r + d / 2, 1e-12);
}

TEST(RodGeometry, PaperRodMatchesMonteCarlo) {
  const RodSpheres r = paper_rod();
  const RodGeometry g = make_rod_geometry(r, 8.7);
  const MonteCarlo mc = sample(r, 4'000'000);
  // 4e6 points, acceptance ~0.57: relative standard error of the volume ~4e-4; 5 sigma = 0.2 %.
  EXPECT_NEAR(g.volume / mc.volume, 1, 2e-3);
  EXPECT_NEAR(g.tail_to_com, mc.com, 2e-3);
  EXPECT_NEAR(g.inertia_axis / 8.7 / mc.inertia_axis, 1, 3e-3);
  EXPECT_NEAR(g.inertia_perp / 8.7 / mc.inertia_perp, 1, 3e-3);
  EXPECT_NEAR(g.projected_area / mc.area, 1, 2e-3);
  // The union is not the sum: summing the 13 sphere volumes nearly doubles the mass.
  double sum = 0;
  for (double radius : r.radius)
    sum += 4.0 / 3 * std::numbers::pi * std::pow(radius, 3);
  EXPECT_GT(sum / g.volume, 1.8);
  // Measured: volume 3.1025 mm^3, mass 26.99 mg, I_axis 3.376, I_perp 35.44 mg mm^2,
  // projected area 4.1185 mm^2, COM 1.94 mm from the tail.
  EXPECT_NEAR(g.mass, 26.99, 0.01);
}

TEST(RodGeometry, OffsetsAreAboutTheCentreOfMass) {
  const RodGeometry g = make_rod_geometry(paper_rod(), 8.7);
  ASSERT_EQ(g.offset.size(), 13u);
  EXPECT_NEAR(g.offset[1] - g.offset[0], (4.5 - 0.55 - 0.36) / 12, 1e-12); // 0.2992 mm
  EXPECT_LT(g.offset.front(), 0);                                          // tail behind the COM
  EXPECT_GT(g.offset.back(), 0);
}
