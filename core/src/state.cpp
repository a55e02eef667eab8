// Sizing of the per-species arrays: done once at set-up, never inside the step.
#include "rodbead/state.hpp"

namespace rodbead {

void RodState::resize(std::size_t n) {
  position.assign(n, Vec3::Zero());
  velocity.assign(n, Vec3::Zero());
  axis.assign(n, Vec3::UnitX());
  angular_velocity.assign(n, Vec3::Zero());
  plate_impacts.assign(n, 0);
}

void BeadState::resize(std::size_t n) {
  position.assign(n, Vec3::Zero());
  velocity.assign(n, Vec3::Zero());
  angular_velocity.assign(n, Vec3::Zero());
}

} // namespace rodbead
