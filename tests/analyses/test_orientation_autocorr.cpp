// C(t) and tau against analytic answers: rods turning at a constant rate w give C(t) = cos(w t)
// exactly; planted rotational diffusion (angle increments N(0, 2 D dt)) gives C(t) = exp(-D t)
// and tau = 1/D within the reported error; runs with D ~ eps^2 give tau ~ eps^-2; too few frames
// for the lag, unequal frame spacing and missing datasets are errors that write nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "orientation_autocorr.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
using namespace rodbead::analyses;
namespace oa = rodbead::analyses::orientation_autocorr;

namespace {

// `rods` independent rotational random walks with diffusion constant D, frames dt apart.
std::string write_diffusion(double D, double eps, std::size_t rods, std::size_t frames, double dt,
                            std::uint64_t seed) {
  synthetic::SyntheticHeader header;
  header.rods = rods;
  header.scene = {{"noise", {{"eps", eps}}}};
  const std::string path = synthetic::temp_path("oa.h5");
  synthetic::SyntheticWriter writer(path, header);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0, std::sqrt(2 * D * dt));
  std::vector<double> theta(rods, 0.0);
  for (std::size_t f = 0; f < frames; ++f) {
    reader::SpeciesFrame r;
    r.orientation = synthetic::headings(theta);
    writer.add_frame(f, f * dt, r);
    for (auto& t : theta)
      t += step(rng);
  }
  return path;
}

} // namespace

TEST(OrientationAutocorr, ConstantRotationGivesCosine) {
  const double w = 0.3;
  oa::Headings h;
  for (int f = 0; f < 50; ++f)
    h.push_back({{std::cos(w * f), std::sin(w * f)}, {std::cos(1 - w * f), std::sin(1 - w * f)}});
  const auto c = oa::autocorrelation(h, 0, 50, 10);
  for (int k = 0; k <= 10; ++k)
    EXPECT_NEAR(c[k], std::cos(w * k), 1e-13);
  EXPECT_THROW(oa::autocorrelation(h, 0, 10, 10), std::invalid_argument);
}

TEST(OrientationAutocorr, PlantedDiffusionGivesTauBack) {
  // D = 1 /s (tau = 1 s), 40 rods, 2500 frames of 0.01 s: 5 blocks of 5 tau each. The fitted tau
  // must lie within 4 reported errors of 1 s, and the error itself must be small (< 8%) and not
  // absurdly small (> 0.5%), so that the first check has teeth.
  const std::string path = write_diffusion(1.0, 0.015, 40, 2500, 0.01, 7);
  const std::string out = synthetic::temp_path("oa-out.h5");
  synthetic::call_command(oa::run_command, {"--in", path, "--out", out, "--max-lag", "1.5"});
  const double tau = synthetic::read_number_attribute(out, "/runs/0", "tau");
  const double error = synthetic::read_number_attribute(out, "/runs/0", "tau_error");
  EXPECT_NEAR(tau, 1.0, 4 * error) << "tau " << tau << " +- " << error;
  EXPECT_LT(error, 0.08);
  EXPECT_GT(error, 0.005);
  const auto c = synthetic::read_dataset(out, "/runs/0/C");
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  EXPECT_NEAR(c[100], std::exp(-1.0), 0.05); // C(1 s) = e^-1
  EXPECT_DOUBLE_EQ(synthetic::read_number_attribute(out, "/runs/0", "eps"), 0.015);
  std::filesystem::remove(out);
  std::filesystem::remove(path);
}

TEST(OrientationAutocorr, TauScalesAsEpsToTheMinusTwo) {
  // D = (eps / 0.02)^2 /s: tau = 2, 1, 0.5 s for eps = 0.02/sqrt(2), 0.02, 0.02 sqrt(2).
  std::vector<std::string> paths;
  std::vector<std::string> args;
  int seed = 10;
  for (double eps : {0.02 / std::sqrt(2.0), 0.02, 0.02 * std::sqrt(2.0)}) {
    paths.push_back(write_diffusion(std::pow(eps / 0.02, 2), eps, 40, 1500, 0.02, seed++));
    args.insert(args.end(), {"--in", paths.back()});
  }
  const std::string out = synthetic::temp_path("oa-eps.h5");
  args.insert(args.end(), {"--out", out, "--max-lag", "1.2"});
  synthetic::call_command(oa::run_command, args);
  const double b = synthetic::read_number_attribute(out, "/tau_vs_eps", "exponent");
  const double db = synthetic::read_number_attribute(out, "/tau_vs_eps", "exponent_error");
  EXPECT_NEAR(b, -2.0, 4 * db) << "exponent " << b << " +- " << db;
  EXPECT_LT(db, 0.3);
  std::filesystem::remove(out);
  for (const auto& p : paths)
    std::filesystem::remove(p);
}

TEST(OrientationAutocorr, BadInputsWriteNothing) {
  const std::string path = write_diffusion(1.0, 0.015, 5, 100, 0.01, 1);
  const std::string out = synthetic::temp_path("oa-bad.h5");
  try {
    synthetic::call_command(oa::run_command, {"--in", path, "--out", out, "--max-lag", "0.5"});
    ADD_FAILURE() << "a lag of 50 frames in blocks of 20 must be refused";
  } catch (const reader::Error& e) {
    EXPECT_NE(std::string(e.what()).find("too few frames for the requested lag"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  // Unequal spacing.
  synthetic::SyntheticHeader header;
  header.rods = 2;
  const std::string uneven = synthetic::temp_path("oa-uneven.h5");
  {
    synthetic::SyntheticWriter writer(uneven, header);
    for (double t : {0.0, 0.1, 0.3, 0.4, 0.5, 0.6})
      writer.add_frame(0, t, {});
  }
  EXPECT_THROW(synthetic::call_command(oa::run_command, {"--in", uneven, "--out", out}),
               reader::Error);
  synthetic::remove_object(path, "/particles/rods/orientation/value");
  EXPECT_THROW(
      synthetic::call_command(oa::run_command, {"--in", path, "--out", out, "--max-lag", "0.02"}),
      reader::Error);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(path);
  std::filesystem::remove(uneven);
}
