// Number fluctuations in centred sub-boxes (definitions in number_fluctuations.hpp) and the
// rb-number-fluctuations command.
#include "number_fluctuations.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "result_writer.hpp"
#include "stats.hpp"
#include "trajectory.hpp"

namespace rodbead::analyses::number_fluctuations {

const char* const kHelp = R"(rb-number-fluctuations: Delta N versus <N> in centred sub-boxes

usage: rb-number-fluctuations --in TRAJ.h5 [--in ...] --out RESULT.h5 [options]

  --in FILE        trajectory (docs/h5md.md); several are pooled as independent realisations
                   (same box size required)
  --out FILE       result (HDF5), written atomically
  --species S      rods (default) or beads
  --sizes K        number of sub-box sides, geometric from --min-side to --max-side (default 12)
  --min-side MM    smallest side (default: 2 rod lengths; L/32 with no rods)
  --max-side MM    largest side (default: L/2)
  --transient S    seconds discarded from the start of each run (default: half of each run)
  --stride K       use every K-th frame after the transient (default 1); frames are taken as
                   independent, so choose K beyond the density correlation time
  --help, --build-info

Result: /side, /mean_N, /delta_N, /delta_N_error, /delta_N_over_sqrt_mean_N and the fit
Delta N = A <N>^a on sub-boxes with <N> >= 1 (root attributes exponent, exponent_error, prefactor,
chi2, dof, p_value, frames).
)";

std::string build_info() {
  return analysis_build_info("number-fluctuations");
}

std::vector<double> subbox_sides(double min_side, double max_side, std::size_t count) {
  if (count < 2 || !(min_side > 0) || !(max_side > min_side))
    throw std::invalid_argument("sub-box sides: need 0 < min side < max side and 2 or more sizes");
  std::vector<double> sides(count);
  for (std::size_t k = 0; k < count; ++k)
    sides[k] = min_side * std::pow(max_side / min_side, double(k) / double(count - 1));
  return sides;
}

std::vector<double> count_in_subboxes(std::span<const reader::Vec3> positions, double box_length,
                                      std::span<const double> sides) {
  // Each particle joins every sub-box whose half side exceeds its Chebyshev distance d from the
  // centre: histogram by the smallest such sub-box, then a cumulative sum.
  std::vector<double> counts(sides.size(), 0.0);
  const double centre = box_length / 2;
  for (const auto& p : positions) {
    const double d = std::max(std::abs(reader::wrap(p[0], box_length) - centre),
                              std::abs(reader::wrap(p[1], box_length) - centre));
    const auto it = std::upper_bound(sides.begin(), sides.end(), 2 * d);
    if (it != sides.end())
      counts[it - sides.begin()] += 1;
  }
  for (std::size_t k = 1; k < counts.size(); ++k)
    counts[k] += counts[k - 1];
  return counts;
}

void Fluctuations::add(const std::vector<double>& counts) {
  for (std::size_t k = 0; k < counts.size(); ++k) {
    sum_[k] += counts[k];
    sum_sq_[k] += counts[k] * counts[k];
  }
  ++frames_;
}

std::vector<double> Fluctuations::mean() const {
  std::vector<double> m(sum_.size());
  for (std::size_t k = 0; k < m.size(); ++k)
    m[k] = sum_[k] / double(frames_);
  return m;
}

std::vector<double> Fluctuations::delta() const {
  std::vector<double> d(sum_.size());
  const double m = double(frames_);
  for (std::size_t k = 0; k < d.size(); ++k)
    d[k] = std::sqrt(std::max(0.0, (sum_sq_[k] - sum_[k] * sum_[k] / m) / (m - 1)));
  return d;
}

std::vector<double> Fluctuations::delta_error() const {
  auto e = delta();
  for (auto& v : e)
    v /= std::sqrt(2.0 * (double(frames_) - 1));
  return e;
}

