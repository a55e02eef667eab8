// Block averages and least-squares fits (definitions in stats.hpp). The linear fit is solved in
// closed form through the weighted normal equations; nonlinear fits use Eigen's
// Levenberg-Marquardt and then take the covariance from the Jacobian at the minimum.
#include "stats.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/NonLinearOptimization>

namespace rodbead::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_inputs(const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& sigma, std::size_t params) {
  if (x.size() != y.size())
    throw std::invalid_argument("fit: x and y differ in length");
  if (!sigma.empty() && sigma.size() != x.size())
    throw std::invalid_argument("fit: sigma and y differ in length");
  if (x.size() < params)
    throw std::invalid_argument("fit: " + std::to_string(x.size()) + " points for " +
                                std::to_string(params) + " parameters");
  for (double s : sigma)
    if (!(s > 0))
      throw std::invalid_argument("fit: every sigma must be positive");
}

// Fills chi2, dof, covariance-derived errors and goodness from residuals and the Jacobian.
void finish(Fit& fit, const Eigen::VectorXd& weighted_residual, const Eigen::MatrixXd& weighted_J,
            bool sigmas_known) {
  const auto n = static_cast<int>(weighted_residual.size());
  const auto k = static_cast<int>(fit.params.size());
  fit.sigmas_known = sigmas_known;
  fit.chi2 = weighted_residual.squaredNorm();
  fit.dof = n - k;
  fit.reduced_chi2 = fit.dof > 0 ? fit.chi2 / fit.dof : kNaN;
  Eigen::MatrixXd covariance = (weighted_J.transpose() * weighted_J).inverse();
  if (!sigmas_known)
    covariance *= fit.reduced_chi2;
  fit.p_value = sigmas_known ? chi2_survival(fit.chi2, fit.dof) : kNaN;
  fit.covariance.assign(k, std::vector<double>(k));
  fit.errors.resize(k);
  for (int a = 0; a < k; ++a) {
    fit.errors[a] = std::sqrt(covariance(a, a));
    for (int b = 0; b < k; ++b)
      fit.covariance[a][b] = covariance(a, b);
  }
}

double r_squared(const std::vector<double>& y, const std::vector<double>& prediction) {
  const double y_mean = mean(y);
  double residual = 0, total = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    residual += (y[i] - prediction[i]) * (y[i] - prediction[i]);
    total += (y[i] - y_mean) * (y[i] - y_mean);
  }
  return total > 0 ? 1 - residual / total : kNaN;
}

double weight(const std::vector<double>& sigma, std::size_t i) {
  return sigma.empty() ? 1.0 : 1.0 / sigma[i];
}

// Series for the lower regularised incomplete gamma P(a, x), for x < a + 1.
double gamma_p_series(double a, double x) {
  double term = 1 / a, sum = term;
  for (int n = 1; n < 1000 && std::abs(term) > 1e-16 * std::abs(sum); ++n) {
    term *= x / (a + n);
    sum += term;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction (modified Lentz) for the upper regularised incomplete gamma Q(a, x).
double gamma_q_fraction(double a, double x) {
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    d = std::abs(d) < tiny ? tiny : d;
    c = b + an / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-15)
      break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

struct LmFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  const Model* model;
  const std::vector<double>* x;
  const std::vector<double>* y;
  const std::vector<double>* sigma;
  int params;
  int inputs() const { return params; }
  int values() const { return static_cast<int>(x->size()); }
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& residual) const {
    const std::vector<double> pv(p.data(), p.data() + p.size());
    for (std::size_t i = 0; i < x->size(); ++i)
      residual[i] = ((*y)[i] - (*model)((*x)[i], pv)) * weight(*sigma, i);
    return 0;
  }
};

} // namespace

BlockAverage block_average(const std::vector<double>& series, std::size_t blocks) {
  if (blocks < 2)
    throw std::invalid_argument("block average: need at least 2 blocks");
  if (series.size() < blocks)
    throw std::invalid_argument("block average: " + std::to_string(series.size()) +
                                " samples for " + std::to_string(blocks) + " blocks");
  BlockAverage out;
  out.blocks = blocks;
  out.block_length = series.size() / blocks;
  std::vector<double> block_means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t i = 0; i < out.block_length; ++i)
      block_means[b] += series[b * out.block_length + i];
    block_means[b] /= static_cast<double>(out.block_length);
  }
  out.mean = mean(block_means);
  out.error = standard_deviation(block_means) / std::sqrt(static_cast<double>(blocks));
  return out;
}

double mean(const std::vector<double>& values) {
  if (values.empty())
    return kNaN;
  double sum = 0;
  for (double v : values)
    sum += v;
  return sum / static_cast<double>(values.size());
}

