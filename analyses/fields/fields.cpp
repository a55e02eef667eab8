// Per-frame coarse-grained fields and their time averages; definitions in fields.hpp.
#include "fields.hpp"

#include <limits>

namespace rodbead::analyses::fields {

FrameFields frame_fields(const CellGrid& grid, std::span<const Vec3> rod_positions,
                         std::span<const Vec2> rod_headings, std::span<const Vec3> bead_positions,
                         std::span<const Vec2> bead_velocities) {
  return {coarse_grain(grid, rod_positions, rod_headings),
          coarse_grain(grid, bead_positions, bead_velocities)};
}

TimeAverage::TimeAverage(std::size_t cells)
    : sigma_sum_(cells, 0.0), rho_sum_(cells, 0.0), p_sum_(cells, Vec2{0, 0}),
      v_sum_(cells, Vec2{0, 0}), rod_frames_(cells, 0), bead_frames_(cells, 0) {}

void TimeAverage::add_vectors(const CoarseField& field, std::vector<Vec2>& sum,
                              std::vector<std::size_t>& frames) {
  for (std::size_t c = 0; c < sum.size(); ++c) {
    if (field.count[c] == 0)
      continue;
    sum[c][0] += field.mean[c][0];
    sum[c][1] += field.mean[c][1];
    ++frames[c];
  }
}

void TimeAverage::add(const FrameFields& frame) {
  ++frames_;
  for (std::size_t c = 0; c < sigma_sum_.size(); ++c) {
    sigma_sum_[c] += frame.rods.density[c];
    rho_sum_[c] += frame.beads.density[c];
  }
  add_vectors(frame.rods, p_sum_, rod_frames_);
  add_vectors(frame.beads, v_sum_, bead_frames_);
}

std::vector<double> TimeAverage::scaled(const std::vector<double>& sum) const {
  std::vector<double> out(sum);
  for (double& x : out)
    x /= static_cast<double>(frames_);
  return out;
}

std::vector<Vec2> TimeAverage::occupied_mean(const std::vector<Vec2>& sum,
                                             const std::vector<std::size_t>& frames) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec2> out(sum.size(), Vec2{nan, nan});
  for (std::size_t c = 0; c < sum.size(); ++c)
    if (frames[c] > 0)
      out[c] = {sum[c][0] / frames[c], sum[c][1] / frames[c]};
  return out;
}

} // namespace rodbead::analyses::fields
