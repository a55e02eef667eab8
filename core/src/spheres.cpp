// Sphere centres from body poses; see spheres.hpp.
#include "spheres.hpp"

#include <algorithm>
#include <cmath>

namespace rodbead {

void init_spheres(const Model& model, Spheres& spheres) {
  const std::size_t per_rod = model.rod_count ? model.rod.radius.size() : 0;
  spheres.per_rod = per_rod;
  spheres.rod_count = model.rod_count;
  spheres.rod_spheres = model.rod_count * per_rod;
  spheres.count = spheres.rod_spheres + model.bead_count;
  spheres.bead_radius = model.bead_radius;
  spheres.rod_centre.assign(spheres.rod_spheres, SphereCentre{0, 0, 0, 0});
  spheres.rod_swing.assign(spheres.rod_spheres, 0.0);
  spheres.rod_offset.resize(per_rod);
  for (std::size_t k = 0; k < per_rod; ++k)
    spheres.rod_offset[k] = std::abs(model.rod.offset[k]);
  spheres.rod_reach = 0;
  for (double offset : spheres.rod_offset)
    spheres.rod_reach = std::max(spheres.rod_reach, offset);
  for (std::size_t r = 0; r < model.rod_count; ++r)
    for (std::size_t k = 0; k < per_rod; ++k)
      spheres.rod_centre[r * per_rod + k].radius = model.rod.radius[k];
  spheres.body_of.resize(spheres.count);
  for (std::size_t i = 0; i < spheres.count; ++i)
    spheres.body_of[i] = std::int32_t(
        i < spheres.rod_spheres ? i / per_rod : i - spheres.rod_spheres + model.rod_count);
  // Two spheres k, j of a rod both between the plates (penetrating them by at most the
  // tolerance) differ in height by at most gap - r_k - r_j + 2 tol, and by |s_k - s_j| |a_z|.
  spheres.tilt_tolerance = 0.02;
  spheres.rod_tilt_bound = 1;
  if (model.lid && per_rod > 1) {
    const std::size_t head = per_rod - 1;
    const double span = std::abs(model.rod.offset[head] - model.rod.offset[0]);
    const double rise =
        model.gap - model.rod.radius[0] - model.rod.radius[head] + 2 * spheres.tilt_tolerance;
    spheres.rod_tilt_bound = std::min(1.0, std::max(0.0, rise) / span);
  }
}

void update_spheres(const Model& model, const State& state, Spheres& spheres) {
  const std::size_t per_rod = spheres.per_rod;
  for (std::size_t r = 0; r < state.rods.size(); ++r) {
    const Vec3& c = state.rods.position[r];
    const Vec3& a = state.rods.axis[r];
    const double spin = state.rods.angular_velocity[r].norm();
    for (std::size_t k = 0; k < per_rod; ++k) {
      const double s = model.rod.offset[k];
      SphereCentre& sphere = spheres.rod_centre[r * per_rod + k];
      sphere.x = c.x() + s * a.x();
      sphere.y = c.y() + s * a.y();
      sphere.z = c.z() + s * a.z();
      spheres.rod_swing[r * per_rod + k] = spin * spheres.rod_offset[k];
    }
  }
  spheres.bead_position = state.beads.position.data();
  spheres.bead_velocity = state.beads.velocity.data();
  spheres.rod_velocity = state.rods.velocity.data();
}

} // namespace rodbead
