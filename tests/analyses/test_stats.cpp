// Block averages and fits (analyses/common/stats) against closed forms: exact data gives the
// planted parameters, the reported errors match the textbook formulas and cover the truth in the
// expected fraction of noisy repetitions, and the chi^2 tail matches tabulated values. Also the
// result writer: atomic, byte-reproducible, nothing left behind on failure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "result_writer.hpp"
#include "stats.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;

TEST(BlockAverage, ErrorIsTheSpreadOfBlockMeans) {
  // Block means 1 and 3: mean 2, sample s.d. sqrt(2), error sqrt(2)/sqrt(2) = 1.
  const auto b = stats::block_average({1, 1, 3, 3, 99}, 2); // the trailing sample is dropped
  EXPECT_DOUBLE_EQ(b.mean, 2.0);
  EXPECT_DOUBLE_EQ(b.error, 1.0);
  EXPECT_EQ(b.block_length, 2u);
  EXPECT_THROW(stats::block_average({1, 2, 3}, 1), std::invalid_argument);
  EXPECT_THROW(stats::block_average({1, 2, 3}, 4), std::invalid_argument);
}

TEST(BlockAverage, WhiteNoiseGivesOneOverRootN) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  std::vector<double> series(20000);
  for (auto& x : series)
    x = gauss(rng);
  const auto b = stats::block_average(series, 20);
  // The error estimate from 20 blocks has a relative spread 1/sqrt(2*19) = 16%; allow 3 of those.
  EXPECT_NEAR(b.error, 1 / std::sqrt(20000.0), 0.5 / std::sqrt(20000.0));
  EXPECT_NEAR(b.mean, 0.0, 4 / std::sqrt(20000.0));
}

TEST(FitLinear, ExactDataGivesThePlantedLine) {
  const std::vector<double> x{0, 1, 2, 3, 4}, y{2, 5, 8, 11, 14};
  const auto fit = stats::fit_linear(x, y);
  EXPECT_NEAR(fit.params[0], 2.0, 1e-12);
  EXPECT_NEAR(fit.params[1], 3.0, 1e-12);
  EXPECT_NEAR(fit.chi2, 0.0, 1e-20);
  EXPECT_EQ(fit.dof, 3);
  EXPECT_DOUBLE_EQ(fit.r_squared, 1.0);
}

TEST(FitLinear, ErrorsAreTheTextbookOnes) {
  // Known sigma: var(slope) = 1 / (S_w Sxx_w) with S_w = sum 1/s^2 and Sxx_w the weighted spread.
  const std::vector<double> x{0, 1, 2, 3}, y{0.1, 0.9, 2.2, 2.8}, s(4, 0.5);
  const auto fit = stats::fit_linear(x, y, s);
  const double sxx = (2.25 + 0.25 + 0.25 + 2.25) / 0.25; // sum (x - 1.5)^2 / s^2
  EXPECT_NEAR(fit.errors[1], std::sqrt(1 / sxx), 1e-12);
  EXPECT_TRUE(fit.sigmas_known);
  EXPECT_NEAR(fit.p_value, stats::chi2_survival(fit.chi2, 2), 1e-15);
  // Unknown sigma: the same formula with s^2 replaced by the residual variance chi2/dof.
  const auto unweighted = stats::fit_linear(x, y);
  EXPECT_NEAR(unweighted.errors[1], std::sqrt(unweighted.chi2 / 2 / 5.0), 1e-12);
  EXPECT_TRUE(std::isnan(unweighted.p_value));
}

TEST(FitLinear, ErrorsCoverTheTruthAtOneSigma) {
  // 400 noisy repetitions: |b - 3| < error in a fraction 0.683 (binomial s.d. 0.023); the p-values
  // are uniform, mean 0.5 (s.d. 0.014). Bounds are 4 s.d.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, 0.2);
  int covered = 0;
  double p_sum = 0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> x, y, s;
    for (int i = 0; i < 12; ++i) {
      x.push_back(i);
      y.push_back(1 + 3 * i + noise(rng));
      s.push_back(0.2);
    }
    const auto fit = stats::fit_linear(x, y, s);
    covered += std::abs(fit.params[1] - 3) < fit.errors[1];
    p_sum += fit.p_value;
  }
  EXPECT_NEAR(covered / double(trials), 0.683, 4 * 0.023);
  EXPECT_NEAR(p_sum / trials, 0.5, 4 * 0.0144);
}

