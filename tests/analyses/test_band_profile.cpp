// Band direction, speed and co-moving profiles (analyses/band-profile) on a planted band.
// A strip of width w = 18 mm (600 rods heading and moving at 2 mm/s along -y, 400 beads moving at
// 1 mm/s along -y) travels at c = 3 mm/s along -y through a background of 300 rods with random
// headings and no velocity, in a 90 mm box, 40 frames 0.5 s apart (1.5 mm per frame, far below
// L/2). Fresh random positions every frame make the band position noisy by ~1 mm per frame, so:
//  - v_band = 3 mm/s within 0.1 mm/s (the fit's statistical error is ~0.03 mm/s);
//  - the axis is y and the sense -1, exactly;
//  - the width is 18 mm within one column (4.5 mm): the edges are smeared by the ~1 mm jitter;
//  - v_r = 2 f and P_x = f inside, f = n_band / (n_band + n_background) = 0.909 (the background
//    rods inside have no velocity and random headings), within 5%; |P_y| < 0.05 inside;
//  - V inside is along the motion, V_x = 1 at its maximum by construction.
// The executable recovers them end to end and writes nothing when too few frames are selected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "band_profile.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
namespace bp = rodbead::analyses::band;

namespace {

using synthetic::read_dataset;
using synthetic::run_tool;

constexpr double kL = 90, kWidth = 18, kBandSpeed = 3, kRodSpeed = 2, kDt = 0.5;

std::string planted_band(int frames) {
  const std::string path = synthetic::temp_path("band.h5");
  synthetic::SyntheticHeader h;
  h.box_length = kL;
  h.rods = 900;
  h.beads = 400;
  synthetic::SyntheticWriter w(path, h);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < frames; ++t) {
    const double centre = 60.0 - kBandSpeed * kDt * t; // moving along -y
    reader::SpeciesFrame rods, beads;
    for (int i = 0; i < 600; ++i) {
      rods.position.push_back({kL * u(rng), centre + kWidth * (u(rng) - 0.5), 0.5});
      rods.orientation.push_back({0.0, -1.0, 0.0});
      rods.velocity.push_back({0.0, -kRodSpeed, 0.0});
    }
    for (int i = 0; i < 300; ++i) {
      const double a = 2 * std::numbers::pi * u(rng);
      rods.position.push_back({kL * u(rng), kL * u(rng), 0.5});
      rods.orientation.push_back({std::cos(a), std::sin(a), 0.0});
      rods.velocity.push_back({0.0, 0.0, 0.0});
    }
    for (int i = 0; i < 400; ++i) {
      beads.position.push_back({kL * u(rng), centre + kWidth * (u(rng) - 0.5), 0.4});
      beads.velocity.push_back({0.0, -1.0, 0.0});
    }
    w.add_frame(t, kDt * t, rods, beads);
  }
  return path;
}

} // namespace

TEST(BandAxis, ChoosesTheModulatedAxisAndTheSenseOfThePolarisation) {
  const auto a = bp::choose_axis(1.0, 50.0, {0.2, -30.0});
  EXPECT_EQ(a.axis, 1);
  EXPECT_EQ(a.sign, -1);
  EXPECT_DOUBLE_EQ(a.motion()[1], -1.0);
  EXPECT_DOUBLE_EQ(a.transverse()[0], 1.0); // z x (0, -1) = (1, 0)
}

TEST(BandPositions, FollowAPointBandAcrossThePeriodicBoundary) {
  // Every rod at u = X(t): the first mode's phase gives X exactly, unwrapped past L.
  std::vector<std::array<bp::Complex, 2>> modes;
  const bp::BandAxis axis{0, 1};
  for (int t = 0; t < 30; ++t) {
    const double X = 80.0 + 7.0 * t;
    std::vector<analyses::Vec3> r(10, analyses::Vec3{std::fmod(X, kL), 33.0, 0.0});
    modes.push_back(bp::first_density_modes(r, kL));
  }
  const auto x = bp::band_positions(modes, axis, kL);
  for (int t = 0; t < 30; ++t)
    EXPECT_NEAR(x[t] - x[0], 7.0 * t, 1e-9);
  EXPECT_NEAR(std::remainder(x[0] - 80.0, kL), 0.0, 1e-9);
}

TEST(RbBandProfile, RecoversAPlantedTravellingBand) {
  const std::string in = planted_band(40), out = synthetic::temp_path("band-out.h5");
  ASSERT_EQ(run_tool("rb-band-profile", "--in " + in + " --out " + out), 0);
  EXPECT_NEAR(synthetic::read_number_attribute(out, "/", "v_band"), kBandSpeed, 0.1);
  EXPECT_EQ(synthetic::read_number_attribute(out, "/", "band_sign"), -1.0);
  EXPECT_NEAR(synthetic::read_number_attribute(out, "/", "band_width"), kWidth, 4.5);
  const double n_band = 600 / (kWidth * kL), n_bg = 300 / (kL * kL);
  const double f = n_band / (n_band + n_bg);
  EXPECT_NEAR(synthetic::read_number_attribute(out, "/", "v_r"), kRodSpeed * f,
              0.05 * kRodSpeed * f);
  const auto P = read_dataset(out, "/P"), V = read_dataset(out, "/V");
  const auto inside = read_dataset(out, "/inside"), scaled = read_dataset(out, "/phi_r_scaled");
  double top = 0;
  int inside_columns = 0;
  for (std::size_t x = 0; x < inside.size(); ++x) {
    top = std::max(top, scaled[x]);
    if (inside[x] == 0)
      continue;
    ++inside_columns;
    EXPECT_NEAR(P[2 * x], f, 0.05 * f) << "column " << x;
    EXPECT_LT(std::abs(P[2 * x + 1]), 0.05);
    EXPECT_GT(V[2 * x], 0.9);
  }
  EXPECT_GE(inside_columns, 3);
  EXPECT_DOUBLE_EQ(top, 1.0);
  std::filesystem::remove(in);
  std::filesystem::remove(out);
}

TEST(RbBandProfile, TooFewFramesWriteNothing) {
  const std::string in = planted_band(10), out = synthetic::temp_path("band-bad.h5");
  EXPECT_EQ(run_tool("rb-band-profile", "--in " + in + " --out " + out), 1); // < 2 x 10 blocks
  EXPECT_EQ(run_tool("rb-band-profile", "--in " + in + " --out " + out + " --stride 0"), 1);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(in);
}
