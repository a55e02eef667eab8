// Coarse-graining on periodic square cells; definitions in grid.hpp (paper section 3.1.3).
#include "grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rodbead::analyses {

CellGrid::CellGrid(double box_length, double requested_side) : box_length_(box_length) {
  if (!(box_length > 0) || !std::isfinite(box_length))
    throw std::invalid_argument("cell grid: box length must be positive, got " +
                                std::to_string(box_length));
  if (!(requested_side > 0) || !std::isfinite(requested_side))
    throw std::invalid_argument("cell grid: cell side must be positive, got " +
                                std::to_string(requested_side));
  per_side_ = std::max(1, static_cast<int>(std::lround(box_length / requested_side)));
  side_ = box_length / per_side_;
}

int CellGrid::index_of(double u) const {
  const int i = static_cast<int>(reader::wrap(u, box_length_) / side_);
  return i < per_side_ ? i : per_side_ - 1; // u a rounding error below L lands in the last cell
}

std::size_t CellGrid::cell_of(double x, double y) const {
  return static_cast<std::size_t>(index_of(y)) * per_side_ + index_of(x);
}

Vec2 CellGrid::centre(std::size_t cell) const {
  const auto i = static_cast<double>(cell % per_side_), j = static_cast<double>(cell / per_side_);
  return {(i + 0.5) * side_, (j + 0.5) * side_};
}

CoarseField coarse_grain(const CellGrid& grid, std::span<const Vec3> positions) {
  CoarseField field;
  field.count.assign(grid.cells(), 0);
  for (const Vec3& r : positions)
    ++field.count[grid.cell_of(r[0], r[1])];
  field.density.resize(grid.cells());
  for (std::size_t c = 0; c < grid.cells(); ++c)
    field.density[c] = field.count[c] / grid.cell_area();
  return field;
}

CoarseField coarse_grain(const CellGrid& grid, std::span<const Vec3> positions,
                         std::span<const Vec2> vectors) {
  if (vectors.size() != positions.size())
    throw std::invalid_argument("coarse_grain: " + std::to_string(vectors.size()) +
                                " vectors for " + std::to_string(positions.size()) + " particles");
  CoarseField field = coarse_grain(grid, positions);
  field.mean.assign(grid.cells(), Vec2{0.0, 0.0});
  for (std::size_t i = 0; i < positions.size(); ++i) {
    Vec2& sum = field.mean[grid.cell_of(positions[i][0], positions[i][1])];
    sum[0] += vectors[i][0];
    sum[1] += vectors[i][1];
  }
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t c = 0; c < grid.cells(); ++c) {
    if (field.count[c] == 0) {
      field.mean[c] = {nan, nan};
    } else {
      field.mean[c][0] /= field.count[c];
      field.mean[c][1] /= field.count[c];
    }
  }
  return field;
}

std::vector<Vec2> in_plane_headings(std::span<const Vec3> orientations) {
  std::vector<Vec2> headings;
  headings.reserve(orientations.size());
  for (const Vec3& axis : orientations)
    headings.push_back(reader::in_plane_direction(axis));
  return headings;
}

std::vector<Vec2> in_plane_components(std::span<const Vec3> vectors) {
  std::vector<Vec2> planar;
  planar.reserve(vectors.size());
  for (const Vec3& v : vectors)
    planar.push_back({v[0], v[1]});
  return planar;
}

} // namespace rodbead::analyses
