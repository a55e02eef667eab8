// Lattice Fourier sums, Welch spectra, peak widths and FFT autocovariances with FFTW; the
// conventions and normalisations are derived in spectral.hpp.
#include "spectral.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fftw3.h>

#include "stats.hpp"

namespace rodbead::analyses {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

fftw_complex* as_fftw(Complex* p) {
  return reinterpret_cast<fftw_complex*>(p);
}

// Hann taper w_t = sin^2(pi t / W), t = 0..W-1 (the periodic form, exact 50% overlap-add).
std::vector<double> hann(std::size_t window) {
  std::vector<double> w(window);
  for (std::size_t t = 0; t < window; ++t) {
    const double s = std::sin(std::numbers::pi * static_cast<double>(t) / window);
    w[t] = s * s;
  }
  return w;
}

// exp(-i 2 pi k u / L) for k = -K..K, stored at k + K.
void fill_powers(double u, double box_length, int k_max, std::vector<Complex>& powers) {
  const Complex base = std::polar(1.0, -kTwoPi * u / box_length);
  powers[k_max] = 1.0;
  for (int k = 1; k <= k_max; ++k) {
    powers[k_max + k] = powers[k_max + k - 1] * base;
    powers[k_max - k] = std::conj(powers[k_max + k]);
  }
}

// Linear interpolation of where power crosses `level` between samples a and b.
double crossing(std::span<const double> omega, std::span<const double> power, std::size_t a,
                std::size_t b, double level) {
  const double f = (power[a] - level) / (power[a] - power[b]);
  return omega[a] + f * (omega[b] - omega[a]);
}
} // namespace

Wavevector lattice_wavevector(int m, int n, double box_length) {
  Wavevector q;
  q.m = m;
  q.n = n;
  q.qx = kTwoPi * m / box_length;
  q.qy = kTwoPi * n / box_length;
  q.magnitude = std::hypot(q.qx, q.qy);
  q.angle = std::atan2(q.qy, q.qx);
  return q;
}

std::vector<Wavevector> lattice_wavevectors_along(double angle, int k_max, double box_length) {
  std::vector<Wavevector> out;
  for (int k = 1; k <= k_max; ++k) {
    const int m = static_cast<int>(std::lround(k * std::cos(angle)));
    const int n = static_cast<int>(std::lround(k * std::sin(angle)));
    if (m == 0 && n == 0)
      continue;
    if (!out.empty() && out.back().m == m && out.back().n == n)
      continue;
    out.push_back(lattice_wavevector(m, n, box_length));
  }
  return out;
}

std::vector<Complex> lattice_fourier_sums(std::span<const Wavevector> wavevectors,
                                          std::span<const reader::Vec3> positions,
                                          std::span<const double> weights, double box_length) {
  if (!weights.empty() && weights.size() != positions.size())
    throw std::invalid_argument("lattice_fourier_sums: " + std::to_string(weights.size()) +
                                " weights for " + std::to_string(positions.size()) + " particles");
  int k_max = 0;
  for (const Wavevector& q : wavevectors)
    k_max = std::max({k_max, std::abs(q.m), std::abs(q.n)});
  std::vector<Complex> sums(wavevectors.size(), 0.0);
  std::vector<Complex> px(2 * k_max + 1), py(2 * k_max + 1);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    fill_powers(positions[i][0], box_length, k_max, px);
    fill_powers(positions[i][1], box_length, k_max, py);
    const double w = weights.empty() ? 1.0 : weights[i];
    for (std::size_t j = 0; j < wavevectors.size(); ++j)
      sums[j] += w * px[k_max + wavevectors[j].m] * py[k_max + wavevectors[j].n];
  }
  return sums;
}

