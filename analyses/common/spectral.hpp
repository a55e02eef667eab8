#pragma once
// Spectral helpers shared by structure-factor, band-profile and density-autocorr.
//
// Lattice wavevectors. Under periodic boundaries only q = (2 pi / L)(m, n), m, n integers, are
// Fourier modes of the box; a sum over particles of w_i exp(-i q.R_i) at any other q depends on
// where the box is cut. So a direction theta is sampled by the lattice vectors nearest to
// k (2 pi / L)(cos theta, sin theta), k = 1, 2, ..., and each keeps its exact (m, n), |q| and
// angle.
//
// Windowed time transform (Welch). The paper's X(omega) = int dt exp(+i omega t) x(t) (sign: a mode
// x ~ exp(-i omega0 t) peaks at omega = +omega0, so omega > 0 at +q is a wave moving along +q) is
// estimated on segments of W frames (spacing dt) overlapping by half, each multiplied by a Hann
// window w_t and zero-padded to P W points, and the periodograms averaged:
//   S(omega_k) = < dt |sum_t w_t x_t exp(i omega_k t dt)|^2 > / sum_t w_t^2,
//   omega_k = 2 pi k / (P W dt), k = -PW/2 .. PW/2 - 1.
// This normalisation makes sum_k S(omega_k) d omega / (2 pi) = <|x|^2> (Parseval), so a process
// with correlation <x(t) x*(0)> = exp(-i omega0 t - Gamma |t|) gives the Lorentzian
// 2 Gamma / ((omega - omega0)^2 + Gamma^2), of full width at half maximum 2 Gamma, convolved with
// the Hann kernel, whose own width is 1.44 bins, i.e. 1.44 * 2 pi / (W dt) (Harris 1978).
//
// Peaks and widths. A peak is a local maximum at least a given fraction of the largest. Its height
// is the vertex of the parabola through the three samples around it; its width is the full width
// at half that height, the two crossings linearly interpolated (zero padding makes the samples
// dense enough for that); its position is the centre of that half-height interval, which is the
// maximum for a symmetric peak and, unlike the arg-max, is not thrown about by the periodogram's
// scatter on a flat top. A peak whose half-height crossing is not found before the ends of the
// spectrum has width NaN and the parabola's vertex as position.
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "geometry.hpp"

namespace rodbead::analyses {

using Complex = std::complex<double>;

struct Wavevector {
  int m = 0, n = 0;      // q = (2 pi / L)(m, n)
  double qx = 0, qy = 0; // mm^-1
  double magnitude = 0;  // |q|, mm^-1
  double angle = 0;      // atan2(qy, qx), rad
};

Wavevector lattice_wavevector(int m, int n, double box_length);
// The lattice vectors nearest k (2 pi/L)(cos angle, sin angle) for k = 1..k_max, in order of k,
// with repeats (possible at small k for oblique angles) and q = 0 dropped.
std::vector<Wavevector> lattice_wavevectors_along(double angle, int k_max, double box_length);

// F(q) = sum_i weight_i exp(-i q.R_i) for every q in `wavevectors` (lattice vectors only), from
// the in-plane positions. Cost O(N (2 K + 1) + N Nq) with K the largest |m| or |n|: each
// exp(-i q.R_i) is a product of tabulated powers of exp(-i 2 pi x_i / L) and exp(-i 2 pi y_i / L).
// An empty `weights` means weight 1 (the density mode).
std::vector<Complex> lattice_fourier_sums(std::span<const Wavevector> wavevectors,
                                          std::span<const reader::Vec3> positions,
                                          std::span<const double> weights, double box_length);

struct Spectrum {
  std::vector<double> omega; // rad/s, ascending
  std::vector<double> power; // normalised as in the header comment
  std::size_t segments = 0;  // periodograms averaged
};

// Welch estimator for complex series of one fixed length; owns its FFTW plan, so one estimator
// serves every wavevector. Throws std::invalid_argument if window < 4 or window > length.
class WelchEstimator {
public:
  WelchEstimator(std::size_t length, std::size_t window, std::size_t padding, double dt);
  ~WelchEstimator();
  WelchEstimator(const WelchEstimator&) = delete;
  WelchEstimator& operator=(const WelchEstimator&) = delete;

  Spectrum operator()(std::span<const Complex> series) const;
  std::size_t segments() const { return starts_.size(); }
  // Full width at half maximum of the window's own kernel, rad/s (the resolution limit).
  double window_width() const;

private:
  std::size_t length_, window_, padded_;
  double dt_;
  std::vector<double> taper_;
  std::vector<std::size_t> starts_;
  Complex* buffer_;
  void* plan_;
};

struct Peak {
  double omega = 0; // rad/s
  double height = 0;
  double width = 0; // full width at half height, rad/s (NaN if a crossing is missing)
};

// A Lorentzian h / (1 + ((omega - omega0) / g)^2), of full width 2 g, least-squares fitted
// (stats::fit_model) to the samples within two widths of the centre, starting from a peak of
// find_peaks and refitting three times on the range given by the previous fit. Robust where the
// half-height crossings are not: on a noisy periodogram whose peak spans many samples, the first
// sample to fall below half height lies well inside the true width. Errors treat the samples as
// independent; zero padding by P correlates neighbours, so they are ~sqrt(P) too small.
struct LorentzianFit {
  bool ok = false; // false when the minimiser failed or the width came out non-positive
  double omega = 0, width = 0, height = 0; // centre, full width 2 g, height h
  double omega_error = 0, width_error = 0;
};
LorentzianFit fit_lorentzian(std::span<const double> omega, std::span<const double> power,
                             const Peak& guess);

// Local maxima of `power` (on the ascending grid `omega`) of height >= min_relative_height times
// the largest, highest first, at most max_peaks of them.
std::vector<Peak> find_peaks(std::span<const double> omega, std::span<const double> power,
                             double min_relative_height, std::size_t max_peaks);

// Autocovariance estimate c(lag) = sum_t x_t x_{t+lag} / (T - lag), lag = 0..max_lag, of real
// series of length T, by FFT zero-padded to avoid wrap-around: O(T log T) per series. Owns its
// FFTW plans. Throws std::invalid_argument if max_lag >= T.
class AutocovarianceEstimator {
public:
  AutocovarianceEstimator(std::size_t length, std::size_t max_lag);
  ~AutocovarianceEstimator();
  AutocovarianceEstimator(const AutocovarianceEstimator&) = delete;
  AutocovarianceEstimator& operator=(const AutocovarianceEstimator&) = delete;

  std::vector<double> operator()(std::span<const double> series) const;

private:
  std::size_t length_, max_lag_, padded_;
  double* real_;
  Complex* spectrum_;
  void* forward_;
  void* backward_;
};

// Adds multiples of 2 pi so that successive phases differ by less than pi.
std::vector<double> unwrap_phase(std::span<const double> phase);

} // namespace rodbead::analyses
