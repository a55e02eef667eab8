#pragma once
// rb-polar-correlation: G(r) = <n_i . n_j>_r, the mean of the dot product of the in-plane headings
// over all rod pairs (i < j) whose minimum-image distance lies in the bin of r (paper section
// 3.1.2, Fig. 3c and Fig. 15), accumulated over frames. G -> 1 for aligned rods at every r, tends
// to 0 at large r in a disordered state and to a plateau ~P^2 under long-range order.
//
// Cost: pairs are found with a cell list of cells of side >= r_max (M = floor(L / r_max) per side),
// each cell meeting its 3 x 3 periodic neighbourhood once, so a frame costs O(N (1 + rho r_max^2))
// rather than O(N^2). With M < 3 neighbour cells repeat; the neighbourhood is de-duplicated, so
// the result is the same. r_max <= L/2 keeps each pair's minimum image unique.
#include <span>
#include <string>
#include <vector>

#include "geometry.hpp"

namespace rodbead::analyses::polar_correlation {

extern const char* const kHelp;
std::string build_info();

// Sums over pairs, per distance bin [k dr, (k+1) dr), k < bins, r < r_max = bins dr.
struct PairSums {
  std::vector<double> dot;   // sum of n_i . n_j
  std::vector<double> pairs; // number of pairs
  PairSums(std::size_t bins = 0) : dot(bins, 0.0), pairs(bins, 0.0) {}
  void add(const PairSums& other);
  std::vector<double> correlation() const; // dot / pairs, NaN in empty bins
};

// Adds one frame's pairs (positions wrapped or not; only x and y are used) to `sums`.
// Throws std::invalid_argument unless 0 < bins * dr <= L / 2.
void accumulate_pairs(std::span<const reader::Vec3> positions,
                      std::span<const reader::Vec2> headings, double box_length, double dr,
                      PairSums& sums);

// The command: rb-polar-correlation --in TRAJ.h5 [--in ...] --out RESULT.h5 [options].
void run_command(int argc, const char* const* argv);

} // namespace rodbead::analyses::polar_correlation
