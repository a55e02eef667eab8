#pragma once
// The geometric conventions every analysis shares, so that no two analyses disagree on them:
// the in-plane direction of a rod (its 3D axis projected on the plates and normalised; the rods
// tilt by a few degrees in the 1.2 mm gap, and the paper's n_i is the in-plane heading) and the
// minimum-image separation in a box periodic in x and y.
#include <array>
#include <cmath>

#include "trajectory.hpp"

namespace rodbead::reader {

using Vec2 = std::array<double, 2>;

// Unit in-plane heading (n_x, n_y)/|(n_x, n_y)|. A rod standing on end (impossible in the gap)
// has no heading; it is reported as an Error rather than silently given one.
inline Vec2 in_plane_direction(const Vec3& axis) {
  const double norm = std::hypot(axis[0], axis[1]);
  if (!(norm > 1e-12))
    throw Error("rod axis has no in-plane component");
  return {axis[0] / norm, axis[1] / norm};
}

// Separation d reduced to [-L/2, L/2): the nearest periodic image.
inline double minimum_image(double d, double box_length) {
  return d - box_length * std::floor(d / box_length + 0.5);
}

// Position x brought into [0, L).
inline double wrap(double x, double box_length) {
  const double w = x - box_length * std::floor(x / box_length);
  return w >= box_length ? 0.0 : w;
}

} // namespace rodbead::reader
