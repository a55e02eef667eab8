// rb-density-autocorr: the autocorrelation C_sigma(t) of the coarse-grained rod density (paper
// section 3.1.5, Fig. 9) with fits of one and two exponentials, a logarithm and t^(-2/3).
// Definitions in density_autocorr.hpp.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "density_autocorr.hpp"
#include "grid.hpp"
#include "result_writer.hpp"
#include "trajectory.hpp"

namespace {

using namespace rodbead;
using namespace rodbead::analyses;
namespace da = rodbead::analyses::density_autocorr;

const char* kHelp = R"(rb-density-autocorr --in TRAJ.h5 [--in ...] --out RESULT.h5 [options]

C_sigma(t) = <(sigma(r,t0+t) - sigma0(r)) (sigma(r,t0) - sigma0(r))>_{r,t0} of the rod density on
square cells (sigma0 the time average of each cell), averaged over the runs given, and unweighted
least-squares fits of C(t)/C(0) for t in [fit-min, fit-max] frames to A exp(-t/tau),
A1 exp(-t/tau1) + A2 exp(-t/tau2), a - b ln t and A t^(-2/3), each with its residual sum of
squares, R^2 and AIC = n ln(RSS/n) + 2k.

Options:
  --in FILE        trajectory (repeatable; same box, frame spacing and frame count)
  --out FILE       result (HDF5), written atomically
  --cell L_MM      requested cell side in mm (default: 2 rod lengths, as the paper)
  --max-lag K      largest lag in frames (default: half the frames used)
  --fit-min K, --fit-max K   lags fitted, in frames (default 1 and max-lag)
  --first F, --stride S      frames used: F, F+S, ... (default 0 and 1)
  --help, --build-info
Memory: 8 bytes per cell per frame (M^2 T), e.g. 3136 cells x 5000 frames = 125 MB.
)";

struct Options {
  std::vector<std::string> inputs;
  std::string out;
  double cell = 0;
  long max_lag = 0, fit_min = 1, fit_max = 0, first = 0, stride = 1;
};

Options parse(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--in", true},
                                {"--out"},
                                {"--cell"},
                                {"--max-lag"},
                                {"--fit-min"},
                                {"--fit-max"},
                                {"--first"},
                                {"--stride"}});
  Options o;
  o.inputs = cl.all("--in");
  if (o.inputs.empty())
    throw std::invalid_argument("option --in is required (see --help)");
  o.out = cl.text("--out");
  o.cell = cl.number("--cell", 0.0);
  o.max_lag = cl.integer("--max-lag", 0);
  o.fit_min = cl.integer("--fit-min", 1);
  o.fit_max = cl.integer("--fit-max", 0);
  o.first = cl.integer("--first", 0);
  o.stride = cl.integer("--stride", 1);
  if (o.cell < 0 || o.max_lag < 0 || o.fit_min < 1 || o.fit_max < 0 || o.first < 0 || o.stride < 1)
    throw std::invalid_argument("an option is out of range (see --help)");
  return o;
}

struct Run {
  double box = 0, dt = 0, cell = 0;
  std::size_t frames = 0;
  std::vector<double> c;
};

