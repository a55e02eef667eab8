#pragma once
// The band's direction, speed and co-moving profiles (paper section 3.1.3, Fig. 4a-g).
//
// Direction. The band is taken parallel to a side of the box, as in the paper ("for convenience of
// analysis we study the regime in which the bands are parallel to the length of the simulation
// box"): its normal is the axis (x or y) whose first density mode F_a(t) = sum_i exp(-2 pi i r_a,i
// / L) has the larger time-averaged |F_a|^2, and its sense of motion s = +-1 is the sign of the
// time-summed rod polarisation along that axis (the band moves along its order). The motion unit
// vector is e = s e_a, the transverse one e_t = z x e.
//
// Speed. With u = r . e the coordinate along the motion, a profile f(u - X(t)) has first mode
// sum_i exp(-2 pi i u_i / L) = |F| exp(-2 pi i X / L), so X(t) = -arg(F_u) L / (2 pi); unwrapped in
// time (the band must move less than L/2 between frames) and fitted by a straight line (stats.hpp
// fit_linear) it gives v_band = dX/dt with its error.
//
// Profiles. Each frame's particles are placed at (u - X(t) + L/2, r . e_t), which puts the band's
// centre at L/2, and coarse-grained on the cells of grid.hpp (side l, default one rod length);
// the profile at the cell column x is the average over the column's cells and the frames of
//   sigma, rho (all cells), and p, v in the band frame (components along e, e_t), over the cells
// where they are defined (occupied); the paper's V(x) is <v> / max_x |<v>|.
//
// Inside the band: the columns where phi_r >= min + (max - min)/2 of the final profile; the band
// width is their number times l', and v_r the mean velocity along e of the rods in those columns
// (per frame, then averaged, with a block-average error).
#include <array>
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "grid.hpp"

namespace rodbead::analyses::band {

using Complex = std::complex<double>;

// First density modes along x and y of one frame: {F_x, F_y}.
std::array<Complex, 2> first_density_modes(std::span<const Vec3> positions, double box_length);

struct BandAxis {
  int axis = 0; // 0: the band moves along x, 1: along y
  int sign = 1; // +1 or -1: the sense of motion
  Vec2 motion() const;
  Vec2 transverse() const; // z x motion
};
// From the time-summed |F_x|^2, |F_y|^2 and the time-summed rod polarisation.
BandAxis choose_axis(double power_x, double power_y, const Vec2& summed_heading);

// Band position X(t) along the motion, unwrapped, from the per-frame {F_x, F_y}.
std::vector<double> band_positions(const std::vector<std::array<Complex, 2>>& modes,
                                   const BandAxis& axis, double box_length);

// Sums of the co-moving fields over frames, per column of cells.
class ProfileAccumulator {
public:
  ProfileAccumulator(double box_length, double cell, const BandAxis& axis);

  // rod_velocities may be empty (then v_r is not measured).
  void add(double band_position, std::span<const Vec3> rod_positions,
           std::span<const Vec2> rod_headings, std::span<const Vec3> rod_velocities,
           std::span<const Vec3> bead_positions, std::span<const Vec2> bead_velocities);

  const CellGrid& grid() const { return grid_; }
  std::size_t frames() const { return frames_; }
  std::vector<double> sigma() const; // mm^-2, per column
  std::vector<double> rho() const;
  std::vector<Vec2> p() const; // band frame; NaN where never defined
  std::vector<Vec2> v() const; // mm/s, band frame
  // Per frame: sum over rods of the velocity along e, and rod count, in each column: [t][x].
  const std::vector<std::vector<double>>& rod_speed_sums() const { return speed_sums_; }
  const std::vector<std::vector<double>>& rod_counts() const { return count_sums_; }

private:
  std::vector<Vec3> to_band_frame(double band_position, std::span<const Vec3> positions) const;
  std::vector<Vec2> rotate(std::span<const Vec2> vectors) const;
  void add_column_means(const CoarseField& f, std::vector<Vec2>& sum,
                        std::vector<double>& cells) const;

  CellGrid grid_;
  BandAxis axis_;
  std::size_t frames_ = 0;
  std::vector<double> sigma_sum_, rho_sum_, p_cells_, v_cells_;
  std::vector<Vec2> p_sum_, v_sum_;
  std::vector<std::vector<double>> speed_sums_, count_sums_;
};

struct Inside {
  std::vector<bool> column; // columns inside the band
  double width = 0;         // number of inside columns times the cell side, mm
};
Inside inside_band(const std::vector<double>& phi, double cell_side);

// Per-frame mean rod velocity along the motion over the inside columns (NaN for a frame with no
// rod inside).
std::vector<double> inside_rod_speeds(const ProfileAccumulator& acc, const Inside& inside);

} // namespace rodbead::analyses::band
