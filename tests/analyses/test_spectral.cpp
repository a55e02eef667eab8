// Spectral helpers (analyses/common/spectral.hpp) against analytic answers:
//  - lattice Fourier sums equal the direct sum of exp(-i q.R) and are invariant under moving a
//    particle by a box length (periodic images);
//  - a pure mode exp(-i w0 t) gives its peak at w0 (to 1% of a bin: the kernel is symmetric) and
//    the Hann kernel's width 1.44 * 2 pi / (W dt) (to 3%: linear interpolation of the
//    half-height crossings on a 4x zero-padded grid);
//  - Parseval: sum S d(omega) / 2 pi = <|x|^2> to 1e-12;
//  - a damped mode (complex Ornstein-Uhlenbeck process, decay rate Gamma) gives a Lorentzian of
//    full width 2 Gamma; with 2 Gamma = 27 window widths and 255 averaged segments (periodogram
//    scatter 1/sqrt(255) = 6% per sample, i.e. ~0.06 Gamma per half-height crossing) the centre is
//    recovered within 0.1 Gamma and the width within 12%; the Lorentzian's height 2/Gamma within
//    15% (the parabola through noisy samples at the top);
//  - the FFT autocovariance equals the direct O(T^2) sum to 1e-12.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "spectral.hpp"

using namespace rodbead::analyses;
using rodbead::reader::Vec3;

TEST(LatticeWavevectors, NearestLatticeVectorsAlongADirection) {
  const double L = 100.0;
  const auto along_x = lattice_wavevectors_along(0.0, 5, L);
  ASSERT_EQ(along_x.size(), 5u);
  EXPECT_EQ(along_x[2].m, 3);
  EXPECT_EQ(along_x[2].n, 0);
  EXPECT_NEAR(along_x[2].magnitude, 3 * 2 * std::numbers::pi / L, 1e-15);
  const auto oblique = lattice_wavevectors_along(std::numbers::pi / 3, 40, L);
  for (const auto& q : oblique) {
    EXPECT_NEAR(q.angle, std::numbers::pi / 3, 0.5); // k = 1 gives (1, 1) at 45 degrees
  }
  EXPECT_NEAR(oblique.back().angle, std::numbers::pi / 3, 0.02); // (20, 35) at 60.3 degrees
}

TEST(LatticeFourierSums, MatchTheDirectSumAndRespectPeriodicImages) {
  const double L = 37.0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, L);
  std::vector<Vec3> r(50);
  std::vector<double> w(50);
  for (std::size_t i = 0; i < r.size(); ++i) {
    r[i] = {u(rng), u(rng), 0.0};
    w[i] = std::cos(i * 1.0);
  }
  std::vector<Wavevector> qs = {lattice_wavevector(3, -2, L), lattice_wavevector(-7, 11, L),
                                lattice_wavevector(0, 1, L)};
  const auto fast = lattice_fourier_sums(qs, r, w, L);
  for (std::size_t j = 0; j < qs.size(); ++j) {
    Complex direct = 0;
    for (std::size_t i = 0; i < r.size(); ++i)
      direct += w[i] * std::polar(1.0, -(qs[j].qx * r[i][0] + qs[j].qy * r[i][1]));
    EXPECT_NEAR(std::abs(fast[j] - direct), 0.0, 1e-10);
  }
  r[7][0] += L;
  r[9][1] -= 2 * L;
  const auto moved = lattice_fourier_sums(qs, r, w, L);
  for (std::size_t j = 0; j < qs.size(); ++j)
    EXPECT_NEAR(std::abs(moved[j] - fast[j]), 0, 1e-9);
}

TEST(Welch, PureModePeaksAtItsFrequencyWithTheWindowWidth) {
  const std::size_t T = 2048, W = 256;
  const double dt = 0.01, w0 = 2 * std::numbers::pi * 7.3; // not on a bin
  std::vector<Complex> x(T);
  for (std::size_t t = 0; t < T; ++t)
    x[t] = std::polar(2.0, -w0 * t * dt);
  const WelchEstimator welch(T, W, 4, dt);
  const Spectrum s = welch(x);
  const auto peaks = find_peaks(s.omega, s.power, 0.5, 3);
  ASSERT_EQ(peaks.size(), 1u);
  const double bin = 2 * std::numbers::pi / (W * dt);
  EXPECT_NEAR(peaks[0].omega, w0, 0.01 * bin);
  EXPECT_NEAR(peaks[0].width, welch.window_width(), 0.03 * welch.window_width());
  EXPECT_EQ(s.segments, 15u); // (2048 - 256) / 128 + 1
}

