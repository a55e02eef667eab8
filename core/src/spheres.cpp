// Sphere centres from body poses; see spheres.hpp.
#include "spheres.hpp"

#include <algorithm>
#include <cmath>

namespace rodbead {

void init_spheres(const Model& model, Spheres& spheres) {
  const std::size_t per_rod = model.rod_count ? model.rod.radius.size() : 0;
  const std::size_t n = model.rod_count * per_rod + model.bead_count;
  spheres.per_rod = per_rod;
  spheres.rod_spheres = model.rod_count * per_rod;
  spheres.centre.assign(n, SphereCentre{0, 0, 0, 0});
  spheres.body.resize(n);
  for (std::size_t r = 0; r < model.rod_count; ++r)
    for (std::size_t k = 0; k < per_rod; ++k) {
      spheres.centre[r * per_rod + k].radius = model.rod.radius[k];
      spheres.body[r * per_rod + k] = std::int32_t(r);
    }
  for (std::size_t b = 0; b < model.bead_count; ++b) {
    spheres.centre[spheres.rod_spheres + b].radius = model.bead_radius;
    spheres.body[spheres.rod_spheres + b] = std::int32_t(model.rod_count + b);
  }
  spheres.anchor.clear();
}

namespace {

// Moves sphere i to (x, y, z) and returns its squared step and anchor displacements.
inline void move_to(Spheres& s, std::size_t i, double x, double y, double z, double& step2,
                    double& anchor2, bool measure_anchor) {
  SphereCentre& c = s.centre[i];
  const double dx = x - c.x, dy = y - c.y, dz = z - c.z;
  step2 = std::max(step2, dx * dx + dy * dy + dz * dz);
  c.x = x, c.y = y, c.z = z;
  if (!measure_anchor || s.anchor.empty())
    return;
  const SphereCentre& a = s.anchor[i];
  const double ax = x - a.x, ay = y - a.y, az = z - a.z;
  anchor2 = std::max(anchor2, ax * ax + ay * ay + az * az);
}

} // namespace

void update_spheres(const Model& model, const State& state, Spheres& spheres) {
  const std::size_t per_rod = spheres.per_rod;
  // The exact distance from the anchor is needed only once the summed step moves could exceed
  // half the skin; until then the sum bounds it and the per-sphere anchor test is skipped.
  const bool measure_anchor = spheres.anchor.empty() || spheres.anchor_bound > spheres.anchor_check;
  double step2 = 0, anchor2 = spheres.anchor.empty() ? INFINITY : 0;
  for (std::size_t r = 0; r < state.rods.size(); ++r) {
    const Vec3& c = state.rods.position[r];
    const Vec3& a = state.rods.axis[r];
    for (std::size_t k = 0; k < per_rod; ++k) {
      const double s = model.rod.offset[k];
      move_to(spheres, r * per_rod + k, c.x() + s * a.x(), c.y() + s * a.y(), c.z() + s * a.z(),
              step2, anchor2, measure_anchor);
    }
  }
  const std::size_t offset = spheres.rod_spheres;
  for (std::size_t b = 0; b < state.beads.size(); ++b) {
    const Vec3& p = state.beads.position[b];
    move_to(spheres, offset + b, p.x(), p.y(), p.z(), step2, anchor2, measure_anchor);
  }
  spheres.max_step_move = std::sqrt(step2);
  spheres.anchor_bound += spheres.max_step_move;
  spheres.max_anchor_move = measure_anchor ? std::sqrt(anchor2) : 0.0;
  if (measure_anchor)
    spheres.anchor_bound = spheres.max_anchor_move; // tighten to the exact value
}

} // namespace rodbead
