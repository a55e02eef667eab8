#pragma once
// The statistics every analysis reports with: block averages with their error, and least-squares
// fits with parameter errors and goodness of fit.
//
// Block averaging (Flyvbjerg & Petersen 1989): a correlated series x_1..x_n is cut into B
// contiguous blocks of equal length m = floor(n/B) (the last n - B m samples are dropped); when m
// is much longer than the correlation time the block means are independent, so the error of the
// mean is s_B / sqrt(B), with s_B the sample standard deviation of the block means.
//
// Least squares: minimise chi^2 = sum_i ((y_i - f(x_i; p)) / sigma_i)^2. The covariance of the
// parameters is (J^T W J)^-1 at the minimum (J the Jacobian, W = diag(1/sigma_i^2)). When the
// sigmas are known (given), that covariance is used as it is and the chi^2 p-value Q(dof/2,
// chi^2/2) measures the goodness of fit; when they are not given, all sigma_i = 1 and the
// covariance is scaled by chi^2/dof (the residuals estimate the noise), and there is no p-value.
// R^2 = 1 - SS_res/SS_tot is reported in both cases.
#include <functional>
#include <string>
#include <vector>

namespace rodbead::stats {

struct BlockAverage {
  double mean = 0;
  double error = 0; // standard error of the mean from the block means
  std::size_t blocks = 0, block_length = 0;
};

// Throws std::invalid_argument when there are fewer than 2 blocks or fewer samples than blocks.
BlockAverage block_average(const std::vector<double>& series, std::size_t blocks);

double mean(const std::vector<double>& values);
// Sample standard deviation (n - 1 in the denominator); 0 for fewer than two values.
double standard_deviation(const std::vector<double>& values);

struct Fit {
  std::vector<std::string> names; // parameter names, in the order of params
  std::vector<double> params, errors;
  std::vector<std::vector<double>> covariance;
  double chi2 = 0;
  int dof = 0;             // points minus parameters
  double reduced_chi2 = 0; // chi2 / dof (NaN when dof = 0)
  double p_value = 0;      // P(chi^2_dof >= chi2); NaN when the sigmas were not given
  double r_squared = 0;
  bool sigmas_known = false;
};

// y = a + b x.
Fit fit_linear(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<double>& sigma = {});

// y = A x^b, fitted as ln y = ln A + b ln x (so sigma_ln y = sigma_y / y); params {A, b}, the error
// of A propagated from that of ln A (dA = A d ln A). Needs x, y > 0. chi2 and R^2 are those of
// the log-log fit.
Fit fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& sigma = {});

// y = A exp(-t / tau), params {A, tau}: Levenberg-Marquardt started from the log-linear fit of
// the positive points.
Fit fit_exponential(const std::vector<double>& t, const std::vector<double>& y,
                    const std::vector<double>& sigma = {});

// Any model y = f(x; p) by Levenberg-Marquardt (Eigen's unsupported module) from p0, with a
// forward-difference Jacobian. Throws std::runtime_error when the minimiser fails to converge.
using Model = std::function<double(double x, const std::vector<double>& p)>;
Fit fit_model(const Model& model, const std::vector<std::string>& names,
              const std::vector<double>& x, const std::vector<double>& y,
              const std::vector<double>& p0, const std::vector<double>& sigma = {});

// Upper tail of the chi-squared distribution, Q(dof/2, chi2/2) (regularised incomplete gamma).
double chi2_survival(double chi2, int dof);

} // namespace rodbead::stats
