// rb-phase: classifies each run given as disordered, banded, homogeneous_ordered, phase_separated
// or swarm from time-averaged observables and documented thresholds (phase.hpp,
// docs/analyses.md), with Phi_r and Phi_b, so that the phase diagram of Fig. 2a is computed.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis_main.hpp"
#include "command_line.hpp"
#include "phase.hpp"
#include "result_writer.hpp"
#include "stats.hpp"
#include "trajectory.hpp"

namespace {

using namespace rodbead;
using namespace rodbead::analyses;
namespace ph = rodbead::analyses::phase;

const char* kHelp = R"(rb-phase --in TRAJ.h5 [--in ...] --out RESULT.h5 [options]

Per run: time means (with block-average errors) of the polar order P, the first density mode
along (A_par) and across (A_perp) the polarisation, the local order in cells of 2 l, the
dispersion Var(k)/<k> of rod counts and the rod-bead count correlation in cells of 4 l; then the
phase by the rules (in order): segregation <= S -> phase_separated; A_par >= A, A_par >= R A_perp
and P >= Pb -> banded; dispersion >= D, local order >= Q and P < Po -> swarm; P >= Po ->
homogeneous_ordered; else disordered.

Options:
  --in FILE       trajectory (repeatable: one row per run)
  --out FILE      result (HDF5), written atomically
  --first F, --stride S      frames used (default: the second half of each run, stride 1)
  --blocks B      blocks for the errors (default 5)
  --local-cell MM, --segregation-cell MM   cell sides (default 2 and 4 rod lengths)
  --segregation-max S (-0.4)  --band-modulation A (0.2)  --band-anisotropy R (2)
  --band-order Pb (0.2)  --swarm-dispersion D (4)  --swarm-local-order Q (0.5)
  --ordered-order Po (0.5)
  --help, --build-info
)";

const std::vector<std::string> kNames = {
    "polar_order", "modulation_parallel", "modulation_perpendicular",
    "local_order", "dispersion",          "segregation"};

std::vector<double> as_vector(const ph::Observables& o) {
  return {o.polar_order, o.modulation_parallel, o.modulation_perpendicular,
          o.local_order, o.dispersion,          o.segregation};
}

ph::Observables from_vector(const std::vector<double>& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

void run(int argc, const char* const* argv) {
  const reader::CommandLine cl(argc, argv,
                               {{"--in", true},
                                {"--out"},
                                {"--first"},
                                {"--stride"},
                                {"--blocks"},
                                {"--local-cell"},
                                {"--segregation-cell"},
                                {"--segregation-max"},
                                {"--band-modulation"},
                                {"--band-anisotropy"},
                                {"--band-order"},
                                {"--swarm-dispersion"},
                                {"--swarm-local-order"},
                                {"--ordered-order"}});
  const auto inputs = cl.all("--in");
  if (inputs.empty())
    throw std::invalid_argument("option --in is required (see --help)");
  const std::string out = cl.text("--out");
  ph::Thresholds th;
  th.segregation_max = cl.number("--segregation-max", th.segregation_max);
  th.band_modulation = cl.number("--band-modulation", th.band_modulation);
  th.band_anisotropy = cl.number("--band-anisotropy", th.band_anisotropy);
  th.band_order = cl.number("--band-order", th.band_order);
  th.swarm_dispersion = cl.number("--swarm-dispersion", th.swarm_dispersion);
  th.swarm_local_order = cl.number("--swarm-local-order", th.swarm_local_order);
  th.ordered_order = cl.number("--ordered-order", th.ordered_order);
  const long first = cl.integer("--first", -1), stride = cl.integer("--stride", 1);
  const long blocks = cl.integer("--blocks", 5);
  if (first < -1 || stride < 1 || blocks < 2)
    throw std::invalid_argument("an option is out of range (see --help)");

  std::vector<std::vector<double>> means(kNames.size()), errors(kNames.size());
  std::vector<double> phi_r, phi_b, box;
  std::vector<std::string> phases;
  for (const std::string& in : inputs) {
    const reader::Trajectory traj(in);
    if (traj.rods() == 0)
      throw std::invalid_argument(in + ": no rods");
    const double l = traj.rod_geometry().length;
    const double local_cell = cl.number("--local-cell", 2 * l);
    const double seg_cell = cl.number("--segregation-cell", 4 * l);
    const std::size_t start = first < 0 ? traj.frames() / 2 : static_cast<std::size_t>(first);
    std::vector<std::vector<double>> series(kNames.size());
    for (std::size_t t = start; t < traj.frames(); t += stride) {
      const auto rods = traj.read_rods(t, reader::kPosition | reader::kOrientation);
      const auto beads = traj.read_beads(t, reader::kPosition);
      const auto v =
          as_vector(ph::frame_observables(rods.position, in_plane_headings(rods.orientation),
                                          beads.position, traj.box_length(), local_cell, seg_cell));
      for (std::size_t k = 0; k < v.size(); ++k)
        series[k].push_back(v[k]);
    }
    if (series[0].size() < 2 * static_cast<std::size_t>(blocks))
      throw std::invalid_argument(in + ": " + std::to_string(series[0].size()) +
                                  " frames selected; need at least " + std::to_string(2 * blocks));
    std::vector<double> m;
    for (std::size_t k = 0; k < kNames.size(); ++k) {
      const auto b = stats::block_average(series[k], blocks);
      means[k].push_back(b.mean);
      errors[k].push_back(b.error);
      m.push_back(b.mean);
    }
    phases.push_back(ph::classify(from_vector(m), th));
    phi_r.push_back(traj.rod_area_fraction());
    phi_b.push_back(traj.bead_area_fraction());
    box.push_back(traj.box_length());
  }

  ResultWriter w(out, "phase", analysis_build_info("phase"), inputs);
  w.parameter("segregation_max", th.segregation_max);
  w.parameter("band_modulation", th.band_modulation);
  w.parameter("band_anisotropy", th.band_anisotropy);
  w.parameter("band_order", th.band_order);
  w.parameter("swarm_dispersion", th.swarm_dispersion);
  w.parameter("swarm_local_order", th.swarm_local_order);
  w.parameter("ordered_order", th.ordered_order);
  w.parameter("first", static_cast<std::int64_t>(first));
  w.parameter("stride", static_cast<std::int64_t>(stride));
  w.parameter("blocks", static_cast<std::int64_t>(blocks));
  w.strings("/phase", phases);
  w.dataset("/phi_r", phi_r, "1");
  w.dataset("/phi_b", phi_b, "1");
  w.dataset("/box", box, "mm");
  for (std::size_t k = 0; k < kNames.size(); ++k) {
    w.dataset("/" + kNames[k], means[k], "1");
    w.dataset("/" + kNames[k] + "_error", errors[k], "1");
  }
  w.commit();
}

} // namespace

int main(int argc, char** argv) {
  return rodbead::analyses::analysis_main(argc, argv, "phase", kHelp, run);
}