double standard_deviation(const std::vector<double>& values) {
  if (values.size() < 2)
    return 0;
  const double m = mean(values);
  double sum = 0;
  for (double v : values)
    sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

Fit fit_linear(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<double>& sigma) {
  check_inputs(x, y, sigma, 2);
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd J(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = weight(sigma, i);
    J(i, 0) = w;
    J(i, 1) = w * x[i];
    b[i] = w * y[i];
  }
  const Eigen::Vector2d p = J.colPivHouseholderQr().solve(b);
  Fit fit;
  fit.names = {"intercept", "slope"};
  fit.params = {p[0], p[1]};
  std::vector<double> prediction(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    prediction[i] = p[0] + p[1] * x[i];
  finish(fit, b - J * p, J, !sigma.empty());
  fit.r_squared = r_squared(y, prediction);
  return fit;
}

Fit fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& sigma) {
  check_inputs(x, y, sigma, 2);
  std::vector<double> lx(x.size()), ly(y.size()), ls;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0 && y[i] > 0))
      throw std::invalid_argument("power-law fit: x and y must be > 0");
    lx[i] = std::log(x[i]);
    ly[i] = std::log(y[i]);
    if (!sigma.empty())
      ls.push_back(sigma[i] / y[i]);
  }
  Fit fit = fit_linear(lx, ly, ls);
  fit.names = {"prefactor", "exponent"};
  const double prefactor = std::exp(fit.params[0]);
  fit.params[0] = prefactor;
  fit.errors[0] *= prefactor;
  fit.covariance[0][0] *= prefactor * prefactor;
  fit.covariance[0][1] *= prefactor;
  fit.covariance[1][0] *= prefactor;
  return fit;
}

Fit fit_model(const Model& model, const std::vector<std::string>& names,
              const std::vector<double>& x, const std::vector<double>& y,
              const std::vector<double>& p0, const std::vector<double>& sigma) {
  check_inputs(x, y, sigma, p0.size());
  if (names.size() != p0.size())
    throw std::invalid_argument("fit: one name per parameter");
  LmFunctor functor{&model, &x, &y, &sigma, static_cast<int>(p0.size())};
  Eigen::NumericalDiff<LmFunctor> numerical(functor);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<LmFunctor>> solver(numerical);
  solver.parameters.maxfev = 4000;
  solver.parameters.xtol = 1e-12;
  solver.parameters.ftol = 1e-12;
  Eigen::VectorXd p = Eigen::Map<const Eigen::VectorXd>(p0.data(), p0.size());
  const auto status = solver.minimize(p);
  if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters ||
      status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation || !p.allFinite())
    throw std::runtime_error("fit: Levenberg-Marquardt did not converge (status " +
                             std::to_string(static_cast<int>(status)) + ")");
  Eigen::VectorXd residual(x.size());
  functor(p, residual);
  Eigen::MatrixXd J(x.size(), p.size());
  numerical.df(p, J); // derivative of the residual = -weighted model Jacobian; sign cancels
  Fit fit;
  fit.names = names;
  fit.params.assign(p.data(), p.data() + p.size());
  std::vector<double> prediction(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    prediction[i] = model(x[i], fit.params);
  finish(fit, residual, J, !sigma.empty());
  fit.r_squared = r_squared(y, prediction);
  return fit;
}

Fit fit_exponential(const std::vector<double>& t, const std::vector<double>& y,
                    const std::vector<double>& sigma) {
  check_inputs(t, y, sigma, 2);
  std::vector<double> tp, lp;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (y[i] > 0) {
      tp.push_back(t[i]);
      lp.push_back(std::log(y[i]));
    }
  double amplitude = y.front(), tau = (t.back() - t.front()) / 2;
  if (tp.size() >= 2) {
    const Fit start = fit_linear(tp, lp);
    if (start.params[1] < 0) {
      amplitude = std::exp(start.params[0]);
      tau = -1 / start.params[1];
    }
  }
  const Model exponential = [](double x, const std::vector<double>& p) {
    return p[0] * std::exp(-x / p[1]);
  };
  return fit_model(exponential, {"amplitude", "tau"}, t, y, {amplitude, tau}, sigma);
}

double chi2_survival(double chi2, int dof) {
  if (dof <= 0)
    return kNaN;
  if (chi2 <= 0)
    return 1;
  const double a = 0.5 * dof, x = 0.5 * chi2;
  return x < a + 1 ? 1 - gamma_p_series(a, x) : gamma_q_fraction(a, x);
}

} // namespace rodbead::stats