TEST(FitPowerLaw, ExactDataGivesTheExponent) {
  std::vector<double> x, y;
  for (double v : {1.0, 2.0, 5.0, 10.0, 30.0}) {
    x.push_back(v);
    y.push_back(5 * std::pow(v, -1.5));
  }
  const auto fit = stats::fit_power_law(x, y);
  EXPECT_NEAR(fit.params[0], 5.0, 1e-12);
  EXPECT_NEAR(fit.params[1], -1.5, 1e-12);
  EXPECT_THROW(stats::fit_power_law({1, -2}, {1, 2}), std::invalid_argument);
}

TEST(FitExponential, ExactDataGivesTau) {
  std::vector<double> t, y;
  for (int i = 0; i < 30; ++i) {
    t.push_back(0.1 * i);
    y.push_back(2 * std::exp(-t.back() / 0.7));
  }
  const auto fit = stats::fit_exponential(t, y);
  EXPECT_NEAR(fit.params[0], 2.0, 1e-8);
  EXPECT_NEAR(fit.params[1], 0.7, 1e-8);
}

TEST(FitExponential, NoisyDataGivesTauWithinItsError) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.01);
  int covered = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> t, y, s;
    for (int i = 0; i < 40; ++i) {
      t.push_back(0.1 * i);
      y.push_back(std::exp(-t.back() / 1.3) + noise(rng));
      s.push_back(0.01);
    }
    const auto fit = stats::fit_exponential(t, y, s);
    covered += std::abs(fit.params[1] - 1.3) < fit.errors[1];
  }
  // Nearly linear near the minimum: coverage 0.683, binomial s.d. 0.033; 4 s.d. bound.
  EXPECT_NEAR(covered / double(trials), 0.683, 4 * 0.033);
}

TEST(FitModel, RecoversADoubleExponential) {
  const stats::Model model = [](double x, const std::vector<double>& p) {
    return p[0] * std::exp(-x / p[1]) + (1 - p[0]) * std::exp(-x / p[2]);
  };
  std::vector<double> t, y;
  for (int i = 0; i < 60; ++i) {
    t.push_back(0.25 * i);
    y.push_back(model(t.back(), {0.6, 0.5, 5.0}));
  }
  const auto fit = stats::fit_model(model, {"a", "tau1", "tau2"}, t, y, {0.5, 1.0, 3.0});
  EXPECT_NEAR(fit.params[0], 0.6, 1e-6);
  EXPECT_NEAR(fit.params[1], 0.5, 1e-6);
  EXPECT_NEAR(fit.params[2], 5.0, 1e-5);
}

TEST(Chi2Survival, MatchesTables) {
  EXPECT_NEAR(stats::chi2_survival(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(stats::chi2_survival(18.307038, 10), 0.05, 1e-6);
  EXPECT_NEAR(stats::chi2_survival(2.0, 2), std::exp(-1.0), 1e-14);
  EXPECT_NEAR(stats::chi2_survival(124.342, 100), 0.05, 1e-4);
}

TEST(ResultWriter, CommitsAtomicallyAndReproducibly) {
  const auto write = [](const std::string& path) {
    analyses::ResultWriter out(path, "test", "{\"x\":1}", {"a.h5", "b.h5"});
    out.parameter("lag", 2.5);
    out.dataset("/series/P", std::vector<double>{1, 2, 3, 4}, "1", {2, 2});
    EXPECT_FALSE(std::filesystem::exists(path)); // only the temporary exists before commit
    out.commit();
  };
  const std::string a = synthetic::temp_path("a.h5"), b = synthetic::temp_path("b.h5");
  write(a);
  write(b);
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string ca((std::istreambuf_iterator<char>(fa)), {}),
      cb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_FALSE(ca.empty());
  EXPECT_EQ(ca, cb); // no timestamps: identical content, identical bytes
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(ResultWriter, LeavesNothingWhenNotCommitted) {
  const std::string path = synthetic::temp_path("failed.h5");
  const auto leftovers = [&] {
    int n = 0;
    const auto stem = std::filesystem::path(path).filename().string();
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
      n += entry.path().filename().string().rfind(stem, 0) == 0;
    return n;
  };
  {
    analyses::ResultWriter out(path, "test", "{}", {});
    EXPECT_EQ(leftovers(), 1); // the temporary
    EXPECT_THROW(out.dataset("/x", std::vector<double>{1, 2, 3}, "", {2, 2}), std::runtime_error);
  }
  EXPECT_EQ(leftovers(), 0);
}
