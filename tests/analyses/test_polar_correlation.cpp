// G(r) against analytic answers: aligned rods give G = 1 in every bin with pairs; a pair across the
// periodic boundary is counted at its minimum-image distance; the cell list finds exactly the
// pairs of an O(N^2) minimum-image loop (also when fewer than 3 cells fit per side); a planted
// heading wave n = (cos kx, sin kx) at uniform positions gives G(r) = <cos(k r cos phi)> = J0(k r);
// independent headings give G = 0 within the reported errors; bad inputs write nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "polar_correlation.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
using namespace rodbead::analyses;
namespace pc = rodbead::analyses::polar_correlation;

namespace {

std::vector<reader::Vec3> uniform_positions(std::mt19937_64& rng, std::size_t n, double L) {
  std::uniform_real_distribution<double> u(0, L);
  std::vector<reader::Vec3> p(n);
  for (auto& x : p)
    x = {u(rng), u(rng), 0.5};
  return p;
}

// The reference: every pair, minimum image.
pc::PairSums brute_force(const std::vector<reader::Vec3>& p, const std::vector<reader::Vec2>& n,
                         double L, double dr, std::size_t bins) {
  pc::PairSums sums(bins);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = reader::minimum_image(p[j][0] - p[i][0], L);
      const double dy = reader::minimum_image(p[j][1] - p[i][1], L);
      const auto bin = static_cast<std::size_t>(std::hypot(dx, dy) / dr);
      if (bin >= bins)
        continue;
      sums.dot[bin] += n[i][0] * n[j][0] + n[i][1] * n[j][1];
      sums.pairs[bin] += 1;
    }
  return sums;
}

} // namespace

TEST(PolarCorrelation, AlignedRodsGiveOne) {
  std::mt19937_64 rng(1);
  const auto p = uniform_positions(rng, 500, 60.0);
  const std::vector<reader::Vec2> n(500, {0.6, 0.8});
  pc::PairSums sums(30);
  pc::accumulate_pairs(p, n, 60.0, 1.0, sums);
  for (double g : sums.correlation())
    EXPECT_NEAR(g, 1.0, 1e-12);
}

TEST(PolarCorrelation, APairAcrossTheBoundaryIsAtItsMinimumImageDistance) {
  const double L = 50;
  const std::vector<reader::Vec3> p{{0.5, 10.0, 0}, {L - 0.5, 10.0, 0}};
  const std::vector<reader::Vec2> n{{1, 0}, {0, 1}};
  pc::PairSums sums(25);
  pc::accumulate_pairs(p, n, L, 1.0, sums); // r = 1 exactly: bin [1, 2)
  EXPECT_EQ(sums.pairs[1], 1.0);
  double total = 0;
  for (double c : sums.pairs)
    total += c;
  EXPECT_EQ(total, 1.0);
  EXPECT_EQ(sums.dot[1], 0.0);
}

TEST(PolarCorrelation, CellListFindsExactlyTheBruteForcePairs) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi);
  const double L = 40;
  const auto p = uniform_positions(rng, 300, L);
  std::vector<reader::Vec2> n;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double a = angle(rng);
    n.push_back({std::cos(a), std::sin(a)});
  }
  for (const auto& [dr, bins] : {std::pair{0.5, 8ul}, {1.0, 13ul}, {1.0, 20ul}}) {
    // r_max = 4 (10 cells per side), 13 (3 cells), 20 (2 cells: the neighbourhood repeats)
    pc::PairSums cells(bins);
    pc::accumulate_pairs(p, n, L, dr, cells);
    const auto reference = brute_force(p, n, L, dr, bins);
    for (std::size_t k = 0; k < bins; ++k) {
      EXPECT_EQ(cells.pairs[k], reference.pairs[k]) << "bin " << k << " r_max " << dr * bins;
      EXPECT_NEAR(cells.dot[k], reference.dot[k], 1e-9);
    }
  }
  pc::PairSums too_far(21);
  EXPECT_THROW(pc::accumulate_pairs(p, n, L, 1.0, too_far), std::invalid_argument);
}

