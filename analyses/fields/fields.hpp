#pragma once
// The coarse-grained fields of the paper's section 3.1.3 at one frame, and their time averages:
//   sigma(r,t) rod number density, p(r,t) rod polarisation (mean unit in-plane heading n_i),
//   rho(r,t) bead number density,  v(r,t) bead velocity (mean in-plane V_i),
// on the periodic square cells of grid.hpp. Time averages: <sigma>, <rho> over all frames; <p>,
// <v> over the frames in which the cell was occupied (p and v are undefined in an empty cell, so an
// empty cell is left out rather than counted as zero), NaN for a cell never occupied.
#include <cstddef>
#include <span>
#include <vector>

#include "grid.hpp"

namespace rodbead::analyses::fields {

struct FrameFields {
  CoarseField rods;  // density = sigma (mm^-2), mean = p
  CoarseField beads; // density = rho (mm^-2), mean = v (mm/s)
};

FrameFields frame_fields(const CellGrid& grid, std::span<const Vec3> rod_positions,
                         std::span<const Vec2> rod_headings, std::span<const Vec3> bead_positions,
                         std::span<const Vec2> bead_velocities);

class TimeAverage {
public:
  explicit TimeAverage(std::size_t cells);
  void add(const FrameFields& frame);

  std::size_t frames() const { return frames_; }
  std::vector<double> sigma() const { return scaled(sigma_sum_); }
  std::vector<double> rho() const { return scaled(rho_sum_); }
  std::vector<Vec2> p() const { return occupied_mean(p_sum_, rod_frames_); }
  std::vector<Vec2> v() const { return occupied_mean(v_sum_, bead_frames_); }

private:
  std::vector<double> scaled(const std::vector<double>& sum) const;
  static std::vector<Vec2> occupied_mean(const std::vector<Vec2>& sum,
                                         const std::vector<std::size_t>& frames);
  static void add_vectors(const CoarseField& field, std::vector<Vec2>& sum,
                          std::vector<std::size_t>& frames);
  std::size_t frames_ = 0;
  std::vector<double> sigma_sum_, rho_sum_;
  std::vector<Vec2> p_sum_, v_sum_;
  std::vector<std::size_t> rod_frames_, bead_frames_;
};

} // namespace rodbead::analyses::fields
