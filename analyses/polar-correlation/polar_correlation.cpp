// G(r) by cell list (definitions in polar_correlation.hpp) and the rb-polar-correlation command.
#include "polar_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "result_writer.hpp"
#include "stats.hpp"
#include "trajectory.hpp"

namespace rodbead::analyses::polar_correlation {

const char* const kHelp = R"(rb-polar-correlation: G(r) = <n_i . n_j> over rod pairs at distance r

usage: rb-polar-correlation --in TRAJ.h5 [--in ...] --out RESULT.h5 [options]

  --in FILE        trajectory (docs/h5md.md); several give one G(r) each
  --out FILE       result (HDF5), written atomically
  --r-max MM       largest distance (default: the smaller of L/2 and 20 rod lengths; <= L/2)
  --dr MM          bin width (default: a quarter rod length)
  --transient S    seconds discarded from the start of each run (default: half of each run)
  --stride K       use every K-th frame after the transient (default 1)
  --blocks B       blocks of frames for the error of G(r) (default 5)
  --help, --build-info

Pairs are at their minimum-image distance in the box periodic in x and y, found by cell lists.
Result: /runs/<k>/{r, G, G_error, pairs_per_frame} with attributes input, phi_r, phi_b, frames,
first_frame, transient_s, r_max_mm, dr_mm.
)";

std::string build_info() {
  return analysis_build_info("polar-correlation");
}

void PairSums::add(const PairSums& other) {
  for (std::size_t k = 0; k < dot.size(); ++k) {
    dot[k] += other.dot[k];
    pairs[k] += other.pairs[k];
  }
}

std::vector<double> PairSums::correlation() const {
  std::vector<double> g(dot.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < dot.size(); ++k)
    if (pairs[k] > 0)
      g[k] = dot[k] / pairs[k];
  return g;
}

