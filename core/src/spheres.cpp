// Sphere centres from body poses; see spheres.hpp.
#include "spheres.hpp"

#include <algorithm>
#include <cmath>

namespace rodbead {

void init_spheres(const Model& model, Spheres& spheres, std::int64_t start) {
  const std::size_t per_rod = model.rod_count ? model.rod.radius.size() : 0;
  spheres.per_rod = per_rod;
  spheres.rod_count = model.rod_count;
  spheres.rod_spheres = model.rod_count * per_rod;
  spheres.count = spheres.rod_spheres + model.bead_count;
  spheres.bead_radius = model.bead_radius;
  spheres.bead_anchor.assign(model.bead_count, start);
  spheres.now = start;
  spheres.dt = model.dt;
  spheres.gravity = model.gravity;
  spheres.rod_spin.assign(model.rod_count, 0.0);
  spheres.rod_radius.resize(spheres.rod_spheres);
  spheres.rod_offset.resize(per_rod);
  spheres.rod_signed_offset.assign(model.rod.offset.begin(), model.rod.offset.begin() + per_rod);
  for (std::size_t k = 0; k < per_rod; ++k)
    spheres.rod_offset[k] = std::abs(model.rod.offset[k]);
  Spheres::RodExtremes& extremes = spheres.rod_extremes;
  extremes = {};
  for (std::size_t k = 0; k < per_rod; ++k) {
    const double r = model.rod.radius[k], s = model.rod.offset[k];
    const auto same = std::find(extremes.radius.begin(), extremes.radius.end(), r);
    if (same == extremes.radius.end()) {
      extremes.radius.push_back(r);
      extremes.least_offset.push_back(s);
      extremes.greatest_offset.push_back(s);
      continue;
    }
    const std::size_t j = std::size_t(same - extremes.radius.begin());
    extremes.least_offset[j] = std::min(extremes.least_offset[j], s);
    extremes.greatest_offset[j] = std::max(extremes.greatest_offset[j], s);
  }
  spheres.rod_reach = 0;
  for (double offset : spheres.rod_offset)
    spheres.rod_reach = std::max(spheres.rod_reach, offset);
  for (std::size_t r = 0; r < model.rod_count; ++r)
    for (std::size_t k = 0; k < per_rod; ++k)
      spheres.rod_radius[r * per_rod + k] = model.rod.radius[k];
  spheres.body_of.resize(spheres.count);
  for (std::size_t i = 0; i < spheres.count; ++i)
    spheres.body_of[i] = std::int32_t(
        i < spheres.rod_spheres ? i / per_rod : i - spheres.rod_spheres + model.rod_count);
  // Two spheres k, j of a rod both between the plates (penetrating them by at most the
  // tolerance) differ in height by at most gap - r_k - r_j + 2 tol, and by |s_k - s_j| |a_z|.
  spheres.tilt_tolerance = kTiltTolerance;
  spheres.rod_tilt_bound = 1;
  if (model.lid && per_rod > 1) {
    const std::size_t head = per_rod - 1;
    const double span = std::abs(model.rod.offset[head] - model.rod.offset[0]);
    const double rise =
        model.gap - model.rod.radius[0] - model.rod.radius[head] + 2 * spheres.tilt_tolerance;
    spheres.rod_tilt_bound = std::min(1.0, std::max(0.0, rise) / span);
  }
}

void update_spheres(const Model&, const State& state, Spheres& spheres) {
  spheres.rod_position = state.rods.position.data();
  spheres.rod_axis = state.rods.axis.data();
  spheres.bead_position = state.beads.position.data();
  spheres.bead_velocity = state.beads.velocity.data();
  spheres.rod_velocity = state.rods.velocity.data();
  spheres.rod_angular_velocity = state.rods.angular_velocity.data();
  spheres.now = state.step;
}

void bring_bead_forward(Spheres& spheres, State& state, std::size_t b) {
  const Centre c = spheres.centre(spheres.rod_spheres + b);
  const double tau = spheres.flight_time(b);
  state.beads.position[b] = Vec3(c[0], c[1], c[2]);
  state.beads.velocity[b].z() -= spheres.gravity * tau;
  spheres.bead_anchor[b] = spheres.now;
  ++state.work.bead_flights;
}

void bring_beads_forward(Spheres& spheres, State& state) {
  for (std::size_t b = 0; b < state.beads.size(); ++b)
    bring_bead_forward(spheres, state, b);
}

} // namespace rodbead
