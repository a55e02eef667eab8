// C(t), its exponential fit and tau versus eps (definitions in orientation_autocorr.hpp), and the
// rb-orientation-autocorr command.
#include "orientation_autocorr.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "result_writer.hpp"
#include "stats.hpp"
#include "trajectory.hpp"

namespace rodbead::analyses::orientation_autocorr {

const char* const kHelp =
    R"(rb-orientation-autocorr: single-rod C(t) = <n(t0+t).n(t0)>, tau, tau(eps)

usage: rb-orientation-autocorr --in TRAJ.h5 [--in ...] --out RESULT.h5 [options]

  --in FILE        trajectory (docs/h5md.md); several give tau versus eps (scene key noise.eps)
  --out FILE       result (HDF5), written atomically
  --max-lag S      largest lag in seconds (default: a fifth of a block)
  --fit-lag S      fit A exp(-t/tau) on lags <= S (default: --max-lag)
  --blocks B       blocks of frames for the error of tau (default 5)
  --transient S    seconds discarded from the start of each run (default 0)
  --help, --build-info

Frames must be equally spaced in time. Result: /runs/<k>/{lag, C, block_tau} with attributes
input, eps, tau, tau_error, amplitude, reduced_chi2; with two or more runs /tau_vs_eps/{eps, tau,
tau_error} and the power-law fit tau = A eps^b (attributes exponent, exponent_error, prefactor,
chi2, dof, p_value).
)";

std::string build_info() {
  return analysis_build_info("orientation-autocorr");
}

std::vector<double> autocorrelation(const Headings& headings, std::size_t begin, std::size_t end,
                                    std::size_t max_lag) {
  if (end <= begin + max_lag)
    throw std::invalid_argument(std::to_string(end - begin) + " frames are too few for a lag of " +
                                std::to_string(max_lag) + " frames");
  std::vector<double> c(max_lag + 1, 0.0);
  for (std::size_t k = 0; k <= max_lag; ++k) {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t t0 = begin; t0 + k < end; ++t0) {
      const auto& a = headings[t0];
      const auto& b = headings[t0 + k];
      for (std::size_t i = 0; i < a.size(); ++i)
        sum += a[i][0] * b[i][0] + a[i][1] * b[i][1];
      count += a.size();
    }
    c[k] = sum / static_cast<double>(count);
  }
  return c;
}

Relaxation relaxation(const Headings& headings, double dt, std::size_t max_lag, std::size_t fit_lag,
                      std::size_t blocks) {
  if (blocks < 2)
    throw std::invalid_argument("need at least 2 blocks");
  if (fit_lag < 2 || fit_lag > max_lag)
    throw std::invalid_argument("the fit needs 2 <= fit lag <= max lag (in frames)");
  const std::size_t length = headings.size() / blocks;
  Relaxation out;
  out.correlation.assign(max_lag + 1, 0.0);
  std::vector<double> fit_t;
  for (std::size_t k = 0; k <= max_lag; ++k)
    out.lag.push_back(k * dt);
  for (std::size_t k = 0; k <= fit_lag; ++k)
    fit_t.push_back(k * dt);
  for (std::size_t b = 0; b < blocks; ++b) {
    const auto c = autocorrelation(headings, b * length, (b + 1) * length, max_lag);
    for (std::size_t k = 0; k <= max_lag; ++k)
      out.correlation[k] += c[k] / blocks;
    const std::vector<double> fit_c(c.begin(), c.begin() + fit_lag + 1);
    out.block_tau.push_back(stats::fit_exponential(fit_t, fit_c).params[1]);
  }
  const std::vector<double> fit_c(out.correlation.begin(), out.correlation.begin() + fit_lag + 1);
  const auto fit = stats::fit_exponential(fit_t, fit_c);
  out.amplitude = fit.params[0];
  out.tau = fit.params[1];
  out.reduced_chi2 = fit.reduced_chi2;
  out.tau_error = stats::standard_deviation(out.block_tau) / std::sqrt(double(blocks));
  return out;
}