namespace {

// Particles sorted by cell (counting sort): cell c holds order[start[c] .. start[c+1]).
struct CellList {
  int per_side = 1;
  std::vector<std::size_t> start, order;
};

CellList build_cells(std::span<const reader::Vec3> positions, double box_length, double r_max) {
  CellList cells;
  cells.per_side = std::max(1, static_cast<int>(std::floor(box_length / r_max)));
  const int m = cells.per_side;
  std::vector<std::size_t> cell_of(positions.size());
  cells.start.assign(static_cast<std::size_t>(m) * m + 1, 0);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const auto index = [&](double u) {
      return std::min(m - 1, static_cast<int>(reader::wrap(u, box_length) / box_length * m));
    };
    cell_of[i] = static_cast<std::size_t>(index(positions[i][1])) * m + index(positions[i][0]);
    ++cells.start[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < cells.start.size(); ++c)
    cells.start[c] += cells.start[c - 1];
  cells.order.resize(positions.size());
  std::vector<std::size_t> fill(cells.start.begin(), cells.start.end() - 1);
  for (std::size_t i = 0; i < positions.size(); ++i)
    cells.order[fill[cell_of[i]]++] = i;
  return cells;
}

// The distinct cells of the periodic 3 x 3 neighbourhood of cell (ix, iy), itself included.
std::vector<std::size_t> neighbourhood(int ix, int iy, int m) {
  std::vector<std::size_t> out;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      out.push_back(static_cast<std::size_t>((iy + dy + m) % m) * m + (ix + dx + m) % m);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

} // namespace

void accumulate_pairs(std::span<const reader::Vec3> positions,
                      std::span<const reader::Vec2> headings, double box_length, double dr,
                      PairSums& sums) {
  const double r_max = dr * static_cast<double>(sums.dot.size());
  if (!(dr > 0) || sums.dot.empty() || r_max > box_length / 2 * (1 + 1e-12))
    throw std::invalid_argument("polar correlation: need 0 < r_max <= L/2");
  if (positions.size() != headings.size())
    throw std::invalid_argument("polar correlation: one heading per position");
  const CellList cells = build_cells(positions, box_length, r_max);
  const int m = cells.per_side;
  const auto pair = [&](std::size_t i, std::size_t j) {
    const double dx = reader::minimum_image(positions[j][0] - positions[i][0], box_length);
    const double dy = reader::minimum_image(positions[j][1] - positions[i][1], box_length);
    const double r = std::sqrt(dx * dx + dy * dy);
    if (r >= r_max)
      return;
    const auto bin = static_cast<std::size_t>(r / dr);
    if (bin >= sums.dot.size())
      return;
    sums.dot[bin] += headings[i][0] * headings[j][0] + headings[i][1] * headings[j][1];
    sums.pairs[bin] += 1;
  };
  for (int iy = 0; iy < m; ++iy)
    for (int ix = 0; ix < m; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * m + ix;
      for (std::size_t n : neighbourhood(ix, iy, m)) {
        if (n < c)
          continue; // each unordered pair of cells once
        for (std::size_t a = cells.start[c]; a < cells.start[c + 1]; ++a)
          for (std::size_t b = (n == c ? a + 1 : cells.start[n]); b < cells.start[n + 1]; ++b)
            pair(cells.order[a], cells.order[b]);
      }
    }
}

namespace {

struct Options {
  double r_max = 0, dr = 0, transient = 0;
  long stride = 1, blocks = 5;
};

void write_run(ResultWriter& out, std::size_t k, const reader::Trajectory& t, const Options& o,
               std::size_t first, std::size_t frames) {
  const auto bins = static_cast<std::size_t>(std::llround(o.r_max / o.dr));
  std::vector<PairSums> blocks(o.blocks, PairSums(bins));
  for (std::size_t used = 0; used < frames; ++used) {
    const auto rods =
        t.read_rods(first + used * o.stride, reader::kPosition | reader::kOrientation);
    std::vector<reader::Vec2> headings;
    for (const auto& axis : rods.orientation)
      headings.push_back(reader::in_plane_direction(axis));
    accumulate_pairs(rods.position, headings, t.box_length(), o.dr,
                     blocks[used * o.blocks / frames]);
  }
  PairSums total(bins);
  for (const auto& b : blocks)
    total.add(b);
  std::vector<double> r(bins), error(bins), per_frame(bins);
  for (std::size_t i = 0; i < bins; ++i) {
    std::vector<double> block_values;
    for (const auto& b : blocks)
      if (b.pairs[i] > 0)
        block_values.push_back(b.dot[i] / b.pairs[i]);
    r[i] = (i + 0.5) * o.dr;
    error[i] = block_values.size() >= 2 ? stats::standard_deviation(block_values) /
                                              std::sqrt(double(block_values.size()))
                                        : std::numeric_limits<double>::quiet_NaN();
    per_frame[i] = total.pairs[i] / static_cast<double>(frames);
  }
  const std::string group = "/runs/" + std::to_string(k);
  out.dataset(group + "/r", r, "mm");
  out.dataset(group + "/G", total.correlation(), "1");
  out.dataset(group + "/G_error", error, "1");
  out.dataset(group + "/pairs_per_frame", per_frame, "1");
  out.attribute(group, "input", t.path());
  out.attribute(group, "phi_r", t.rod_area_fraction());
  out.attribute(group, "phi_b", t.bead_area_fraction());
  out.attribute(group, "frames", static_cast<std::int64_t>(frames));
  out.attribute(group, "first_frame", static_cast<std::int64_t>(first));
  out.attribute(group, "transient_s", o.transient);
  out.attribute(group, "r_max_mm", o.r_max);
  out.attribute(group, "dr_mm", o.dr);
}

} // namespace

void run_command(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--in", true},
                                {"--out"},
                                {"--r-max"},
                                {"--dr"},
                                {"--transient"},
                                {"--stride"},
                                {"--blocks"}});
  const auto& inputs = cl.all("--in");
  if (inputs.empty())
    throw std::invalid_argument("at least one --in is required (see --help)");
  const std::string out_path = cl.text("--out");
  std::vector<std::unique_ptr<reader::Trajectory>> runs;
  for (const auto& path : inputs)
    runs.push_back(std::make_unique<reader::Trajectory>(path));
  std::vector<Options> options;
  std::vector<std::size_t> firsts, counts;
  for (const auto& t : runs) {
    if (t->rods() == 0)
      throw reader::Error(t->path() + ": no rods (/particles/rods)");
    Options o;
    const double rod_length = t->rod_geometry().length;
    o.r_max = cl.number("--r-max", std::min(t->box_length() / 2, 20 * rod_length));
    o.dr = cl.number("--dr", rod_length / 4);
    o.stride = cl.integer("--stride", 1);
    o.blocks = cl.integer("--blocks", 5);
    const auto& times = t->times();
    o.transient = cl.number("--transient", (times.back() - times.front()) / 2);
    if (!(o.dr > 0) || !(o.r_max >= o.dr) || o.r_max > t->box_length() / 2)
      throw std::invalid_argument(t->path() + ": need 0 < --dr <= --r-max <= L/2 = " +
                                  std::to_string(t->box_length() / 2) + " mm");
    o.r_max = o.dr * std::llround(o.r_max / o.dr);
    if (o.r_max > t->box_length() / 2)
      o.r_max -= o.dr;
    if (o.stride < 1 || o.blocks < 2)
      throw std::invalid_argument("need --stride >= 1, --blocks >= 2");
    const std::size_t first = reader::first_frame_after(times, o.transient);
    const std::size_t count =
        first < t->frames() ? (t->frames() - first + o.stride - 1) / o.stride : 0;
    if (count < static_cast<std::size_t>(o.blocks))
      throw reader::Error(t->path() + ": " + std::to_string(count) +
                          " frames after the transient, fewer than --blocks " +
                          std::to_string(o.blocks));
    options.push_back(o);
    firsts.push_back(first);
    counts.push_back(count);
  }
  ResultWriter out(out_path, "polar-correlation", build_info(), inputs);
  out.parameter("stride", static_cast<std::int64_t>(options.front().stride));
  out.parameter("blocks", static_cast<std::int64_t>(options.front().blocks));
  for (std::size_t k = 0; k < runs.size(); ++k)
    write_run(out, k, *runs[k], options[k], firsts[k], counts[k]);
  out.commit();
}

} // namespace rodbead::analyses::polar_correlation
