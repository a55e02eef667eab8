#pragma once
// The density autocorrelation of the paper's section 3.1.5 (Fig. 9):
//   C_sigma(t) = < (sigma(r, t0 + t) - sigma0(r)) (sigma(r, t0) - sigma0(r)) >_{r, t0},
// sigma the coarse-grained rod density of grid.hpp (cells of 2 l by default, as the paper),
// sigma0(r) its time average in cell r. Per cell the autocovariance over t0 is computed by FFT
// (spectral.hpp: sum over the T - t available pairs, divided by T - t), then averaged over cells:
// O(cells T log T) time and 8 cells T bytes for the cell series.
//
// Fits of C(t)/C(0) over lags t_min..t_max (t > 0), all by least squares with unit weights
// (errors of C(t) at different t are strongly correlated, so a chi^2 with independent errors would
// mislead): one exponential A exp(-t/tau); two exponentials A1 exp(-t/tau1) + A2 exp(-t/tau2)
// (tau1 <= tau2); the logarithmic form a - b ln t of a linearised theory (Narayan et al.); and the
// Toner-Tu power law A t^(-2/3). Goodness of fit: the residual sum of squares, R^2 and Akaike's
// criterion AIC = n ln(RSS/n) + 2k (k parameters), which compares models with different k.
#include <cstddef>
#include <string>
#include <vector>

#include "stats.hpp"

namespace rodbead::analyses::density_autocorr {

// cell_series[c][t]: density of cell c at frame t; all of equal length T > max_lag.
std::vector<double> density_autocorrelation(const std::vector<std::vector<double>>& cell_series,
                                            std::size_t max_lag);

struct ModelFit {
  std::string name;
  bool ok = false;
  std::string failure; // why the fit failed, when it did
  stats::Fit fit;
  double rss = 0, aic = 0;
  std::vector<double> curve; // the model at every t given
};

// The four models on (t, c) restricted to t_min <= t <= t_max, t > 0; curves on all t > 0 given.
std::vector<ModelFit> fit_models(const std::vector<double>& t, const std::vector<double>& c,
                                 double t_min, double t_max);

} // namespace rodbead::analyses::density_autocorr
