// Transverse orientation structure factors, peaks and exponents; definitions in
// structure_factor.hpp (paper section 3.1.4).
#include "structure_factor.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace rodbead::analyses::structure_factor {

Vec2 flock_direction(const Vec2& summed_heading) {
  const double norm = std::hypot(summed_heading[0], summed_heading[1]);
  if (!(norm > 0))
    throw std::invalid_argument("no flock direction: the mean heading is zero");
  return {summed_heading[0] / norm, summed_heading[1] / norm};
}

std::vector<Complex> transverse_modes(std::span<const Wavevector> wavevectors,
                                      std::span<const Vec3> positions,
                                      std::span<const Vec2> headings, const Vec2& flock,
                                      double box_length) {
  if (headings.size() != positions.size())
    throw std::invalid_argument("transverse_modes: headings and positions differ in number");
  std::vector<double> n_perp(headings.size());
  for (std::size_t i = 0; i < headings.size(); ++i)
    n_perp[i] = -flock[1] * headings[i][0] + flock[0] * headings[i][1]; // n . (z x e_par)
  return lattice_fourier_sums(wavevectors, positions, n_perp, box_length);
}

double angle_to_flock(const Wavevector& q, const Vec2& flock) {
  return std::remainder(q.angle - std::atan2(flock[1], flock[0]), 2 * std::numbers::pi);
}

StaticFactor static_factor(std::span<const Complex> series, std::size_t rods, std::size_t blocks) {
  std::vector<double> power(series.size());
  for (std::size_t t = 0; t < series.size(); ++t)
    power[t] = std::norm(series[t]) / static_cast<double>(rods);
  const stats::BlockAverage b = stats::block_average(power, blocks);
  return {b.mean, b.error};
}

ModePeaks mode_peaks(const Spectrum& spectrum, double min_relative_height) {
  ModePeaks m;
  for (const Peak& p : find_peaks(spectrum.omega, spectrum.power, min_relative_height,
                                  spectrum.power.size())) { // highest first
    if (p.omega > 0 && !m.has_forward) {
      m.forward = p;
      m.has_forward = true;
    } else if (p.omega < 0 && !m.has_backward) {
      m.backward = p;
      m.has_backward = true;
    }
  }
  if (m.has_forward)
    m.forward_fit = fit_lorentzian(spectrum.omega, spectrum.power, m.forward);
  if (m.has_backward)
    m.backward_fit = fit_lorentzian(spectrum.omega, spectrum.power, m.backward);
  return m;
}

namespace {
Exponent exponent_of(const stats::Fit& fit, double sign, std::size_t points) {
  return {sign * fit.params[1], fit.errors[1], points, fit.reduced_chi2, fit.p_value};
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
} // namespace

Exponent fit_alpha(const std::vector<double>& q, const std::vector<double>& s0,
                   const std::vector<double>& s0_error) {
  if (q.size() < 3)
    return {kNaN, kNaN, q.size(), kNaN, kNaN};
  bool errors_usable = true;
  for (double e : s0_error)
    errors_usable = errors_usable && e > 0;
  const auto fit = stats::fit_power_law(q, s0, errors_usable ? s0_error : std::vector<double>{});
  return exponent_of(fit, -1.0, q.size());
}

Exponent fit_beta(const std::vector<double>& q, const std::vector<double>& width,
                  double min_width) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (std::isfinite(width[i]) && width[i] > min_width) {
      x.push_back(q[i]);
      y.push_back(width[i]);
    }
  if (x.size() < 3)
    return {kNaN, kNaN, x.size(), kNaN, kNaN};
  return exponent_of(stats::fit_power_law(x, y), 1.0, x.size());
}

} // namespace rodbead::analyses::structure_factor