namespace {

struct Run {
  std::string input;
  double eps = std::numeric_limits<double>::quiet_NaN();
  Relaxation relaxation;
};

double frame_spacing(const reader::Trajectory& t, std::size_t first) {
  const auto& times = t.times();
  if (times.size() < first + 2)
    throw reader::Error(t.path() + ": fewer than 2 frames to analyse");
  const double dt = (times.back() - times[first]) / static_cast<double>(times.size() - 1 - first);
  for (std::size_t f = first + 1; f < times.size(); ++f)
    if (std::abs(times[f] - times[f - 1] - dt) > 1e-6 * dt)
      throw reader::Error(t.path() + ": frames are not equally spaced in time (frame " +
                          std::to_string(f) + ")");
  return dt;
}

double scene_eps(const reader::Trajectory& t) {
  const auto& scene = t.scene();
  if (scene.contains("noise") && scene["noise"].contains("eps") &&
      scene["noise"]["eps"].is_number())
    return scene["noise"]["eps"].get<double>();
  return std::numeric_limits<double>::quiet_NaN();
}

Run analyse(const std::string& path, const reader::CommandLine& cl) {
  const reader::Trajectory t(path);
  if (t.rods() == 0)
    throw reader::Error(path + ": no rods (/particles/rods)");
  const std::size_t first = reader::first_frame_after(t.times(), cl.number("--transient", 0));
  const double dt = frame_spacing(t, first);
  const auto blocks = static_cast<std::size_t>(cl.integer("--blocks", 5));
  if (blocks < 2)
    throw std::invalid_argument("--blocks must be at least 2");
  const std::size_t block_frames = (t.frames() - first) / blocks;
  const auto frames_of = [&](const std::string& option, std::size_t fallback) {
    if (!cl.has(option))
      return fallback;
    return static_cast<std::size_t>(std::llround(cl.number(option, 0) / dt));
  };
  const std::size_t max_lag = frames_of("--max-lag", block_frames / 5);
  const std::size_t fit_lag = frames_of("--fit-lag", max_lag);
  if (max_lag + 1 >= block_frames || max_lag < 2)
    throw reader::Error(path +
                        ": too few frames for the requested lag: " + std::to_string(block_frames) +
                        " frames per block (" + std::to_string(blocks) + " blocks of " +
                        std::to_string(t.frames() - first) + " frames) for a lag of " +
                        std::to_string(max_lag) + " frames of " + std::to_string(dt) + " s");
  Headings headings;
  for (std::size_t f = first; f < t.frames(); ++f) {
    std::vector<reader::Vec2> frame;
    for (const auto& axis : t.read_rods(f, reader::kOrientation).orientation)
      frame.push_back(reader::in_plane_direction(axis));
    headings.push_back(std::move(frame));
  }
  try {
    return {path, scene_eps(t), relaxation(headings, dt, max_lag, fit_lag, blocks)};
  } catch (const std::exception& e) {
    throw reader::Error(path + ": " + e.what());
  }
}

void write_runs(ResultWriter& out, const std::vector<Run>& runs) {
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k].relaxation;
    const std::string group = "/runs/" + std::to_string(k);
    out.dataset(group + "/lag", r.lag, "s");
    out.dataset(group + "/C", r.correlation, "1");
    out.dataset(group + "/block_tau", r.block_tau, "s");
    out.attribute(group, "input", runs[k].input);
    out.attribute(group, "eps", runs[k].eps);
    out.attribute(group, "tau", r.tau);
    out.attribute(group, "tau_error", r.tau_error);
    out.attribute(group, "amplitude", r.amplitude);
    out.attribute(group, "reduced_chi2", r.reduced_chi2);
  }
}

void write_tau_versus_eps(ResultWriter& out, const std::vector<Run>& runs) {
  std::vector<double> eps, tau, error;
  for (const auto& run : runs) {
    if (!(run.eps > 0))
      throw reader::Error(run.input + ": scene key noise.eps missing or not positive (needed for "
                                      "tau versus eps)");
    eps.push_back(run.eps);
    tau.push_back(run.relaxation.tau);
    error.push_back(run.relaxation.tau_error);
  }
  const auto fit = stats::fit_power_law(eps, tau, error);
  out.dataset("/tau_vs_eps/eps", eps, "as in the scene");
  out.dataset("/tau_vs_eps/tau", tau, "s");
  out.dataset("/tau_vs_eps/tau_error", error, "s");
  out.attribute("/tau_vs_eps", "prefactor", fit.params[0]);
  out.attribute("/tau_vs_eps", "exponent", fit.params[1]);
  out.attribute("/tau_vs_eps", "exponent_error", fit.errors[1]);
  out.attribute("/tau_vs_eps", "chi2", fit.chi2);
  out.attribute("/tau_vs_eps", "dof", static_cast<std::int64_t>(fit.dof));
  out.attribute("/tau_vs_eps", "p_value", fit.p_value);
}

} // namespace

void run_command(int argc, const char* const* argv) {
  const reader::CommandLine cl(
      argc, argv,
      {{"--in", true}, {"--out"}, {"--max-lag"}, {"--fit-lag"}, {"--blocks"}, {"--transient"}});
  const auto& inputs = cl.all("--in");
  if (inputs.empty())
    throw std::invalid_argument("at least one --in is required (see --help)");
  const std::string out_path = cl.text("--out");
  std::vector<Run> runs;
  for (const auto& path : inputs)
    runs.push_back(analyse(path, cl));
  ResultWriter out(out_path, "orientation-autocorr", build_info(), inputs);
  out.parameter("blocks", static_cast<std::int64_t>(cl.integer("--blocks", 5)));
  out.parameter("max_lag", cl.text("--max-lag", "a fifth of a block"));
  out.parameter("fit_lag", cl.text("--fit-lag", "max lag"));
  out.parameter("transient_s", cl.number("--transient", 0));
  write_runs(out, runs);
  if (runs.size() >= 2)
    write_tau_versus_eps(out, runs);
  out.commit();
}

} // namespace rodbead::analyses::orientation_autocorr
