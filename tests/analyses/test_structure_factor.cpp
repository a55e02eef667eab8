// Transverse orientation structure factors (analyses/structure-factor) on planted fields with
// analytic answers. Rods sit on an n x n lattice of a box of side L, so that
// sum_i exp(i (q - q').R_i) = N delta_{q q'} exactly for lattice q, q' with |m|, |n| < n, and
// their headings make n_perp_i = eps cos(q0.R_i - w0 t) (rotated by the flock direction):
//  - dp(q0, t) = (eps N / 2) exp(-i w0 t) exactly, so S0(q0) = eps^2 N / 4 (to 1e-9) and S0 = 0
//    (below 1e-20) at every other q of the set;
//  - its spectrum peaks at +w0 (forward) or -w0 (backward, for w0 < 0) with the window's width
//    1.44 * 2 pi / (W dt) (to 3%, as in test_spectral), and there is no peak of the other sense
//    above 10% (Hann side lobes are below 0.1%);
//  - amplitudes A_k ~ k^(-alpha/2) give S0 ~ q^-alpha and alpha back to 1e-6 (exact data);
//  - independent damped modes of decay rate Gamma_k = G k^beta give Lorentzians whose fitted full
//    width is 2 Gamma_k (within 10%) and centre w0 (within 0.1 Gamma), and beta back within 0.1
//    (255 Welch segments; over seeds 1-8 the widths scattered by up to 9% and beta by up to
//    0.08 over this factor 11 in width; the half-height crossings on the same spectra were up
//    to 40% too narrow, which is why the Lorentzian fit exists). Gamma dt <= 0.17 keeps the
//    discrete-time spectrum within 1% of a Lorentzian near its peak.
// The executable recovers the planted mode and speed end to end and writes nothing on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "grid.hpp"
#include "structure_factor.hpp"
#include "synthetic_h5md.hpp"

using namespace rodbead;
using namespace rodbead::analyses;
namespace sf = rodbead::analyses::structure_factor;
using rodbead::reader::Vec2;
using rodbead::reader::Vec3;

namespace {

using synthetic::read_dataset;
using synthetic::run_tool;

constexpr double kPi = std::numbers::pi;

struct Lattice {
  double L;
  int side;
  std::vector<Vec3> r;
};

Lattice lattice(double L, int side) {
  Lattice lat{L, side, {}};
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      lat.r.push_back({(i + 0.5) * L / side, (j + 0.5) * L / side, 0.4});
  return lat;
}

// Headings (3D axes, slightly tilted) with n . e_perp = n_perp[i], flock along `flock`.
std::vector<Vec3> axes_with(const std::vector<double>& n_perp, const Vec2& flock) {
  std::vector<Vec3> axes;
  for (double s : n_perp) {
    const double c = std::sqrt(1 - s * s);
    axes.push_back(
        {0.99 * (c * flock[0] - s * flock[1]), 0.99 * (c * flock[1] + s * flock[0]), 0.14});
  }
  return axes;
}

std::vector<double> planted_wave(const Lattice& lat, const Wavevector& q0, double eps,
                                 double phase) {
  std::vector<double> n_perp;
  for (const Vec3& r : lat.r)
    n_perp.push_back(eps * std::cos(q0.qx * r[0] + q0.qy * r[1] - phase));
  return n_perp;
}

} // namespace

TEST(TransverseModes, PlantedWaveGivesItsAnalyticStaticFactorAndNothingElse) {
  const Lattice lat = lattice(64.0, 16);
  const double angle = kPi / 6, eps = 0.3;
  const Vec2 flock{std::cos(angle), std::sin(angle)};
  const Wavevector q0 = lattice_wavevector(2, 3, lat.L);
  std::vector<Wavevector> qs = {q0, lattice_wavevector(3, 2, lat.L),
                                lattice_wavevector(-2, 3, lat.L), lattice_wavevector(1, 0, lat.L)};
  const auto headings = in_plane_headings(axes_with(planted_wave(lat, q0, eps, 0.4), flock));
  const auto dp = sf::transverse_modes(qs, lat.r, headings, flock, lat.L);
  const double N = lat.r.size();
  EXPECT_NEAR(std::norm(dp[0]) / N, eps * eps * N / 4, 1e-9 * eps * eps * N);
  EXPECT_NEAR(std::arg(dp[0]), -0.4, 1e-9);
  for (std::size_t j = 1; j < qs.size(); ++j)
    EXPECT_LT(std::norm(dp[j]) / N, 1e-20);
  EXPECT_NEAR(sf::angle_to_flock(q0, flock), std::atan2(3, 2) - angle, 1e-12);
}

TEST(TransverseModes, TravellingWaveGivesItsPeakAndTheWindowWidth) {
  const Lattice lat = lattice(64.0, 16);
  const Vec2 flock = sf::flock_direction({-3.0, 0.0}); // flock along -x
  const double dt = 0.05, w0 = -7.3, eps = 0.2;        // backward wave
  const std::size_t T = 512, W = 128;
  const Wavevector q0 = lattice_wavevector(-4, 0, lat.L); // theta = 0 to the flock
  std::vector<Wavevector> qs = {q0};
  std::vector<Complex> series;
  for (std::size_t t = 0; t < T; ++t) {
    const auto n = in_plane_headings(axes_with(planted_wave(lat, q0, eps, w0 * t * dt), flock));
    series.push_back(sf::transverse_modes(qs, lat.r, n, flock, lat.L)[0]);
  }
  EXPECT_NEAR(sf::static_factor(series, lat.r.size(), 8).s0, eps * eps * lat.r.size() / 4, 1e-9);
  const WelchEstimator welch(T, W, 4, dt);
  const auto peaks = sf::mode_peaks(welch(series), 0.1);
  ASSERT_TRUE(peaks.has_backward);
  EXPECT_FALSE(peaks.has_forward);
  EXPECT_NEAR(peaks.backward.omega, w0, 0.01 * 2 * kPi / (W * dt));
  EXPECT_NEAR(peaks.backward.width, welch.window_width(), 0.03 * welch.window_width());
}

