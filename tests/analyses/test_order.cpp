// rb-order against analytic answers: aligned rods give P = 1 exactly (tilted or not); N uniformly
// random headings give E[P^2] = 1/N and E[P] = sqrt(pi / 4N) (Rayleigh, large N); the transient is
// discarded; P versus Phi_b is sorted by Phi_b = N_b pi r_b^2 / L^2; bad inputs write nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "order.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
using namespace rodbead::analyses;

namespace {

std::vector<double> uniform_angles(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi);
  std::vector<double> theta(n);
  for (auto& t : theta)
    t = angle(rng);
  return theta;
}

// `frames` frames of `rods` rods; the first `aligned` frames all along +x, then random headings.
std::string write_run(std::size_t rods, std::size_t frames, std::size_t aligned,
                      std::size_t beads = 0, std::uint64_t seed = 1) {
  synthetic::SyntheticHeader header;
  header.rods = rods;
  header.beads = beads;
  const std::string path = synthetic::temp_path("order.h5");
  synthetic::SyntheticWriter writer(path, header);
  std::mt19937_64 rng(seed);
  for (std::size_t f = 0; f < frames; ++f) {
    reader::SpeciesFrame r;
    r.orientation = synthetic::headings(f < aligned ? std::vector<double>(rods, 0.0)
                                                    : uniform_angles(rng, rods));
    writer.add_frame(f, 0.1 * f, r, {});
  }
  return path;
}

} // namespace

TEST(Order, AlignedRodsGiveOne) {
  const double tilt = 0.05; // a tilted axis still has the same in-plane heading
  std::vector<reader::Vec3> axes(50, {0.6 * std::cos(tilt), 0.8 * std::cos(tilt), std::sin(tilt)});
  const auto p = order::mean_heading(axes);
  EXPECT_NEAR(p.magnitude(), 1.0, 1e-15);
  EXPECT_NEAR(p.x, 0.6, 1e-15);
}

TEST(Order, OpposedPairsCancel) {
  const auto p = order::mean_heading(synthetic::headings({0.3, 0.3 + std::numbers::pi}));
  EXPECT_NEAR(p.magnitude(), 0.0, 1e-15);
}

TEST(Order, RandomHeadingsGiveOneOverRootN) {
  // N = 400 rods, 2000 frames. N P^2 is exponential with mean 1 and s.d. 1 (large N), so its
  // frame average has s.d. 1/sqrt(2000) = 0.022; the bound is 4 s.d. E[P] = sqrt(pi/4N) = 0.0443
  // with per-frame s.d. sqrt((4 - pi)/4N) = 0.0232, so its mean has s.d. 5.2e-4; bound 4 s.d.
  std::mt19937_64 rng(3);
  const std::size_t n = 400, frames = 2000;
  double p_sum = 0, p2_sum = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    const double p = order::mean_heading(synthetic::headings(uniform_angles(rng, n))).magnitude();
    p_sum += p;
    p2_sum += p * p;
  }
  EXPECT_NEAR(n * p2_sum / frames, 1.0, 4 * 0.022);
  EXPECT_NEAR(p_sum / frames, std::sqrt(std::numbers::pi / (4 * n)), 4 * 5.2e-4);
}

TEST(Order, SteadyStateDiscardsTheTransientAndCoversTheTruth) {
  // 20 aligned frames then 400 random ones (100 rods): with the transient (2 s) discarded the
  // mean is sqrt(pi/400) = 0.0886 (the large-N Rayleigh mean; the finite-N correction is
  // O(1/N) relative, 0.1%) within 4 reported errors, and the error is close to the frame s.d.
  // sqrt((4-pi)/400)/sqrt(400) = 0.0023 (independent frames).
  const std::string path = write_run(100, 420, 20);
  const reader::Trajectory t(path);
  const auto series = order::order_series(t);
  EXPECT_DOUBLE_EQ(series.polar[0].magnitude(), 1.0);
  const auto steady = order::steady_state(series, 2.0, 10);
  EXPECT_EQ(steady.first_frame, 20u);
  EXPECT_NEAR(steady.order.mean, std::sqrt(std::numbers::pi / 400), 4 * steady.order.error);
  EXPECT_NEAR(steady.order.error, 0.0023, 0.0012);
  const auto with_transient = order::steady_state(series, 0.0, 10);
  EXPECT_GT(with_transient.order.mean - steady.order.mean, 10 * steady.order.error);
  EXPECT_THROW(order::steady_state(series, 41.5, 10), std::invalid_argument);
  std::filesystem::remove(path);
}

TEST(Order, CommandWritesPVersusPhiBSorted) {
  const std::string many = write_run(20, 40, 40, 300), few = write_run(20, 40, 0, 100, 9);
  const std::string out = synthetic::temp_path("order-result.h5");
  synthetic::call_command(order::run_command,
                          {"--in", many, "--in", few, "--out", out, "--transient", "1"});
  const auto phi_b = synthetic::read_dataset(out, "/order_vs_phi_b/phi_b");
  const auto p = synthetic::read_dataset(out, "/order_vs_phi_b/P_mean");
  const auto run = synthetic::read_dataset(out, "/order_vs_phi_b/run");
  ASSERT_EQ(phi_b.size(), 2u);
  EXPECT_NEAR(phi_b[0], 100 * std::numbers::pi * 0.16 / 1e4, 1e-15); // r_b = 0.4, L = 100
  EXPECT_EQ(run, (std::vector<double>{1, 0}));
  EXPECT_DOUBLE_EQ(p[1], 1.0); // the aligned run
  EXPECT_LT(p[0], 0.5);
  EXPECT_DOUBLE_EQ(synthetic::read_number_attribute(out, "/runs/0", "transient_s"), 1.0);
  EXPECT_NE(synthetic::read_text_attribute(out, "/", "inputs").find(few), std::string::npos);
  EXPECT_NE(synthetic::read_text_attribute(out, "/", "build_info").find("rb-order"),
            std::string::npos);
  for (const auto& f : {many, few, out})
    std::filesystem::remove(f);
}

TEST(Order, BadInputsWriteNothing) {
  const std::string good = write_run(10, 20, 0), out = synthetic::temp_path("order-bad.h5");
  const std::string broken = write_run(10, 20, 0);
  synthetic::remove_object(broken, "/particles/rods/orientation/value");
  const auto message = [&](const std::vector<std::string>& args) {
    try {
      synthetic::call_command(order::run_command, args);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string missing = message({"--in", good, "--in", broken, "--out", out});
  EXPECT_NE(missing.find(broken), std::string::npos) << missing;
  EXPECT_NE(missing.find("/particles/rods/orientation/value"), std::string::npos) << missing;
  EXPECT_NE(message({"--in", good, "--out", out, "--transient", "1.95"}).find("fewer than"),
            std::string::npos);
  EXPECT_NE(message({"--in", good, "--out", out, "--blocks", "x"}).find("not an integer"),
            std::string::npos);
  EXPECT_NE(message({"--in", good}).find("--out"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& f : {good, broken})
    std::filesystem::remove(f);
}
