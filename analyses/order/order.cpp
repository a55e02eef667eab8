// The polar order parameter and its steady state (definitions in order.hpp), and the rb-order
// command that applies them to a set of runs.
#include "order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "geometry.hpp"
#include "result_writer.hpp"

namespace rodbead::analyses::order {

const char* const kHelp = R"(rb-order: polar order parameter P(t) = |<n_i>| of the rods

usage: rb-order --in TRAJ.h5 [--in TRAJ2.h5 ...] --out RESULT.h5 [options]

  --in FILE        trajectory (docs/h5md.md); repeat for P versus Phi_b over several runs
  --out FILE       result (HDF5), written atomically
  --transient S    seconds discarded from the start of each run (default: half of each run)
  --blocks B       blocks for the error of the steady-state mean (default 10)
  --help, --build-info

Result: /runs/<k>/{time, polar_order, polar_vector} per input k (attributes input, phi_r, phi_b,
P_mean, P_error, transient_s, first_frame, block_length), and /order_vs_phi_b/{phi_b, phi_r,
P_mean, P_error, run} with the runs sorted by Phi_b.
)";

std::string build_info() {
  return analysis_build_info("order");
}

double PolarVector::magnitude() const {
  return std::hypot(x, y);
}

PolarVector mean_heading(std::span<const reader::Vec3> orientations) {
  PolarVector sum;
  if (orientations.empty())
    return sum;
  for (const auto& axis : orientations) {
    const auto n = reader::in_plane_direction(axis);
    sum.x += n[0];
    sum.y += n[1];
  }
  const double count = static_cast<double>(orientations.size());
  return {sum.x / count, sum.y / count};
}

OrderSeries order_series(const reader::Trajectory& trajectory) {
  if (trajectory.rods() == 0)
    throw reader::Error(trajectory.path() + ": no rods (/particles/rods)");
  OrderSeries series;
  series.time = trajectory.times();
  for (std::size_t f = 0; f < trajectory.frames(); ++f)
    series.polar.push_back(mean_heading(trajectory.read_rods(f, reader::kOrientation).orientation));
  return series;
}

SteadyState steady_state(const OrderSeries& series, double transient, std::size_t blocks) {
  SteadyState out;
  out.transient = transient;
  out.first_frame = reader::first_frame_after(series.time, transient);
  std::vector<double> order;
  for (std::size_t f = out.first_frame; f < series.polar.size(); ++f)
    order.push_back(series.polar[f].magnitude());
  if (order.size() < blocks)
    throw std::invalid_argument(std::to_string(order.size()) + " frames after a transient of " +
                                std::to_string(transient) + " s, fewer than the " +
                                std::to_string(blocks) + " blocks asked for");
  out.order = stats::block_average(order, blocks);
  return out;
}

namespace {

struct RunResult {
  std::string input;
  double phi_r = 0, phi_b = 0;
  OrderSeries series;
  SteadyState steady;
};

RunResult analyse(const std::string& path, const reader::CommandLine& cl, std::size_t blocks) {
  const reader::Trajectory trajectory(path);
  RunResult run{path,
                trajectory.rod_area_fraction(),
                trajectory.bead_area_fraction(),
                order_series(trajectory),
                {}};
  const auto& t = run.series.time;
  const double transient = cl.number("--transient", t.empty() ? 0 : (t.back() - t.front()) / 2);
  try {
    run.steady = steady_state(run.series, transient, blocks);
  } catch (const std::invalid_argument& e) {
    throw reader::Error(path + ": " + e.what());
  }
  return run;
}

void write_run(ResultWriter& out, const RunResult& run, std::size_t k) {
  const std::string group = "/runs/" + std::to_string(k);
  std::vector<double> order, vector;
  for (const auto& p : run.series.polar) {
    order.push_back(p.magnitude());
    vector.insert(vector.end(), {p.x, p.y});
  }
  out.dataset(group + "/time", run.series.time, "s");
  out.dataset(group + "/polar_order", order, "1");
  out.dataset(group + "/polar_vector", vector, "1", {order.size(), 2});
  out.attribute(group, "input", run.input);
  out.attribute(group, "phi_r", run.phi_r);
  out.attribute(group, "phi_b", run.phi_b);
  out.attribute(group, "P_mean", run.steady.order.mean);
  out.attribute(group, "P_error", run.steady.order.error);
  out.attribute(group, "transient_s", run.steady.transient);
  out.attribute(group, "first_frame", static_cast<std::int64_t>(run.steady.first_frame));
  out.attribute(group, "block_length", static_cast<std::int64_t>(run.steady.order.block_length));
}

void write_versus_phi_b(ResultWriter& out, const std::vector<RunResult>& runs) {
  std::vector<std::size_t> order(runs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return runs[a].phi_b < runs[b].phi_b; });
  std::vector<double> phi_b, phi_r, mean, error;
  std::vector<std::int64_t> index;
  for (std::size_t k : order) {
    phi_b.push_back(runs[k].phi_b);
    phi_r.push_back(runs[k].phi_r);
    mean.push_back(runs[k].steady.order.mean);
    error.push_back(runs[k].steady.order.error);
    index.push_back(static_cast<std::int64_t>(k));
  }
  out.dataset("/order_vs_phi_b/phi_b", phi_b, "1");
  out.dataset("/order_vs_phi_b/phi_r", phi_r, "1");
  out.dataset("/order_vs_phi_b/P_mean", mean, "1");
  out.dataset("/order_vs_phi_b/P_error", error, "1");
  out.dataset("/order_vs_phi_b/run", index);
}

} // namespace

void run_command(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--in", true}, {"--out"}, {"--transient"}, {"--blocks"}});
  const auto& inputs = cl.all("--in");
  if (inputs.empty())
    throw std::invalid_argument("at least one --in is required (see --help)");
  const std::string out_path = cl.text("--out");
  const long blocks = cl.integer("--blocks", 10);
  if (blocks < 2)
    throw std::invalid_argument("--blocks must be at least 2");
  if (cl.has("--transient") && cl.number("--transient", 0) < 0)
    throw std::invalid_argument("--transient must be >= 0");
  std::vector<RunResult> runs;
  for (const auto& path : inputs)
    runs.push_back(analyse(path, cl, blocks));
  ResultWriter out(out_path, "order", build_info(), inputs);
  out.parameter("blocks", static_cast<std::int64_t>(blocks));
  out.parameter("transient", cl.text("--transient", "half of each run"));
  for (std::size_t k = 0; k < runs.size(); ++k)
    write_run(out, runs[k], k);
  write_versus_phi_b(out, runs);
  out.commit();
}

} // namespace rodbead::analyses::order