TEST(Exponents, PlantedPowerLawStaticFactorGivesAlpha) {
  const Lattice lat = lattice(64.0, 32);
  const Vec2 flock{1, 0};
  const double alpha = 1.25;
  std::vector<Wavevector> qs;
  std::vector<double> n_perp(lat.r.size(), 0.0);
  for (int k = 1; k <= 8; ++k) {
    qs.push_back(lattice_wavevector(0, k, lat.L)); // theta = pi/2
    const auto wave = planted_wave(lat, qs.back(), 0.05 * std::pow(k, -alpha / 2), 0.3 * k);
    for (std::size_t i = 0; i < n_perp.size(); ++i)
      n_perp[i] += wave[i];
  }
  const auto dp =
      sf::transverse_modes(qs, lat.r, in_plane_headings(axes_with(n_perp, flock)), flock, lat.L);
  std::vector<double> q, s0, err(qs.size(), 0.0);
  for (std::size_t j = 0; j < qs.size(); ++j) {
    q.push_back(qs[j].magnitude);
    s0.push_back(std::norm(dp[j]) / lat.r.size());
  }
  const auto a = sf::fit_alpha(q, s0, err);
  EXPECT_NEAR(a.value, alpha, 1e-6);
  EXPECT_EQ(a.points, 8u);
}

TEST(Exponents, DampedModesGiveLorentzianWidthsAndBeta) {
  const double dt = 0.002, beta = 1.5, G = 15.0, c = 50.0, L = 64.0;
  const std::size_t T = 1 << 17, W = 1024;
  const WelchEstimator welch(T, W, 4, dt);
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g;
  std::vector<double> q, width;
  for (int k = 1; k <= 5; ++k) {
    const double qk = 2 * kPi * k / L, gamma = G * std::pow(k, beta), w0 = c * qk;
    const Complex decay = std::exp(Complex(-gamma, -w0) * dt);
    const double kick = std::sqrt((1 - std::exp(-2 * gamma * dt)) / 2);
    std::vector<Complex> x(T);
    for (std::size_t t = 1; t < T; ++t)
      x[t] = decay * x[t - 1] + kick * Complex(g(rng), g(rng));
    const auto peaks = sf::mode_peaks(welch(x), 0.3);
    ASSERT_TRUE(peaks.has_forward) << "k = " << k;
    q.push_back(qk);
    ASSERT_TRUE(peaks.forward_fit.ok);
    width.push_back(peaks.forward_fit.width);
    EXPECT_NEAR(peaks.forward_fit.width, 2 * gamma, 0.1 * 2 * gamma) << "k = " << k;
    EXPECT_NEAR(peaks.forward_fit.omega, w0, 0.1 * gamma) << "k = " << k;
  }
  const auto b = sf::fit_beta(q, width, 1.5 * welch.window_width());
  EXPECT_EQ(b.points, 5u);
  EXPECT_NEAR(b.value, beta, 0.1);
}

TEST(RbStructureFactor, RecoversAPlantedSoundModeEndToEnd) {
  const Lattice lat = lattice(64.0, 16);
  const std::string in = synthetic::temp_path("sf.h5"), out = synthetic::temp_path("sf-out.h5");
  const double dt = 0.1, w0 = 2.1, eps = 0.25;
  const Wavevector q0 = lattice_wavevector(3, 0, lat.L);
  {
    synthetic::SyntheticHeader h;
    h.box_length = lat.L;
    h.rods = lat.r.size();
    synthetic::SyntheticWriter w(in, h);
    for (int t = 0; t < 96; ++t) {
      reader::SpeciesFrame rods;
      rods.position = lat.r;
      rods.orientation = axes_with(planted_wave(lat, q0, eps, w0 * t * dt), {1, 0});
      w.add_frame(t, t * dt, rods);
    }
  }
  ASSERT_EQ(run_tool("rb-structure-factor",
                     "--in " + in + " --out " + out + " --window 48 --polar-k 0 --map-k 4"),
            0);
  const auto s0 = read_dataset(out, "/direction_0/S0");
  const auto omega = read_dataset(out, "/direction_0/forward_omega");
  const auto speed = read_dataset(out, "/direction_0/forward_speed");
  ASSERT_EQ(s0.size(), 7u); // k_max = round(64 / (2 * 4.5))
  EXPECT_NEAR(s0[2], eps * eps * lat.r.size() / 4, 1e-9);
  EXPECT_LT(s0[0], 1e-20);
  EXPECT_NEAR(omega[2], w0, 0.01 * 2 * kPi / (48 * dt));
  EXPECT_NEAR(speed[2], w0 / q0.magnitude, 0.01 * w0 / q0.magnitude);
  std::filesystem::remove(out);
  EXPECT_EQ(run_tool("rb-structure-factor", "--in " + in + " --out " + out + " --window 200"), 1);
  EXPECT_EQ(run_tool("rb-structure-factor", "--in " + in + " --out " + out + " --angles 0,x"), 1);
  EXPECT_EQ(run_tool("rb-structure-factor", "--in " + in + " --out " + out + " --first 90"), 1);
  synthetic::remove_object(in, "/particles/rods/position");
  EXPECT_EQ(run_tool("rb-structure-factor", "--in " + in + " --out " + out), 1);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(in);
}