WelchEstimator::WelchEstimator(std::size_t length, std::size_t window, std::size_t padding,
                               double dt)
    : length_(length), window_(window), padded_(window * std::max<std::size_t>(padding, 1)),
      dt_(dt), taper_(hann(window)) {
  if (window < 4 || window > length)
    throw std::invalid_argument("Welch: window of " + std::to_string(window) +
                                " frames needs 4 <= window <= series length " +
                                std::to_string(length));
  if (!(dt > 0))
    throw std::invalid_argument("Welch: frame spacing must be positive");
  const std::size_t hop = std::max<std::size_t>(window / 2, 1);
  for (std::size_t s = 0; s + window <= length; s += hop)
    starts_.push_back(s);
  buffer_ = reinterpret_cast<Complex*>(fftw_alloc_complex(padded_));
  plan_ = fftw_plan_dft_1d(static_cast<int>(padded_), as_fftw(buffer_), as_fftw(buffer_),
                           FFTW_BACKWARD, FFTW_ESTIMATE);
}

WelchEstimator::~WelchEstimator() {
  fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  fftw_free(buffer_);
}

double WelchEstimator::window_width() const {
  return 1.44 * kTwoPi / (window_ * dt_);
}

Spectrum WelchEstimator::operator()(std::span<const Complex> series) const {
  if (series.size() != length_)
    throw std::invalid_argument("Welch: series of " + std::to_string(series.size()) +
                                " frames, estimator built for " + std::to_string(length_));
  double taper_power = 0;
  for (double w : taper_)
    taper_power += w * w;
  std::vector<double> sum(padded_, 0.0);
  for (std::size_t start : starts_) {
    std::fill(buffer_, buffer_ + padded_, Complex(0.0));
    for (std::size_t t = 0; t < window_; ++t)
      buffer_[t] = taper_[t] * series[start + t];
    fftw_execute(static_cast<fftw_plan>(plan_)); // FFTW_BACKWARD: sum_t x_t exp(+i 2 pi k t/P W)
    for (std::size_t k = 0; k < padded_; ++k)
      sum[k] += std::norm(buffer_[k]);
  }
  Spectrum s;
  s.segments = starts_.size();
  s.omega.resize(padded_);
  s.power.resize(padded_);
  const double scale = dt_ / (taper_power * static_cast<double>(starts_.size()));
  const double step = kTwoPi / (static_cast<double>(padded_) * dt_);
  const std::size_t half = padded_ / 2;
  for (std::size_t j = 0; j < padded_; ++j) { // reorder k = -PW/2 .. PW/2-1 ascending
    const std::size_t k = (j + padded_ - half) % padded_;
    s.omega[j] = (static_cast<double>(j) - static_cast<double>(half)) * step;
    s.power[j] = scale * sum[k];
  }
  return s;
}

std::vector<Peak> find_peaks(std::span<const double> omega, std::span<const double> power,
                             double min_relative_height, std::size_t max_peaks) {
  if (omega.size() != power.size() || omega.size() < 3)
    throw std::invalid_argument("find_peaks: need equal-length grids of at least 3 samples");
  const double top = *std::max_element(power.begin(), power.end());
  std::vector<Peak> peaks;
  for (std::size_t k = 1; k + 1 < power.size(); ++k) {
    if (!(power[k] > power[k - 1] && power[k] >= power[k + 1]))
      continue;
    if (power[k] < min_relative_height * top)
      continue;
    Peak p;
    const double a = power[k - 1], b = power[k], c = power[k + 1];
    const double denom = a - 2 * b + c;
    const double shift = denom != 0 ? 0.5 * (a - c) / denom : 0.0; // vertex of the parabola
    p.omega = omega[k] + shift * (omega[k + 1] - omega[k]);
    p.height = b - 0.25 * (a - c) * shift;
    const double half = 0.5 * p.height;
    std::size_t lo = k, hi = k;
    while (lo > 0 && power[lo] >= half)
      --lo;
    while (hi + 1 < power.size() && power[hi] >= half)
      ++hi;
    if (power[lo] < half && power[hi] < half) {
      const double left = crossing(omega, power, lo, lo + 1, half);
      const double right = crossing(omega, power, hi - 1, hi, half);
      p.width = right - left;
      p.omega = 0.5 * (left + right);
    } else {
      p.width = kNaN;
    }
    peaks.push_back(p);
  }
  std::sort(peaks.begin(), peaks.end(),
            [](const Peak& x, const Peak& y) { return x.height > y.height; });
  if (peaks.size() > max_peaks)
    peaks.resize(max_peaks);
  return peaks;
}

