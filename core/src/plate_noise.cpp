// Rotational noise at rod-plate impacts; see plate_noise.hpp.
#include "plate_noise.hpp"

#include <algorithm>

#include "bodies.hpp"
#include "random.hpp"

namespace rodbead {

std::uint64_t apply_plate_noise(const Model& m, State& s, const std::vector<Contact>& contacts,
                                const std::vector<double>& approach_speed, NoiseScratch& scratch) {
  if (m.noise_eps == 0 || m.rod_count == 0)
    return 0;
  std::uint64_t draws = 0;
  auto& max_speed = scratch.max_speed;
  auto& kicked = scratch.kicked;
  max_speed.resize(m.rod_count, 0);
  kicked.clear();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const double approach = approach_speed[i];
    const bool plate = c.kind == ContactKind::base || c.kind == ContactKind::lid;
    if (!plate || !is_rod(m, c.body_a) || approach <= m.restitution_threshold)
      continue;
    if (max_speed[c.body_a] == 0)
      kicked.push_back(c.body_a);
    max_speed[c.body_a] = std::max(max_speed[c.body_a], approach);
  }
  for (int rod : kicked) {
    double& wz = s.rods.angular_velocity[rod].z();
    wz = kicked_spin(m, s, std::size_t(rod), max_speed[rod], wz);
    max_speed[rod] = 0;
    ++draws;
  }
  return draws;
}

double kicked_spin(const Model& m, State& s, std::size_t rod, double approach, double wz) {
  const double eta = random_sign(m.seed, std::uint64_t(rod), s.rods.plate_impacts[rod]++);
  const double kick = m.noise_eps * approach * eta;
  return m.noise_mode == NoiseMode::set ? kick : wz + kick;
}

} // namespace rodbead
