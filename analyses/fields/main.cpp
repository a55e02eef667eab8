// rb-fields: the coarse-grained rod density sigma, rod polarisation p, bead density rho and bead
// velocity v (paper section 3.1.3) on square cells of side l, per frame and time-averaged.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "fields.hpp"
#include "result_writer.hpp"
#include "trajectory.hpp"

namespace {

using namespace rodbead;
using analyses::CellGrid;
using analyses::Vec2;

const char* kHelp = R"(rb-fields --in TRAJ.h5 --out RESULT.h5 [options]

Coarse-grains one trajectory on an M x M grid of square cells of side l' = L / M, M = round(L / l)
(paper section 3.1.3): sigma = rods per cell / l'^2, rho = beads per cell / l'^2 (mm^-2),
p = mean unit in-plane rod heading in the cell, v = mean in-plane bead velocity (mm/s); p and v
are NaN in an empty cell.

Options:
  --in FILE        the trajectory (exactly one)
  --out FILE       the result (HDF5), written atomically
  --cell L_MM      requested cell side in mm (default: the rod length, 1 l)
  --first F        first frame used (default 0)
  --stride S       use every S-th frame from F (default 1)
  --no-frames      write only the time averages, not the per-frame fields
  --help, --build-info

Output: /time [T]; /sigma, /rho [T][M][M]; /p, /v [T][M][M][2] (index [t][j][i], cell (i, j)
centred at ((i + 1/2) l', (j + 1/2) l')); /mean/sigma, /mean/rho [M][M], /mean/p, /mean/v
[M][M][2] (p and v averaged over the frames in which the cell was occupied). Attributes: cell_mm,
cells_per_side, first, stride, frames.
Memory: 48 M^2 bytes per frame kept (e.g. 150 kB at M = 56); refused above 8 GiB (use --stride).
)";

struct Selection {
  std::size_t first, stride;
  std::vector<std::size_t> frames;
};

Selection select_frames(const reader::CommandLine& cl, std::size_t available) {
  const long first = cl.integer("--first", 0), stride = cl.integer("--stride", 1);
  if (first < 0 || stride < 1)
    throw std::invalid_argument("--first must be >= 0, --stride >= 1");
  Selection s{static_cast<std::size_t>(first), static_cast<std::size_t>(stride), {}};
  for (std::size_t t = s.first; t < available; t += s.stride)
    s.frames.push_back(t);
  if (s.frames.empty())
    throw std::invalid_argument("no frames selected: --first " + std::to_string(first) + " with " +
                                std::to_string(available) + " frames");
  return s;
}

void append_vectors(const std::vector<Vec2>& field, std::vector<double>& out) {
  for (const Vec2& v : field)
    out.insert(out.end(), {v[0], v[1]});
}

void run(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--in", true},
                                {"--out"},
                                {"--cell"},
                                {"--first"},
                                {"--stride"},
                                {"--no-frames", false, true}});
  if (cl.all("--in").size() != 1)
    throw std::invalid_argument("exactly one --in is needed");
  const std::string in = cl.text("--in"), out = cl.text("--out");
  const reader::Trajectory traj(in);
  const double cell = cl.number("--cell", traj.rods() ? traj.rod_geometry().length : 0.0);
  if (!(cell > 0))
    throw std::invalid_argument("--cell is needed for a file without rods");
  const CellGrid grid(traj.box_length(), cell);
  const Selection sel = select_frames(cl, traj.frames());
  const bool per_frame = !cl.has("--no-frames");
  const std::uint64_t M = grid.per_side(), T = sel.frames.size();
  if (per_frame && 48.0 * M * M * T > 8.0 * (1ull << 30))
    throw std::invalid_argument("per-frame fields would need more than 8 GiB; use --stride or "
                                "--no-frames");

  analyses::fields::TimeAverage average(grid.cells());
  std::vector<double> time, sigma, rho, p, v;
  for (std::size_t t : sel.frames) {
    const auto rods = traj.read_rods(t, reader::kPosition | reader::kOrientation);
    const auto beads = traj.read_beads(t, reader::kPosition | reader::kVelocity);
    const auto f = analyses::fields::frame_fields(
        grid, rods.position, analyses::in_plane_headings(rods.orientation), beads.position,
        analyses::in_plane_components(beads.velocity));
    average.add(f);
    time.push_back(traj.times()[t]);
    if (!per_frame)
      continue;
    sigma.insert(sigma.end(), f.rods.density.begin(), f.rods.density.end());
    rho.insert(rho.end(), f.beads.density.begin(), f.beads.density.end());
    append_vectors(f.rods.mean, p);
    append_vectors(f.beads.mean, v);
  }

  analyses::ResultWriter w(out, "fields", analyses::analysis_build_info("fields"), {in});
  w.parameter("cell_mm", grid.side());
  w.parameter("cell_requested_mm", cell);
  w.parameter("cells_per_side", static_cast<std::int64_t>(M));
  w.parameter("box_mm", traj.box_length());
  w.parameter("first", static_cast<std::int64_t>(sel.first));
  w.parameter("stride", static_cast<std::int64_t>(sel.stride));
  w.parameter("frames", static_cast<std::int64_t>(T));
  w.dataset("/time", time, "s");
  if (per_frame) {
    w.dataset("/sigma", sigma, "mm-2", {T, M, M});
    w.dataset("/rho", rho, "mm-2", {T, M, M});
    w.dataset("/p", p, "1", {T, M, M, 2});
    w.dataset("/v", v, "mm s-1", {T, M, M, 2});
  }
  std::vector<double> mean_p, mean_v;
  append_vectors(average.p(), mean_p);
  append_vectors(average.v(), mean_v);
  w.dataset("/mean/sigma", average.sigma(), "mm-2", {M, M});
  w.dataset("/mean/rho", average.rho(), "mm-2", {M, M});
  w.dataset("/mean/p", mean_p, "1", {M, M, 2});
  w.dataset("/mean/v", mean_v, "mm s-1", {M, M, 2});
  w.commit();
}

} // namespace

int main(int argc, char** argv) {
  return rodbead::analyses::analysis_main(argc, argv, "fields", kHelp, run);
}