TEST(PolarCorrelation, PlantedHeadingWaveGivesBesselJ0) {
  // n_i = (cos k x_i, sin k x_i): n_i . n_j = cos(k dx) and, for isotropic pairs at distance r,
  // the angular mean of cos(k r cos phi) is J0(k r). k = 2 pi 4 / L is periodic in the box.
  // 3000 uniform points over 10 frames: each 0.5 mm bin beyond r = 2 holds >= 5e3 pairs, whose
  // cos values have s.d. <= 0.71, so the bin mean has s.d. <= 0.01 (pairs share points, so allow
  // more); the bound 0.04 also covers the bin-width error (|J0''| dr^2 / 24 < 1e-3).
  std::mt19937_64 rng(4);
  const double L = 100, k = 2 * std::numbers::pi * 4 / L, dr = 0.5;
  pc::PairSums sums(60);
  for (int frame = 0; frame < 10; ++frame) {
    const auto p = uniform_positions(rng, 3000, L);
    std::vector<reader::Vec2> n;
    for (const auto& x : p)
      n.push_back({std::cos(k * x[0]), std::sin(k * x[0])});
    pc::accumulate_pairs(p, n, L, dr, sums);
  }
  const auto g = sums.correlation();
  for (std::size_t b = 4; b < g.size(); ++b) {
    const double r = (b + 0.5) * dr;
    EXPECT_NEAR(g[b], std::cyl_bessel_j(0.0, k * r), 0.04) << "r = " << r;
  }
}

TEST(PolarCorrelation, CommandGivesZeroForIndependentHeadingsAndRejectsBadInputs) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi);
  synthetic::SyntheticHeader header;
  header.rods = 400;
  header.box_length = 60;
  const std::string path = synthetic::temp_path("pc.h5"), out = synthetic::temp_path("pc-out.h5");
  {
    synthetic::SyntheticWriter writer(path, header);
    for (int f = 0; f < 20; ++f) {
      reader::SpeciesFrame rods;
      rods.position = uniform_positions(rng, 400, 60);
      std::vector<double> theta(400);
      for (auto& t : theta)
        t = angle(rng);
      rods.orientation = synthetic::headings(theta);
      writer.add_frame(f, f * 1.0, rods);
    }
  }
  synthetic::call_command(pc::run_command, {"--in", path, "--out", out, "--r-max", "10", "--dr",
                                            "1", "--transient", "0", "--blocks", "4"});
  const auto g = synthetic::read_dataset(out, "/runs/0/G");
  const auto error = synthetic::read_dataset(out, "/runs/0/G_error");
  ASSERT_EQ(g.size(), 10u);
  // Independent headings: G = 0; the block error (4 blocks) is itself uncertain by ~50%, so the
  // bound is 5 reported errors.
  for (std::size_t b = 1; b < g.size(); ++b)
    EXPECT_LT(std::abs(g[b]), 5 * error[b]) << b;
  EXPECT_DOUBLE_EQ(synthetic::read_number_attribute(out, "/runs/0", "frames"), 20.0);
  std::filesystem::remove(out);
  const std::string bad = synthetic::temp_path("pc-bad.h5");
  EXPECT_THROW(
      synthetic::call_command(pc::run_command, {"--in", path, "--out", bad, "--r-max", "31"}),
      std::invalid_argument);
  EXPECT_THROW(
      synthetic::call_command(pc::run_command, {"--in", path, "--out", bad, "--transient", "18"}),
      reader::Error); // 2 frames left for 5 blocks
  synthetic::remove_object(path, "/particles/rods/position/value");
  EXPECT_THROW(synthetic::call_command(pc::run_command, {"--in", path, "--out", bad}),
               reader::Error);
  EXPECT_FALSE(std::filesystem::exists(bad));
  std::filesystem::remove(path);
}
