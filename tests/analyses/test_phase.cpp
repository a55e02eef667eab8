// Phase classification (analyses/phase) on one planted configuration per phase, in a 126 mm box
// (28 rod lengths) with 800 rods and 2000 beads, all with the default thresholds:
//  - disordered: uniform positions, random headings (P ~ N^-1/2 = 0.035, local order ~ 0);
//  - homogeneous ordered: uniform positions, headings within +-0.3 rad of x (P ~ 0.985);
//  - banded: 600 aligned rods in a 30 mm strip normal to their heading plus 200 random ones
//    (P ~ 0.75, A_par ~ 0.65, A_perp ~ 0.03) with the beads co-banded;
//  - phase separated: aligned rods in the left half, beads in the right (segregation ~ -1);
//  - swarm: 16 clusters of 50 rods (radius 4 mm), each aligned in its own random direction
//    (P ~ 1/4, local order ~ 1, dispersion >> 4), beads uniform.
// The planted observables are far from the thresholds (the closest margin is the swarm's P,
// ~0.25, against 0.5). The executable rejects a file that is not a trajectory and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <vector>

#include "phase.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead::analyses;
namespace ph = rodbead::analyses::phase;

namespace {

constexpr double kL = 126, kPi = std::numbers::pi;

struct Config {
  std::vector<Vec3> rods, beads;
  std::vector<Vec2> headings;
};

std::mt19937_64 rng(21);
double uniform(double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}
Vec2 heading(double a) {
  return {std::cos(a), std::sin(a)};
}

void add_random_rods(Config& c, int n) {
  for (int i = 0; i < n; ++i) {
    c.rods.push_back({uniform(0, kL), uniform(0, kL), 0});
    c.headings.push_back(heading(uniform(0, 2 * kPi)));
  }
}

void add_beads(Config& c, double x0, double x1, double y0, double y1) {
  for (int i = 0; i < 2000; ++i)
    c.beads.push_back({uniform(x0, x1), uniform(y0, y1), 0});
}

std::string classify(const Config& c) {
  const auto o = ph::frame_observables(c.rods, c.headings, c.beads, kL, 9.0, 18.0);
  return ph::classify(o, ph::Thresholds{});
}

} // namespace

TEST(Phase, Disordered) {
  Config c;
  add_random_rods(c, 800);
  add_beads(c, 0, kL, 0, kL);
  EXPECT_EQ(classify(c), "disordered");
}

TEST(Phase, HomogeneousOrdered) {
  Config c;
  for (int i = 0; i < 800; ++i) {
    c.rods.push_back({uniform(0, kL), uniform(0, kL), 0});
    c.headings.push_back(heading(uniform(-0.3, 0.3)));
  }
  add_beads(c, 0, kL, 0, kL);
  EXPECT_EQ(classify(c), "homogeneous_ordered");
}

TEST(Phase, Banded) {
  Config c;
  for (int i = 0; i < 600; ++i) {
    c.rods.push_back({uniform(50, 80), uniform(0, kL), 0});
    c.headings.push_back(heading(uniform(-0.2, 0.2)));
  }
  add_random_rods(c, 200);
  add_beads(c, 50, 80, 0, kL);
  const auto o = ph::frame_observables(c.rods, c.headings, c.beads, kL, 9.0, 18.0);
  EXPECT_GT(o.segregation, 0.3); // beads co-band with the rods
  EXPECT_EQ(classify(c), "banded");
}

TEST(Phase, BeadRodPhaseSeparated) {
  Config c;
  for (int i = 0; i < 800; ++i) {
    c.rods.push_back({uniform(0, kL / 2), uniform(0, kL), 0});
    c.headings.push_back(heading(uniform(-0.3, 0.3) + kPi / 2));
  }
  add_beads(c, kL / 2, kL, 0, kL);
  EXPECT_EQ(classify(c), "phase_separated");
}

TEST(Phase, Swarm) {
  Config c;
  for (int s = 0; s < 16; ++s) {
    const double x = uniform(0, kL), y = uniform(0, kL), a = uniform(0, 2 * kPi);
    for (int i = 0; i < 50; ++i) {
      const double r = 4 * std::sqrt(uniform(0, 1)), b = uniform(0, 2 * kPi);
      c.rods.push_back({x + r * std::cos(b), y + r * std::sin(b), 0});
      c.headings.push_back(heading(a + uniform(-0.2, 0.2)));
    }
  }
  add_beads(c, 0, kL, 0, kL);
  const auto o = ph::frame_observables(c.rods, c.headings, c.beads, kL, 9.0, 18.0);
  EXPECT_GT(o.local_order, 0.9);
  EXPECT_GT(o.dispersion, 10.0);
  EXPECT_EQ(classify(c), "swarm");
}

TEST(Phase, LocalOrderIsUnbiasedForRandomHeadings) {
  // Few rods per cell inflate |mean of n| (~ k^-1/2); the pooled estimator removes that bias.
  Config c;
  add_random_rods(c, 800);
  const auto o = ph::frame_observables(c.rods, c.headings, c.beads, kL, 9.0, 18.0);
  EXPECT_LT(o.local_order, 0.15);
  EXPECT_EQ(o.segregation, 0.0); // no beads
  EXPECT_THROW(ph::frame_observables({}, {}, {}, kL, 9.0, 18.0), std::invalid_argument);
}

TEST(RbPhase, BadInputWritesNothing) {
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  const auto exe = (self.parent_path().parent_path() / "bin" / "rb-phase").string();
  const std::string text = rodbead::synthetic::temp_path("not.h5");
  const std::string out = rodbead::synthetic::temp_path("phase-out.h5");
  std::ofstream(text) << "text\n";
  const int status =
      std::system((exe + " --in " + text + " --out " + out + " 2>/dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(text);
}