Run measure(const Options& o, const std::string& path, std::size_t max_lag_wanted) {
  const reader::Trajectory traj(path);
  if (traj.rods() == 0)
    throw std::invalid_argument(path + ": no rods");
  const CellGrid grid(traj.box_length(), o.cell > 0 ? o.cell : 2 * traj.rod_geometry().length);
  std::vector<std::size_t> frames;
  for (std::size_t t = o.first; t < traj.frames(); t += o.stride)
    frames.push_back(t);
  const std::size_t max_lag = max_lag_wanted > 0 ? max_lag_wanted : frames.size() / 2;
  if (frames.size() < 3 || max_lag < 1 || max_lag >= frames.size())
    throw std::invalid_argument(path + ": " + std::to_string(frames.size()) +
                                " frames selected, too few for a lag of " +
                                std::to_string(max_lag) + " frames");
  const auto& time = traj.times();
  Run run{traj.box_length(),
          (time[frames.back()] - time[frames.front()]) / (frames.size() - 1),
          grid.side(),
          frames.size(),
          {}};
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (std::abs(time[frames[i]] - time[frames[i - 1]] - run.dt) > 1e-6 * run.dt)
      throw std::invalid_argument(path + ": frames are not evenly spaced in time");
  std::vector<std::vector<double>> cells(grid.cells());
  for (auto& series : cells)
    series.reserve(frames.size());
  for (std::size_t t : frames) {
    const CoarseField f = coarse_grain(grid, traj.read_rods(t, reader::kPosition).position);
    for (std::size_t c = 0; c < grid.cells(); ++c)
      cells[c].push_back(f.density[c]);
  }
  run.c = da::density_autocorrelation(cells, max_lag);
  return run;
}

void run(int argc, const char* const* argv) {
  const Options o = parse(argc, argv);
  std::vector<Run> runs;
  for (const std::string& in : o.inputs) {
    runs.push_back(measure(o, in, runs.empty() ? o.max_lag : runs.front().c.size() - 1));
    const Run &a = runs.front(), &b = runs.back();
    if (b.box != a.box || std::abs(b.dt - a.dt) > 1e-6 * a.dt || b.c.size() != a.c.size())
      throw std::invalid_argument(in + ": box, frame spacing or lag range differs from " +
                                  o.inputs.front());
  }
  const std::size_t K = runs.front().c.size();
  std::vector<double> c(K, 0.0), lag(K), normalised(K);
  for (const Run& r : runs)
    for (std::size_t k = 0; k < K; ++k)
      c[k] += r.c[k] / runs.size();
  if (!(c[0] > 0))
    throw std::invalid_argument("the rod density does not fluctuate: C(0) = 0");
  const double dt = runs.front().dt;
  for (std::size_t k = 0; k < K; ++k) {
    lag[k] = k * dt;
    normalised[k] = c[k] / c[0];
  }
  const long fit_max = o.fit_max > 0 ? o.fit_max : static_cast<long>(K - 1);
  const auto fits = da::fit_models(lag, normalised, o.fit_min * dt, fit_max * dt);

  ResultWriter w(o.out, "density-autocorr", analysis_build_info("density-autocorr"), o.inputs);
  w.parameter("cell_mm", runs.front().cell);
  w.parameter("max_lag", static_cast<std::int64_t>(K - 1));
  w.parameter("fit_min", static_cast<std::int64_t>(o.fit_min));
  w.parameter("fit_max", static_cast<std::int64_t>(fit_max));
  w.parameter("first", static_cast<std::int64_t>(o.first));
  w.parameter("stride", static_cast<std::int64_t>(o.stride));
  w.parameter("frame_spacing", dt);
  w.dataset("/lag", lag, "s");
  w.dataset("/C", c, "mm-4");
  w.dataset("/C_normalised", normalised, "1");
  for (const auto& m : fits) {
    const std::string g = "/fits/" + m.name;
    w.attribute(g, "ok", static_cast<std::int64_t>(m.ok));
    if (!m.ok) {
      w.attribute(g, "failure", m.failure);
      continue;
    }
    for (std::size_t i = 0; i < m.fit.params.size(); ++i) {
      w.attribute(g, m.fit.names[i], m.fit.params[i]);
      w.attribute(g, m.fit.names[i] + "_error", m.fit.errors[i]);
    }
    w.attribute(g, "rss", m.rss);
    w.attribute(g, "r_squared", m.fit.r_squared);
    w.attribute(g, "aic", m.aic);
    w.attribute(g, "points", static_cast<std::int64_t>(m.fit.dof + m.fit.params.size()));
    w.dataset(g + "/curve", m.curve, "1");
  }
  w.commit();
}

} // namespace

int main(int argc, char** argv) {
  return rodbead::analyses::analysis_main(argc, argv, "density-autocorr", kHelp, run);
}
