// Number fluctuations against analytic answers: exact counts in centred sub-boxes (also for
// positions given outside [0, L)); Poisson positions (a Poisson total, uniform placement) give
// Delta N = <N>^(1/2), so the fitted exponent is 1/2; a fixed total gives the binomial
// Delta N^2 = N_tot f (1 - f); a density that fluctuates as a whole gives Delta N ~ <N>^1.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "number_fluctuations.hpp"
#include "stats.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
namespace nf = rodbead::analyses::number_fluctuations;

namespace {

std::vector<reader::Vec3> uniform(std::mt19937_64& rng, std::size_t n, double L) {
  std::uniform_real_distribution<double> u(0, L);
  std::vector<reader::Vec3> p(n);
  for (auto& x : p)
    x = {u(rng), u(rng), 0};
  return p;
}

stats::Fit fit_of(const nf::Fluctuations& f) {
  return stats::fit_power_law(f.mean(), f.delta(), f.delta_error());
}

} // namespace

TEST(NumberFluctuations, CountsCentredSubBoxes) {
  const double L = 10;
  const std::vector<double> sides{1, 4, 8};
  // Centre (5, 5); Chebyshev distances 0.2, 1.5, 3.9, 4.5 and 0.5 (x = -5.5 wraps to 4.5);
  // d = 0.5 is on the edge of the side-1 box and so outside it.
  const std::vector<reader::Vec3> p{
      {5.2, 5, 0}, {5, 6.5, 0}, {1.1, 5, 0}, {0.5, 5, 0}, {-5.5, 5.0, 0}};
  EXPECT_EQ(nf::count_in_subboxes(p, L, sides), (std::vector<double>{1, 3, 4}));
  EXPECT_THROW(nf::subbox_sides(2, 1, 5), std::invalid_argument);
  const auto s = nf::subbox_sides(1, 16, 5);
  EXPECT_NEAR(s[2], 4.0, 1e-12);
}

TEST(NumberFluctuations, PoissonPositionsGiveOneHalf) {
  // 800 frames with a Poisson(4000) total placed uniformly: every sub-box count is Poisson, so
  // Delta N = <N>^(1/2) exactly. The fitted exponent must be within 4 of its errors of 0.5 and
  // the error below 0.02, and the fit acceptable (p > 1e-3).
  std::mt19937_64 rng(21);
  std::poisson_distribution<int> total(4000);
  const double L = 100;
  const auto sides = nf::subbox_sides(5, 50, 10);
  nf::Fluctuations f(sides.size());
  for (int frame = 0; frame < 800; ++frame)
    f.add(nf::count_in_subboxes(uniform(rng, total(rng), L), L, sides));
  const auto fit = fit_of(f);
  EXPECT_NEAR(fit.params[1], 0.5, 4 * fit.errors[1]) << fit.params[1] << " +- " << fit.errors[1];
  EXPECT_LT(fit.errors[1], 0.02);
  EXPECT_GT(fit.p_value, 1e-3);
}

TEST(NumberFluctuations, CollectiveDensityFluctuationsGiveOne) {
  // The total is 4000 (1 + 0.3 g) with g standard normal: Delta N ~ 0.3 <N> at large <N>, so the
  // exponent tends to 1 (it is 0.9 to 1 over these sizes, where the Poisson part still shows).
  std::mt19937_64 rng(22);
  std::normal_distribution<double> g;
  const double L = 100;
  const auto sides = nf::subbox_sides(20, 50, 6);
  nf::Fluctuations f(sides.size());
  for (int frame = 0; frame < 400; ++frame) {
    const auto n = static_cast<std::size_t>(std::max(0.0, 4000 * (1 + 0.3 * g(rng))));
    f.add(nf::count_in_subboxes(uniform(rng, n, L), L, sides));
  }
  EXPECT_GT(fit_of(f).params[1], 0.9);
}

TEST(NumberFluctuations, CommandGivesTheBinomialFluctuationsOfAFixedTotal) {
  // A file has a fixed number of rods (2000): Delta N^2 = N_tot f (1 - f) with f = (s/L)^2.
  // Each measured Delta N must be within 4 of its errors Delta N / sqrt(2 (M - 1)).
  std::mt19937_64 rng(23);
  synthetic::SyntheticHeader header;
  header.rods = 2000;
  const std::string path = synthetic::temp_path("nf.h5"), out = synthetic::temp_path("nf-out.h5");
  {
    synthetic::SyntheticWriter writer(path, header);
    for (int frame = 0; frame < 300; ++frame) {
      reader::SpeciesFrame rods;
      rods.position = uniform(rng, 2000, 100);
      writer.add_frame(frame, frame, rods);
    }
  }
  synthetic::call_command(nf::run_command, {"--in", path, "--out", out, "--transient", "0",
                                            "--sizes", "8", "--min-side", "5"});
  const auto side = synthetic::read_dataset(out, "/side");
  const auto delta = synthetic::read_dataset(out, "/delta_N");
  const auto error = synthetic::read_dataset(out, "/delta_N_error");
  ASSERT_EQ(side.size(), 8u);
  EXPECT_DOUBLE_EQ(side.back(), 50.0); // default max side L/2
  for (std::size_t k = 0; k < side.size(); ++k) {
    const double f = side[k] * side[k] / 1e4;
    EXPECT_NEAR(delta[k], std::sqrt(2000 * f * (1 - f)), 4 * error[k]) << "side " << side[k];
  }
  const double a = synthetic::read_number_attribute(out, "/", "exponent");
  EXPECT_GT(a, 0.4);
  EXPECT_LT(a, 0.5); // the binomial suppression bends the curve down at the largest sub-boxes
  std::filesystem::remove(out);
  EXPECT_THROW(
      synthetic::call_command(nf::run_command, {"--in", path, "--out", out, "--species", "beads"}),
      reader::Error);
  EXPECT_THROW(synthetic::call_command(nf::run_command,
                                       {"--in", path, "--out", out, "--transient", "298.5"}),
               reader::Error);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(path);
}
