// Sphere centres from body poses; see spheres.hpp.
#include "spheres.hpp"

namespace rodbead {

void init_spheres(const Model& model, Spheres& spheres) {
  const std::size_t per_rod = model.rod_count ? model.rod.radius.size() : 0;
  const std::size_t n = model.rod_count * per_rod + model.bead_count;
  spheres.per_rod = per_rod;
  spheres.rod_spheres = model.rod_count * per_rod;
  spheres.x.assign(n, 0);
  spheres.y.assign(n, 0);
  spheres.z.assign(n, 0);
  spheres.radius.resize(n);
  spheres.body.resize(n);
  for (std::size_t r = 0; r < model.rod_count; ++r)
    for (std::size_t k = 0; k < per_rod; ++k) {
      spheres.radius[r * per_rod + k] = model.rod.radius[k];
      spheres.body[r * per_rod + k] = std::int32_t(r);
    }
  for (std::size_t b = 0; b < model.bead_count; ++b) {
    spheres.radius[spheres.rod_spheres + b] = model.bead_radius;
    spheres.body[spheres.rod_spheres + b] = std::int32_t(model.rod_count + b);
  }
}

void update_spheres(const Model& model, const State& state, Spheres& spheres) {
  const std::size_t per_rod = spheres.per_rod;
  for (std::size_t r = 0; r < state.rods.size(); ++r) {
    const Vec3& c = state.rods.position[r];
    const Vec3& a = state.rods.axis[r];
    for (std::size_t k = 0; k < per_rod; ++k) {
      const double s = model.rod.offset[k];
      const std::size_t i = r * per_rod + k;
      spheres.x[i] = c.x() + s * a.x();
      spheres.y[i] = c.y() + s * a.y();
      spheres.z[i] = c.z() + s * a.z();
    }
  }
  const std::size_t offset = spheres.rod_spheres;
  for (std::size_t b = 0; b < state.beads.size(); ++b) {
    const Vec3& p = state.beads.position[b];
    spheres.x[offset + b] = p.x();
    spheres.y[offset + b] = p.y();
    spheres.z[offset + b] = p.z();
  }
}

}  // namespace rodbead