namespace {

void write_fit(ResultWriter& out, const Fluctuations& f) {
  const auto mean = f.mean(), delta = f.delta(), error = f.delta_error();
  std::vector<double> x, y, s;
  for (std::size_t k = 0; k < mean.size(); ++k)
    if (mean[k] >= 1 && delta[k] > 0) {
      x.push_back(mean[k]);
      y.push_back(delta[k]);
      s.push_back(error[k]);
    }
  if (x.size() < 3)
    throw std::invalid_argument("fewer than 3 sub-boxes with <N> >= 1 and Delta N > 0 to fit");
  const auto fit = stats::fit_power_law(x, y, s);
  out.parameter("prefactor", fit.params[0]);
  out.parameter("exponent", fit.params[1]);
  out.parameter("exponent_error", fit.errors[1]);
  out.parameter("chi2", fit.chi2);
  out.parameter("dof", static_cast<std::int64_t>(fit.dof));
  out.parameter("p_value", fit.p_value);
}

} // namespace

void run_command(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--in", true},
                                {"--out"},
                                {"--species"},
                                {"--sizes"},
                                {"--min-side"},
                                {"--max-side"},
                                {"--transient"},
                                {"--stride"}});
  const auto& inputs = cl.all("--in");
  if (inputs.empty())
    throw std::invalid_argument("at least one --in is required (see --help)");
  const std::string out_path = cl.text("--out");
  const std::string species = cl.text("--species", "rods");
  if (species != "rods" && species != "beads")
    throw std::invalid_argument("--species must be rods or beads");
  const long stride = cl.integer("--stride", 1);
  if (stride < 1)
    throw std::invalid_argument("--stride must be >= 1");
  std::vector<std::unique_ptr<reader::Trajectory>> runs;
  for (const auto& path : inputs)
    runs.push_back(std::make_unique<reader::Trajectory>(path));
  const double L = runs.front()->box_length();
  const double default_min =
      runs.front()->rods() > 0 ? 2 * runs.front()->rod_geometry().length : L / 32;
  const auto sides = subbox_sides(cl.number("--min-side", default_min),
                                  cl.number("--max-side", L / 2), cl.integer("--sizes", 12));
  if (sides.back() > L)
    throw std::invalid_argument("--max-side exceeds the box side");
  Fluctuations fluctuations(sides.size());
  for (const auto& t : runs) {
    if (t->box_length() != L)
      throw reader::Error(t->path() + ": box side differs from that of " + inputs.front());
    if ((species == "rods" ? t->rods() : t->beads()) == 0)
      throw reader::Error(t->path() + ": no " + species + " (/particles/" + species + ")");
    const auto& times = t->times();
    const double transient = cl.number("--transient", (times.back() - times.front()) / 2);
    for (std::size_t f = reader::first_frame_after(times, transient); f < t->frames();
         f += stride) {
      const auto frame = species == "rods" ? t->read_rods(f, reader::kPosition)
                                           : t->read_beads(f, reader::kPosition);
      fluctuations.add(count_in_subboxes(frame.position, L, sides));
    }
  }
  if (fluctuations.frames() < 3)
    throw reader::Error(inputs.front() +
                        ": fewer than 3 frames after the transient (over all --in)");
  ResultWriter out(out_path, "number-fluctuations", build_info(), inputs);
  out.parameter("species", species);
  out.parameter("stride", static_cast<std::int64_t>(stride));
  out.parameter("transient", cl.text("--transient", "half of each run"));
  out.parameter("frames", static_cast<std::int64_t>(fluctuations.frames()));
  const auto mean = fluctuations.mean(), delta = fluctuations.delta();
  std::vector<double> scaled(mean.size());
  for (std::size_t k = 0; k < mean.size(); ++k)
    scaled[k] = delta[k] / std::sqrt(mean[k]);
  out.dataset("/side", sides, "mm");
  out.dataset("/mean_N", mean, "1");
  out.dataset("/delta_N", delta, "1");
  out.dataset("/delta_N_error", fluctuations.delta_error(), "1");
  out.dataset("/delta_N_over_sqrt_mean_N", scaled, "1");
  write_fit(out, fluctuations);
  out.commit();
}

} // namespace rodbead::analyses::number_fluctuations
