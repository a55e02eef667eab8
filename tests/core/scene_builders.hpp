#pragma once
// Small builders shared by the engine tests: a Model from a few JSON keys on top of the defaults,
// and bodies placed by hand.
#include <nlohmann/json.hpp>

#include "rodbead/model.hpp"
#include "rodbead/scene.hpp"
#include "rodbead/state.hpp"

namespace rodbead::testing {

// A model with the paper's defaults, no particles unless `patch` asks for them, patched by
// `patch` (a JSON object merged key by key).
inline Model model_with(const nlohmann::json& patch) {
  nlohmann::json scene = {{"rods", {{"count", 0}}},
                          {"beads", {{"count", 0}}},
                          {"time", {{"duration", 0.01}, {"output_interval", 0.01}}}};
  scene.merge_patch(patch);
  for (const char* species : {"rods", "beads"}) // a patched area fraction replaces the count
    if (patch.contains(species) && patch[species].contains("area_fraction"))
      scene[species].erase("count");
  return build_model(scene, "test scene");
}

// A state with the model's particle counts, everything at rest at the origin.
inline State empty_state(const Model& m) {
  State s;
  s.rods.resize(m.rod_count);
  s.beads.resize(m.bead_count);
  return s;
}

inline double bead_energy(const Model& m, const State& s, double frame_vz = 0) {
  double e = 0;
  for (std::size_t i = 0; i < s.beads.size(); ++i) {
    e += 0.5 * m.bead_mass * (s.beads.velocity[i] - Vec3(0, 0, frame_vz)).squaredNorm();
    e += 0.5 * m.bead_inertia * s.beads.angular_velocity[i].squaredNorm();
  }
  return e;
}

inline double rod_energy(const Model& m, const State& s, double frame_vz = 0) {
  double e = 0;
  for (std::size_t i = 0; i < s.rods.size(); ++i) {
    e += 0.5 * m.rod.mass * (s.rods.velocity[i] - Vec3(0, 0, frame_vz)).squaredNorm();
    const Vec3& w = s.rods.angular_velocity[i];
    const double along = w.dot(s.rods.axis[i]);
    e += 0.5 * (m.rod.inertia_perp * (w.squaredNorm() - along * along) +
                m.rod.inertia_axis * along * along);
  }
  return e;
}

inline double kinetic_energy(const Model& m, const State& s, double frame_vz = 0) {
  return bead_energy(m, s, frame_vz) + rod_energy(m, s, frame_vz);
}

} // namespace rodbead::testing
