// Long validation of the single rod (docs/ACCURACY.md, "Single rod"): the propulsion towards the
// narrow end, at many standard errors over independent starts, and the rotational diffusion of
// its heading driven by the plate noise, C(t) = <n(t).n(0)> = exp(-t / tau) with tau ~ eps^-2
// (Soni et al., Fig. 1d). Labelled `long` (make test-long); about 1.5 min of one core at
// dt = 5 us on the 2-core development machine.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using rodbead::testing::model_with;

namespace {

struct Start {
  double speed = 0;          // mm/s, time mean of v_xy . n_xy / |n_xy| after the transient
  std::vector<double> theta; // unwrapped in-plane heading every `sample` s after the transient
};

// One rod in an 18 mm periodic box (L = 4), the paper's plates and materials, random heading;
// dt = 5 us, where a lone rod's speed is converged (docs/ACCURACY.md (ii)), with first_order late
// impacts, the scheme the values below were measured with (the default until 2026-12-24; the
// default time_of_impact's lone rod: docs/ACCURACY.md (iv m)).
Start run_start(double eps, std::uint64_t seed, double transient, double seconds, double sample) {
  const Model m = model_with({{"rods", {{"count", 1}}},
                              {"box", {{"L", 4}}},
                              {"seed", seed},
                              {"noise", {{"eps", eps}}},
                              {"solver", {{"late_impacts", "first_order"}}},
                              {"time", {{"dt", 5e-6}}}});
  Simulator sim(m);
  const auto steps = [&](double t) { return std::int64_t(std::llround(t / m.dt)); };
  for (std::int64_t i = 0, n = steps(transient); i < n; ++i)
    sim.step();
  const std::int64_t total = steps(seconds), every = steps(sample);
  Start out;
  double last = std::atan2(sim.state().rods.axis[0].y(), sim.state().rods.axis[0].x()), theta = 0;
  double along = 0;
  for (std::int64_t i = 1; i <= total; ++i) {
    sim.step();
    const Vec3& v = sim.state().rods.velocity[0];
    const Vec3& a = sim.state().rods.axis[0];
    along += (v.x() * a.x() + v.y() * a.y()) / std::hypot(a.x(), a.y());
    if (i % every == 0) {
      const double h = std::atan2(a.y(), a.x());
      theta += std::remainder(h - last, 2 * std::numbers::pi);
      last = h;
      out.theta.push_back(theta);
    }
  }
  sim.check_health();
  out.speed = along / double(total);
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x / double(v.size());
  return s;
}

double standard_error(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v)
    s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1) / double(v.size()));
}

// C at lags k * stride samples (k = 0..count), averaged over origins and over the starts except
// `skip` (jackknife).
std::vector<double> pooled_c(const std::vector<std::vector<double>>& c, std::size_t skip) {
  std::vector<double> out(c.front().size(), 0);
  const double w = 1.0 / double(skip < c.size() ? c.size() - 1 : c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    if (i != skip)
      for (std::size_t k = 0; k < out.size(); ++k)
        out[k] += w * c[i][k];
  return out;
}

// ln C = -t / tau through the origin over the lags where C >= 0.3 (up to the last lag given).
double fit_tau(const std::vector<double>& c, double lag_step) {
  double stl = 0, stt = 0;
  for (std::size_t k = 1; k < c.size() && c[k] >= 0.3; ++k) {
    const double t = double(k) * lag_step;
    stl += t * std::log(c[k]), stt += t * t;
  }
  return -stt / stl;
}

struct Tau {
  double tau, error;
};

// tau and its jackknife error over `starts` starts of `seconds` each.
Tau measure_tau(double eps, int starts, double seconds) {
  const double sample = 1e-3, max_lag = seconds / 4;
  const std::size_t lags = 100;
  const std::size_t stride = std::size_t(std::llround(max_lag / sample)) / lags;
  std::vector<std::vector<double>> c;
  for (int s = 1; s <= starts; ++s) {
    const Start run = run_start(eps, std::uint64_t(s), 0.2, seconds, sample);
    std::vector<double> ck(lags + 1, 0);
    for (std::size_t k = 0; k <= lags; ++k) {
      const std::size_t lag = k * stride, n = run.theta.size() - lag;
      for (std::size_t i = 0; i < n; ++i)
        ck[k] += std::cos(run.theta[i + lag] - run.theta[i]) / double(n);
    }
    c.push_back(ck);
  }
  const double lag_step = double(stride) * sample;
  const double tau = fit_tau(pooled_c(c, c.size()), lag_step);
  std::vector<double> jack;
  for (std::size_t i = 0; i < c.size(); ++i)
    jack.push_back(fit_tau(pooled_c(c, i), lag_step));
  const double jm = mean(jack);
  double var = 0;
  for (double x : jack)
    var += (x - jm) * (x - jm);
  return {tau, std::sqrt(var * double(c.size() - 1) / double(c.size()))};
}

} // namespace

