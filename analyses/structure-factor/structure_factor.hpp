#pragma once
// The transverse orientation structure factors of the paper's section 3.1.4 (Figs. 6, 7).
//
// With e_par the flock direction (the unit vector of the time-averaged mean heading of the run)
// and e_perp = z x e_par, each rod contributes n_perp_i = n_i . e_perp (in 2D the component of
// n_i normal to the flock is this scalar times e_perp), and
//   dp(q, t) = sum_i n_perp_i exp(-i q . R_i(t)),
//   S0(q) = < |dp(q, t)|^2 >_t / N,   S(q, omega) = < |dp(q, omega)|^2 > / N,
// dp(q, omega) being the Welch-windowed time transform of spectral.hpp, normalised so that
// int S(q, omega) d omega / 2 pi = S0(q). The field is real, so dp(-q, t) = dp(q, t)*: the spectrum
// at -q is the mirror image of that at q, and one q carries both propagation senses: a peak at
// omega > 0 is a wave travelling along +q ("forward"), one at omega < 0 along -q ("backward").
//
// q set: lattice wavevectors only (spectral.hpp), q = (2 pi/L)(m, n) nearest to
// k (2 pi/L) e(theta_flock + theta), k = 1..k_max, for each requested angle theta to the flock;
// each keeps its exact angle to the flock, which for oblique theta differs from theta by at most
// ~1/(2k) rad. The direct sum costs O(N) per q per frame.
//
// Derived quantities: for the highest forward and the highest backward peak (each at least a given
// fraction of the spectrum's maximum) the half-height centre and full width (exact on clean
// spectra) and a Lorentzian fit (robust on noisy ones; spectral.hpp); omega_p(q) and Delta omega(q)
// are the Lorentzian's centre and full width, v_s = omega_p / q, and power-law fits S0 ~ q^-alpha
// and Delta omega ~ q^beta (stats.hpp fit_power_law, log-log least squares with errors). Widths
// within 1.5 window-kernel widths are resolution-limited and are left out of the beta fit.
#include <cstddef>
#include <span>
#include <vector>

#include "geometry.hpp"
#include "spectral.hpp"
#include "stats.hpp"

namespace rodbead::analyses::structure_factor {

using reader::Vec2;
using reader::Vec3;

// Unit vector along a summed heading; throws std::invalid_argument for a zero sum.
Vec2 flock_direction(const Vec2& summed_heading);

// dp_perp(q, t) for each q, from one frame's in-plane positions and unit headings.
std::vector<Complex> transverse_modes(std::span<const Wavevector> wavevectors,
                                      std::span<const Vec3> positions,
                                      std::span<const Vec2> headings, const Vec2& flock,
                                      double box_length);

// Angle of q to the flock, in (-pi, pi].
double angle_to_flock(const Wavevector& q, const Vec2& flock);

struct StaticFactor {
  double s0 = 0, error = 0; // < |dp|^2 >_t / N and its block-average error
};
// From the time series of one q; `blocks` block averages give the error (needs >= 2 per block).
StaticFactor static_factor(std::span<const Complex> series, std::size_t rods, std::size_t blocks);

struct ModePeaks {
  bool has_forward = false, has_backward = false;
  Peak forward, backward;                  // highest peak at omega > 0 and at omega < 0
  LorentzianFit forward_fit, backward_fit; // the same peaks fitted by Lorentzians
};
ModePeaks mode_peaks(const Spectrum& spectrum, double min_relative_height);

struct Exponent {
  double value = 0, error = 0;
  std::size_t points = 0;
  double reduced_chi2 = 0, p_value = 0;
};
// alpha from S0 ~ q^-alpha (errors of S0 as sigmas when all are positive).
Exponent fit_alpha(const std::vector<double>& q, const std::vector<double>& s0,
                   const std::vector<double>& s0_error);
// beta from Delta omega ~ q^beta over the points with a finite width above min_width.
Exponent fit_beta(const std::vector<double>& q, const std::vector<double>& width, double min_width);

} // namespace rodbead::analyses::structure_factor
