// Density autocorrelation (analyses/density-autocorr) against known answers:
//  - 400 cells with independent AR(1) densities of correlation time tau = 5 frames give
//    C(t)/C(0) = exp(-t/tau); the one-exponential fit returns tau within 5% (the statistical error
//    of C(t) here is ~0.3% of C(0), giving ~1% on tau);
//  - exact two-exponential data are fitted back to 1e-4 and the two-exponential model has the
//    lowest AIC of the four (the paper's conclusion for Fig. 9, here by construction);
//  - end to end: a checkerboard of cells whose rod counts alternate 4, 2, 4, ... against 2, 4, 2
//    gives C(t) = (-1)^t / l^4 exactly (l = 9 mm, the default 2 rod lengths), to 1e-12;
//  - a lag longer than the run is an error and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "density_autocorr.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
namespace da = rodbead::analyses::density_autocorr;

namespace {

using synthetic::read_dataset;
using synthetic::run_tool;

const da::ModelFit& model(const std::vector<da::ModelFit>& fits, const std::string& name) {
  for (const auto& f : fits)
    if (f.name == name)
      return f;
  throw std::runtime_error("no model " + name);
}

} // namespace

TEST(DensityAutocorrelation, PlantedExponentialIsFittedBack) {
  const double tau = 5.0, a = std::exp(-1.0 / tau);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g;
  std::vector<std::vector<double>> cells(400, std::vector<double>(2000));
  for (auto& s : cells) {
    double x = g(rng);
    for (double& v : s) {
      v = 3.0 + x;
      x = a * x + std::sqrt(1 - a * a) * g(rng);
    }
  }
  const auto c = da::density_autocorrelation(cells, 40);
  std::vector<double> t, y;
  for (std::size_t k = 0; k < c.size(); ++k) {
    t.push_back(k);
    y.push_back(c[k] / c[0]);
  }
  EXPECT_NEAR(c[0], 1.0, 0.02); // unit variance
  const auto fits = da::fit_models(t, y, 1, 20);
  const auto& one = model(fits, "exponential");
  ASSERT_TRUE(one.ok) << one.failure;
  EXPECT_NEAR(one.fit.params[1], tau, 0.05 * tau);
}

TEST(DensityAutocorrelation, TwoExponentialsAreFittedBackAndPreferred) {
  std::vector<double> t, y;
  for (int k = 0; k <= 200; ++k) {
    t.push_back(0.5 * k);
    y.push_back(0.6 * std::exp(-t.back() / 2.0) + 0.4 * std::exp(-t.back() / 30.0));
  }
  const auto fits = da::fit_models(t, y, 0.5, 100);
  ASSERT_EQ(fits.size(), 4u);
  const auto& two = model(fits, "double_exponential");
  ASSERT_TRUE(two.ok) << two.failure;
  EXPECT_NEAR(two.fit.params[0], 0.6, 1e-4);
  EXPECT_NEAR(two.fit.params[1], 2.0, 1e-4);
  EXPECT_NEAR(two.fit.params[2], 0.4, 1e-4);
  EXPECT_NEAR(two.fit.params[3], 30.0, 1e-4);
  for (const auto& f : fits) {
    if (f.name == "double_exponential" || !f.ok)
      continue;
    EXPECT_LT(two.aic, f.aic) << f.name;
    EXPECT_LT(f.fit.r_squared, two.fit.r_squared) << f.name;
  }
}

TEST(RbDensityAutocorr, CheckerboardGivesTheAnalyticAlternatingCorrelation) {
  const std::string in = synthetic::temp_path("dac.h5"), out = synthetic::temp_path("dac-out.h5");
  {
    synthetic::SyntheticHeader h;
    h.box_length = 36.0; // 4 x 4 cells of 9 mm
    h.rods = 48;         // 8 cells x 4 + 8 cells x 2
    synthetic::SyntheticWriter w(in, h);
    for (int t = 0; t < 30; ++t) {
      reader::SpeciesFrame rods;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          const int n = ((i + j + t) % 2 == 0) ? 4 : 2;
          for (int k = 0; k < n; ++k)
            rods.position.push_back({9.0 * i + 1 + 2 * k, 9.0 * j + 4, 0});
        }
      w.add_frame(t, 0.2 * t, rods);
    }
  }
  ASSERT_EQ(run_tool("rb-density-autocorr", "--in " + in + " --out " + out + " --max-lag 10"), 0);
  const auto c = read_dataset(out, "/C"), lag = read_dataset(out, "/lag");
  ASSERT_EQ(c.size(), 11u);
  for (std::size_t k = 0; k < c.size(); ++k) {
    EXPECT_NEAR(c[k], (k % 2 == 0 ? 1.0 : -1.0) / std::pow(9.0, 4), 1e-12);
    EXPECT_NEAR(lag[k], 0.2 * k, 1e-12);
  }
  std::filesystem::remove(out);
  EXPECT_EQ(run_tool("rb-density-autocorr", "--in " + in + " --out " + out + " --max-lag 30"), 1);
  EXPECT_EQ(run_tool("rb-density-autocorr", "--in " + in + " --out " + out + " --fit-min 0"), 1);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(in);
}
