#pragma once
// Coarse-graining on square cells under periodic boundaries: the fields of the paper's section
// 3.1.3 (eqs. for sigma, rho, p, v). With M = round(L / l) cells per side, each of side
// l' = L / M (the requested l adjusted so that the cells tile the periodic box exactly; l' is what
// every analysis reports), a cell c covers [i l', (i+1) l') x [j l', (j+1) l') and
//   density(c) = (number of particles in c) / l'^2              (sigma for rods, rho for beads),
//   mean(c)    = (sum over particles in c of a vector) / count   (p from headings, v from
//   velocities),
// which is the paper's (1/(l^2 sigma)) int_cell sum_i delta(r - R_i) n_i. The mean is undefined
// (NaN) in an empty cell: the paper divides by sigma there, and an analysis that averages p or v
// must say how it treats empty cells rather than silently count them as zero.
// Used by fields, band-profile, density-autocorr and phase.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry.hpp"

namespace rodbead::analyses {

using reader::Vec2;
using reader::Vec3;

// An M x M lattice of square cells tiling the periodic box [0, L)^2; cell index = j * M + i.
class CellGrid {
public:
  // Throws std::invalid_argument unless box_length > 0 and 0 < requested_side.
  CellGrid(double box_length, double requested_side);

  int per_side() const { return per_side_; }
  double side() const { return side_; } // l' = L / M, mm
  double box_length() const { return box_length_; }
  std::size_t cells() const { return static_cast<std::size_t>(per_side_) * per_side_; }
  double cell_area() const { return side_ * side_; }

  // The cell holding (x, y), after wrapping into [0, L).
  std::size_t cell_of(double x, double y) const;
  // Index along one axis of coordinate u, after wrapping.
  int index_of(double u) const;
  Vec2 centre(std::size_t cell) const;

private:
  double box_length_;
  int per_side_;
  double side_;
};

// One coarse-grained species at one frame.
struct CoarseField {
  std::vector<std::uint32_t> count; // particles per cell
  std::vector<double> density;      // count / l'^2, mm^-2
  std::vector<Vec2> mean;           // per-cell mean vector; NaN in empty cells; empty if none given
};

// Counts and densities only.
CoarseField coarse_grain(const CellGrid& grid, std::span<const Vec3> positions);
// Counts, densities and the per-cell mean of vectors[i] (attached to particle i).
CoarseField coarse_grain(const CellGrid& grid, std::span<const Vec3> positions,
                         std::span<const Vec2> vectors);

// The rods' unit in-plane headings n_i (reader::in_plane_direction of each axis).
std::vector<Vec2> in_plane_headings(std::span<const Vec3> orientations);
// The in-plane (x, y) components of 3D vectors, e.g. bead velocities V_i.
std::vector<Vec2> in_plane_components(std::span<const Vec3> vectors);

} // namespace rodbead::analyses
