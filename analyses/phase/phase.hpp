#pragma once
// Classification of a run into the phases of the paper's Fig. 2a (disordered, banded, homogeneous
// ordered, bead-rod phase separated, swarm) from time-averaged observables, so that the phase
// diagram is computed rather than drawn. Per frame:
//   P            = |sum_i n_i| / N, the global polar order;
//   A_par, A_perp = |sum_i exp(-2 pi i r_a,i / L)| / N, the first rod-density mode along the box
//                  axis a nearest the frame's mean polarisation (par) and along the other (perp):
//                  a band modulates the density along its order and not across it;
//   local order  = sqrt of the pooled unbiased estimate of |p|^2 in cells of side l_loc,
//                  sum_c (|sum_{i in c} n_i|^2 - k_c) / sum_c k_c (k_c - 1) (zero on average for
//                  independent random headings, whatever the occupancy; clipped at 0);
//   dispersion   = Var(k_c) / <k_c> of the rod counts in cells of side l_seg (1 for Poisson);
//   segregation  = Pearson correlation of rod and bead counts over those cells (negative when
//                  the species separate; 0 with no beads).
// Rules, applied in this order to the time means (thresholds in Thresholds, documented in
// docs/analyses.md):
//   1. segregation <= segregation_max                                 -> phase_separated
//   2. A_par >= band_modulation, A_par >= band_anisotropy A_perp,
//      and P >= band_order                                            -> banded
//   3. dispersion >= swarm_dispersion, local order >= swarm_local_order,
//      and P < ordered_order                                          -> swarm
//   4. P >= ordered_order                                             -> homogeneous_ordered
//   5. otherwise                                                      -> disordered
#include <span>
#include <string>

#include "grid.hpp"

namespace rodbead::analyses::phase {

struct Observables {
  double polar_order = 0, modulation_parallel = 0, modulation_perpendicular = 0;
  double local_order = 0, dispersion = 0, segregation = 0;
};

struct Thresholds {
  double segregation_max = -0.4;
  double band_modulation = 0.2, band_anisotropy = 2.0, band_order = 0.2;
  double swarm_dispersion = 4.0, swarm_local_order = 0.5;
  double ordered_order = 0.5;
};

// One frame's observables; local_cell and segregation_cell are the cell sides (mm).
Observables frame_observables(std::span<const Vec3> rod_positions,
                              std::span<const Vec2> rod_headings,
                              std::span<const Vec3> bead_positions, double box_length,
                              double local_cell, double segregation_cell);

std::string classify(const Observables& mean, const Thresholds& t);

} // namespace rodbead::analyses::phase
