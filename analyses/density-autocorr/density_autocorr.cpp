// Density autocorrelation and its four model fits; definitions in density_autocorr.hpp.
#include "density_autocorr.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "spectral.hpp"

namespace rodbead::analyses::density_autocorr {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Model = std::function<double(double, const std::vector<double>&)>;

const Model kOneExp = [](double t, const std::vector<double>& p) {
  return p[0] * std::exp(-t / p[1]);
};
const Model kTwoExp = [](double t, const std::vector<double>& p) {
  return p[0] * std::exp(-t / p[1]) + p[2] * std::exp(-t / p[3]);
};
const Model kLog = [](double t, const std::vector<double>& p) { return p[0] - p[1] * std::log(t); };
const Model kTonerTu = [](double t, const std::vector<double>& p) {
  return p[0] * std::pow(t, -2.0 / 3.0);
};

ModelFit finish(const std::string& name, const stats::Fit& fit, const Model& model,
                const std::vector<double>& x, const std::vector<double>& y,
                const std::vector<double>& t_all) {
  ModelFit m{name, true, "", fit, 0, 0, {}};
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - model(x[i], fit.params);
    m.rss += r * r;
  }
  const double n = static_cast<double>(x.size());
  m.aic = n * std::log(m.rss / n) + 2.0 * static_cast<double>(fit.params.size());
  for (double t : t_all)
    m.curve.push_back(t > 0 ? model(t, fit.params) : kNaN);
  return m;
}

ModelFit failed(const std::string& name, const std::string& why, std::size_t points) {
  ModelFit m;
  m.name = name;
  m.failure = why;
  m.rss = m.aic = kNaN;
  m.curve.assign(points, kNaN);
  return m;
}

// Two exponentials started from the one-exponential fit: a fast and a slow part sharing A.
stats::Fit fit_two(const std::vector<double>& x, const std::vector<double>& y,
                   const stats::Fit& one) {
  const double a = one.params[0], tau = one.params[1];
  stats::Fit f = stats::fit_model(kTwoExp, {"amplitude_1", "tau_1", "amplitude_2", "tau_2"}, x, y,
                                  {0.5 * a, 0.3 * tau, 0.5 * a, 3 * tau});
  if (f.params[1] > f.params[3]) { // order so that tau_1 <= tau_2
    std::swap(f.params[0], f.params[2]);
    std::swap(f.params[1], f.params[3]);
    std::swap(f.errors[0], f.errors[2]);
    std::swap(f.errors[1], f.errors[3]);
  }
  return f;
}
} // namespace

std::vector<double> density_autocorrelation(const std::vector<std::vector<double>>& cell_series,
                                            std::size_t max_lag) {
  if (cell_series.empty())
    throw std::invalid_argument("density autocorrelation: no cells");
  const std::size_t T = cell_series.front().size();
  const AutocovarianceEstimator acf(T, max_lag);
  std::vector<double> c(max_lag + 1, 0.0), deviation(T);
  for (const auto& series : cell_series) {
    double mean = 0;
    for (double s : series)
      mean += s / static_cast<double>(T);
    for (std::size_t t = 0; t < T; ++t)
      deviation[t] = series[t] - mean;
    const auto cc = acf(deviation);
    for (std::size_t lag = 0; lag <= max_lag; ++lag)
      c[lag] += cc[lag] / cell_series.size();
  }
  return c;
}

std::vector<ModelFit> fit_models(const std::vector<double>& t, const std::vector<double>& c,
                                 double t_min, double t_max) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 0 && t[i] >= t_min && t[i] <= t_max) {
      x.push_back(t[i]);
      y.push_back(c[i]);
    }
  std::vector<ModelFit> out;
  auto attempt = [&](const std::string& name, const std::function<stats::Fit()>& fit,
                     const Model& model) {
    try {
      out.push_back(finish(name, fit(), model, x, y, t));
    } catch (const std::exception& e) {
      out.push_back(failed(name, e.what(), t.size()));
    }
  };
  stats::Fit one;
  attempt(
      "exponential", [&] { return one = stats::fit_exponential(x, y); }, kOneExp);
  attempt(
      "double_exponential", [&] { return fit_two(x, y, one); }, kTwoExp);
  attempt(
      "logarithmic",
      [&] {
        std::vector<double> lx;
        for (double v : x)
          lx.push_back(std::log(v));
        stats::Fit f = stats::fit_linear(lx, y); // y = a + b' ln t, b = -b'
        f.names = {"a", "b"};
        f.params[1] = -f.params[1];
        return f;
      },
      kLog);
  attempt(
      "power_two_thirds",
      [&] { return stats::fit_model(kTonerTu, {"amplitude"}, x, y, {y.front()}); }, kTonerTu);
  return out;
}

} // namespace rodbead::analyses::density_autocorr
