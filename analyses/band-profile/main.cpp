// rb-band-profile: a travelling band's direction, speed v_band, co-moving profiles phi_r(x),
// phi_b(x), P(x), V(x) and the mean speed v_r of the rods inside it (paper section 3.1.3,
// Fig. 4a-g). Definitions in band_profile.hpp.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "analysis_main.hpp"
#include "band_profile.hpp"
#include "command_line.hpp"
#include "result_writer.hpp"
#include "stats.hpp"
#include "trajectory.hpp"

namespace {

using namespace rodbead;
using namespace rodbead::analyses;
namespace bp = rodbead::analyses::band;

const char* kHelp = R"(rb-band-profile --in TRAJ.h5 --out RESULT.h5 [options]

For a run with one band parallel to a side of the box: the band axis (the box axis of the larger
first density mode of the rods) and sense (the rods' mean polarisation along it); the band
position X(t) = -arg(sum_i exp(-2 pi i u_i / L)) L / 2 pi (u the coordinate along the motion,
unwrapped in time; the band must move less than L/2 between frames) and v_band, the slope of a
straight-line fit of X(t); then, in the frame moving with the band (band centre at x = 0), the
profiles averaged over the transverse direction and time on cells of side l:
phi_r = sigma * (rod projected area), phi_b = rho * (mean bead disc area), P = <p>, V = <v>
(band frame: component 0 along the motion), V / max|V|; "inside" = the columns with
phi_r >= min + (max - min) / 2, the band width (their number times l) and v_r, the mean rod
velocity along the motion inside.

Options:
  --in FILE      the trajectory (exactly one)
  --out FILE     the result (HDF5), written atomically
  --cell L_MM    requested cell side in mm (default: the rod length)
  --first F, --stride S   frames used: F, F+S, ... (default 0 and 1)
  --blocks B     blocks for the error of v_r (default 10)
  --help, --build-info
)";

struct Options {
  std::string in, out;
  double cell = 0;
  long first = 0, stride = 1, blocks = 10;
};

Options parse(int argc, const char* const* argv) {
  const reader::CommandLine cl(
      argc, argv, {{"--in", true}, {"--out"}, {"--cell"}, {"--first"}, {"--stride"}, {"--blocks"}});
  if (cl.all("--in").size() != 1)
    throw std::invalid_argument("exactly one --in is needed");
  Options o;
  o.in = cl.text("--in");
  o.out = cl.text("--out");
  o.cell = cl.number("--cell", 0.0);
  o.first = cl.integer("--first", 0);
  o.stride = cl.integer("--stride", 1);
  o.blocks = cl.integer("--blocks", 10);
  if (o.cell < 0 || o.first < 0 || o.stride < 1 || o.blocks < 2)
    throw std::invalid_argument("an option is out of range (see --help)");
  return o;
}

std::vector<double> interleave(const std::vector<Vec2>& v) {
  std::vector<double> out;
  for (const Vec2& x : v)
    out.insert(out.end(), {x[0], x[1]});
  return out;
}

std::vector<double> scaled_to_max(std::vector<double> v) {
  double top = 0;
  for (double x : v)
    top = std::max(top, x);
  for (double& x : v)
    x = top > 0 ? x / top : 0.0;
  return v;
}

std::vector<Vec2> normalised_by_max_norm(std::vector<Vec2> v) {
  double top = 0;
  for (const Vec2& x : v)
    if (std::isfinite(x[0]))
      top = std::max(top, std::hypot(x[0], x[1]));
  for (Vec2& x : v)
    if (top > 0)
      x = {x[0] / top, x[1] / top};
  return v;
}

void run(int argc, const char* const* argv) {
  const Options o = parse(argc, argv);
  const reader::Trajectory traj(o.in);
  if (traj.rods() == 0)
    throw std::invalid_argument(o.in + ": no rods");
  const auto geometry = traj.rod_geometry();
  const double L = traj.box_length(), cell = o.cell > 0 ? o.cell : geometry.length;
  std::vector<std::size_t> frames;
  for (std::size_t t = o.first; t < traj.frames(); t += o.stride)
    frames.push_back(t);
  if (frames.size() < 2 * static_cast<std::size_t>(o.blocks))
    throw std::invalid_argument(o.in + ": " + std::to_string(frames.size()) +
                                " frames selected; need at least 2 per block (" +
                                std::to_string(2 * o.blocks) + ")");

  std::vector<std::array<bp::Complex, 2>> modes;
  double power_x = 0, power_y = 0;
  Vec2 heading{0, 0};
  std::vector<double> time;
  for (std::size_t t : frames) {
    const auto rods = traj.read_rods(t, reader::kPosition | reader::kOrientation);
    modes.push_back(bp::first_density_modes(rods.position, L));
    power_x += std::norm(modes.back()[0]);
    power_y += std::norm(modes.back()[1]);
    for (const Vec2& n : in_plane_headings(rods.orientation)) {
      heading[0] += n[0];
      heading[1] += n[1];
    }
    time.push_back(traj.times()[t]);
  }
  const bp::BandAxis axis = bp::choose_axis(power_x, power_y, heading);
  const std::vector<double> position = bp::band_positions(modes, axis, L);
  const stats::Fit speed = stats::fit_linear(time, position);

  bp::ProfileAccumulator acc(L, cell, axis);
  for (std::size_t j = 0; j < frames.size(); ++j) {
    const auto rods =
        traj.read_rods(frames[j], reader::kPosition | reader::kOrientation | reader::kVelocity);
    const auto beads = traj.read_beads(frames[j], reader::kPosition | reader::kVelocity);
    acc.add(position[j], rods.position, in_plane_headings(rods.orientation), rods.velocity,
            beads.position, in_plane_components(beads.velocity));
  }

  const auto radii = traj.bead_radii();
  double bead_area = 0;
  for (double r : radii)
    bead_area += std::numbers::pi * r * r / radii.size();
  std::vector<double> phi_r = acc.sigma(), phi_b = acc.rho();
  for (double& f : phi_r)
    f *= geometry.projected_area;
  for (double& f : phi_b)
    f *= bead_area;
  const bp::Inside inside = bp::inside_band(phi_r, acc.grid().side());
  std::vector<double> speeds;
  for (double s : bp::inside_rod_speeds(acc, inside))
    if (std::isfinite(s))
      speeds.push_back(s);
  const stats::BlockAverage v_r = stats::block_average(speeds, o.blocks);

  const int M = acc.grid().per_side();
  std::vector<double> x;
  for (int i = 0; i < M; ++i)
    x.push_back((i + 0.5) * acc.grid().side() - 0.5 * L);
  std::vector<std::int64_t> inside_flags(inside.column.begin(), inside.column.end());

  ResultWriter w(o.out, "band-profile", analysis_build_info("band-profile"), {o.in});
  w.parameter("cell_mm", acc.grid().side());
  w.parameter("first", static_cast<std::int64_t>(o.first));
  w.parameter("stride", static_cast<std::int64_t>(o.stride));
  w.parameter("blocks", static_cast<std::int64_t>(o.blocks));
  w.parameter("frames", static_cast<std::int64_t>(frames.size()));
  w.parameter("band_axis", axis.axis == 0 ? "x" : "y");
  w.parameter("band_sign", static_cast<std::int64_t>(axis.sign));
  w.parameter("mode_power_ratio", std::max(power_x, power_y) / std::min(power_x, power_y));
  w.parameter("v_band", speed.params[1]);
  w.parameter("v_band_error", speed.errors[1]);
  w.parameter("v_r", v_r.mean);
  w.parameter("v_r_error", v_r.error);
  w.parameter("band_width", inside.width);
  w.parameter("inside_rule", "phi_r >= min + (max - min) / 2");
  w.dataset("/x", x, "mm");
  w.dataset("/phi_r", phi_r, "1");
  w.dataset("/phi_r_scaled", scaled_to_max(phi_r), "1");
  w.dataset("/sigma", acc.sigma(), "mm-2");
  w.dataset("/phi_b", phi_b, "1");
  w.dataset("/phi_b_scaled", scaled_to_max(phi_b), "1");
  w.dataset("/rho", acc.rho(), "mm-2");
  w.dataset("/P", interleave(acc.p()), "1", {static_cast<std::uint64_t>(M), 2});
  w.dataset("/V", interleave(normalised_by_max_norm(acc.v())), "1",
            {static_cast<std::uint64_t>(M), 2});
  w.dataset("/V_raw", interleave(acc.v()), "mm s-1", {static_cast<std::uint64_t>(M), 2});
  w.dataset("/inside", inside_flags);
  w.dataset("/time", time, "s");
  w.dataset("/band_position", position, "mm");
  w.commit();
}

} // namespace

int main(int argc, char** argv) {
  return rodbead::analyses::analysis_main(argc, argv, "band-profile", kHelp, run);
}