TEST(Welch, ParsevalNormalisation) {
  const std::size_t T = 1000, W = 200;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  std::vector<Complex> x(T);
  for (auto& v : x)
    v = {g(rng), g(rng)};
  const double dt = 0.02;
  const WelchEstimator welch(T, W, 2, dt);
  const Spectrum s = welch(x);
  double integral = 0;
  for (double p : s.power)
    integral += p * (s.omega[1] - s.omega[0]) / (2 * std::numbers::pi);
  // Exact identity: the integral equals the taper-weighted mean of |x|^2 over the segments.
  std::vector<double> taper(W);
  double num = 0, den = 0;
  for (std::size_t start = 0; start + W <= T; start += W / 2)
    for (std::size_t t = 0; t < W; ++t) {
      const double h = std::pow(std::sin(std::numbers::pi * t / W), 2);
      num += h * h * std::norm(x[start + t]);
      den += h * h;
    }
  EXPECT_NEAR(integral, num / den, 1e-12 * integral);
}

TEST(Welch, DampedModeGivesALorentzianOfWidthTwiceTheDecayRate) {
  const double dt = 0.01, w0 = -40.0, gamma = 6.0;
  const std::size_t T = 1 << 18, W = 2048;
  // Exact discretisation of dx = (-gamma - i w0) x dt + noise: stationary, correlation
  // exp(-i w0 t - gamma |t|).
  const Complex decay = std::exp(Complex(-gamma, -w0) * dt);
  const double kick = std::sqrt((1 - std::exp(-2 * gamma * dt)) / 2);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  std::vector<Complex> x(T);
  x[0] = {g(rng) / std::sqrt(2.0), g(rng) / std::sqrt(2.0)};
  for (std::size_t t = 1; t < T; ++t)
    x[t] = decay * x[t - 1] + kick * Complex(g(rng), g(rng));
  const WelchEstimator welch(T, W, 4, dt);
  ASSERT_LT(welch.window_width(), 0.1 * 2 * gamma);
  const Spectrum s = welch(x);
  const auto peaks = find_peaks(s.omega, s.power, 0.5, 1);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peaks[0].omega, w0, 0.1 * gamma);
  EXPECT_NEAR(peaks[0].width, 2 * gamma, 0.12 * 2 * gamma);
  EXPECT_NEAR(peaks[0].height, 2 / gamma, 0.15 * 2 / gamma); // Lorentzian peak 2 Gamma / Gamma^2
}

TEST(Welch, RejectsWindowsLongerThanTheSeries) {
  EXPECT_THROW(WelchEstimator(100, 200, 1, 0.1), std::invalid_argument);
  EXPECT_THROW(WelchEstimator(100, 2, 1, 0.1), std::invalid_argument);
}

TEST(FindPeaks, TwoSeparatedLorentziansGiveTwoPeaksAndTheirWidths) {
  std::vector<double> w, p;
  for (int k = -2000; k <= 2000; ++k) {
    const double o = 0.01 * k;
    w.push_back(o);
    p.push_back(1.0 / ((o - 5) * (o - 5) + 0.25) + 0.5 / ((o + 8) * (o + 8) + 1.0));
  }
  const auto peaks = find_peaks(w, p, 0.05, 4);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].omega, 5.0, 1e-3);
  EXPECT_NEAR(peaks[0].width, 1.0, 0.01); // 2 * 0.5
  EXPECT_NEAR(peaks[1].omega, -8.0, 1e-2);
  // 2 * 1.0, raised by ~1.2% by the first peak's tail (0.006 under a half height of 0.25).
  EXPECT_NEAR(peaks[1].width, 2.0, 0.03);
}

TEST(Autocovariance, EqualsTheDirectSum) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g;
  std::vector<double> x(301);
  for (auto& v : x)
    v = g(rng);
  const AutocovarianceEstimator acf(x.size(), 50);
  const auto c = acf(x);
  for (std::size_t lag = 0; lag <= 50; ++lag) {
    double direct = 0;
    for (std::size_t t = 0; t + lag < x.size(); ++t)
      direct += x[t] * x[t + lag];
    EXPECT_NEAR(c[lag], direct / (x.size() - lag), 1e-12);
  }
  EXPECT_THROW(AutocovarianceEstimator(10, 10), std::invalid_argument);
}

TEST(UnwrapPhase, RemovesTwoPiJumps) {
  std::vector<double> wrapped, truth;
  for (int t = 0; t < 100; ++t) {
    truth.push_back(-0.9 * t);
    wrapped.push_back(std::remainder(-0.9 * t, 2 * std::numbers::pi));
  }
  const auto u = unwrap_phase(wrapped);
  for (int t = 0; t < 100; ++t)
    EXPECT_NEAR(u[t], truth[t], 1e-9);
}