TEST(LongSingleRod, MovesHeadFirstAtManyStandardErrors) {
  // Sixteen independent starts (random heading, at rest), 3 s each after a 0.2 s transient, the
  // paper's eps = 0.015. Measured (dt = 5 us): every start head first at 12.42 mm/s, the standard
  // error over starts 2e-5 mm/s (the head-first state is a limit cycle the noise barely moves).
  std::vector<double> speeds;
  int head_first = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    speeds.push_back(run_start(0.015, seed, 0.2, 3.0, 1e-3).speed);
    head_first += speeds.back() > 0;
  }
  const double m = mean(speeds), se = standard_error(speeds);
  std::printf("single rod, 16 starts x 3 s: mean speed along the axis %.4f +- %.1e mm/s, "
              "%d of 16 head first\n",
              m, se, head_first);
  EXPECT_GT(m, 5 * se); // head first at five standard errors
  EXPECT_GT(m, 1.0);    // a real speed (mm/s), not a creep
  EXPECT_GE(head_first, 12);
}

TEST(LongSingleRod, HeadingDecorrelatesAsEpsToTheMinusTwo) {
  // The kick omega_z = +-eps v_rel at each rod-plate impact makes the heading a random walk:
  // tau = 1/D_r with D_r ~ eps^2 (rate of kicks) <(v_rel t_spin)^2>, so tau ~ eps^-2. Eight starts
  // of 30 s per eps; C(t) fitted over lags up to 7.5 s where C >= 0.3; errors by jackknife.
  // Measured (dt = 5 us): tau = 121 +- 31, 41 +- 8, 8.9 +- 1.7, 1.88 +- 0.17 s; b = -2.10 +- 0.11
  // (docs/ACCURACY.md, 12 starts x 40 s and six eps from 0.015: b = -1.97 +- 0.05).
  const std::vector<double> eps = {0.05, 0.1, 0.2, 0.4};
  std::vector<Tau> taus;
  for (double e : eps) {
    taus.push_back(measure_tau(e, 8, 30.0));
    std::printf("eps %.3f /mm: tau = %.3g +- %.2g s\n", e, taus.back().tau, taus.back().error);
  }
  // Decreasing with eps (each doubling should divide tau by about 4; the errors are 10-25%).
  for (std::size_t i = 0; i + 1 < taus.size(); ++i)
    EXPECT_GT(taus[i].tau, taus[i + 1].tau) << "eps " << eps[i] << " -> " << eps[i + 1];
  // Weighted least squares of ln tau = a + b ln eps, sigma(ln tau) = error / tau.
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < eps.size(); ++i) {
    const double x = std::log(eps[i]), y = std::log(taus[i].tau), s = taus[i].error / taus[i].tau;
    const double w = 1 / (s * s);
    sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
  }
  const double det = sw * sxx - sx * sx, b = (sw * sxy - sx * sy) / det;
  double chi2 = 0;
  const double a = (sy - b * sx) / sw;
  for (std::size_t i = 0; i < eps.size(); ++i) {
    const double r =
        (std::log(taus[i].tau) - a - b * std::log(eps[i])) * taus[i].tau / taus[i].error;
    chi2 += r * r;
  }
  // Error of b, scaled up by the reduced chi^2 when the points scatter more than their errors.
  const double sigma_b = std::sqrt(sw / det * std::max(1.0, chi2 / double(eps.size() - 2)));
  std::printf("tau ~ eps^b: b = %.3f +- %.3f (chi2 %.2f for %zu points)\n", b, sigma_b, chi2,
              eps.size());
  EXPECT_LT(sigma_b, 0.3);
  EXPECT_NEAR(b, -2.0, std::max(3 * sigma_b, 0.2));
}