LorentzianFit fit_lorentzian(std::span<const double> omega, std::span<const double> power,
                             const Peak& guess) {
  const double spacing = omega[1] - omega[0];
  double centre = guess.omega, width = std::isfinite(guess.width) ? guess.width : 8 * spacing;
  width = std::max(width, 8 * spacing);
  double height = guess.height;
  LorentzianFit fit;
  const stats::Model lorentzian = [](double w, const std::vector<double>& p) {
    const double u = (w - p[1]) / p[2];
    return p[0] / (1 + u * u);
  };
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<double> x, y;
    for (std::size_t k = 0; k < omega.size(); ++k)
      if (std::abs(omega[k] - centre) <= 2 * width) {
        x.push_back(omega[k]);
        y.push_back(power[k]);
      }
    if (x.size() < 5)
      return fit;
    try {
      const auto f = stats::fit_model(lorentzian, {"height", "centre", "half_width"}, x, y,
                                      {height, centre, 0.5 * width});
      height = f.params[0];
      centre = f.params[1];
      width = 2 * std::abs(f.params[2]);
      fit = {
          std::isfinite(width) && width > 0, centre, width, height, f.errors[1], 2 * f.errors[2]};
    } catch (const std::runtime_error&) {
      return LorentzianFit{};
    }
    if (!fit.ok)
      return fit;
  }
  return fit;
}

AutocovarianceEstimator::AutocovarianceEstimator(std::size_t length, std::size_t max_lag)
    : length_(length), max_lag_(max_lag) {
  if (max_lag >= length)
    throw std::invalid_argument("autocovariance: lag " + std::to_string(max_lag) +
                                " needs more than " + std::to_string(length) + " frames");
  padded_ = 1;
  while (padded_ < length + max_lag + 1)
    padded_ *= 2;
  real_ = fftw_alloc_real(padded_);
  spectrum_ = reinterpret_cast<Complex*>(fftw_alloc_complex(padded_ / 2 + 1));
  forward_ =
      fftw_plan_dft_r2c_1d(static_cast<int>(padded_), real_, as_fftw(spectrum_), FFTW_ESTIMATE);
  backward_ =
      fftw_plan_dft_c2r_1d(static_cast<int>(padded_), as_fftw(spectrum_), real_, FFTW_ESTIMATE);
}

AutocovarianceEstimator::~AutocovarianceEstimator() {
  fftw_destroy_plan(static_cast<fftw_plan>(forward_));
  fftw_destroy_plan(static_cast<fftw_plan>(backward_));
  fftw_free(real_);
  fftw_free(spectrum_);
}

std::vector<double> AutocovarianceEstimator::operator()(std::span<const double> series) const {
  if (series.size() != length_)
    throw std::invalid_argument("autocovariance: series of " + std::to_string(series.size()) +
                                " frames, estimator built for " + std::to_string(length_));
  std::fill(real_, real_ + padded_, 0.0);
  std::copy(series.begin(), series.end(), real_);
  fftw_execute(static_cast<fftw_plan>(forward_));
  for (std::size_t k = 0; k <= padded_ / 2; ++k)
    spectrum_[k] = std::norm(spectrum_[k]);
  fftw_execute(static_cast<fftw_plan>(backward_)); // unnormalised: times padded_
  std::vector<double> c(max_lag_ + 1);
  for (std::size_t lag = 0; lag <= max_lag_; ++lag)
    c[lag] = real_[lag] / (static_cast<double>(padded_) * static_cast<double>(length_ - lag));
  return c;
}

std::vector<double> unwrap_phase(std::span<const double> phase) {
  std::vector<double> out(phase.begin(), phase.end());
  for (std::size_t t = 1; t < out.size(); ++t) {
    const double jump = phase[t] - phase[t - 1];
    out[t] = out[t - 1] + jump - kTwoPi * std::round(jump / kTwoPi);
  }
  return out;
}

} // namespace rodbead::analyses
