#pragma once
// A rod's spheres against the plates while the rod flies: the gap and its rate at a pose and a
// time, and the rod's motion read from and written to the State. Shared by the stages that redo
// a rod's step from its start (rod_impacts.hpp, soft_plate_contacts.hpp).
#include <cmath>

#include "free_flight.hpp"
#include "plate_gaps.hpp"
#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

// Sphere k of a rod against the base (side 1) or the lid (side -1).
struct SpherePlate {
  int k;
  double side;
};

inline double sphere_height(const Model& m, const RodMotion& rod, int k) {
  return rod.position.z() + m.rod.offset[std::size_t(k)] * rod.axis.z();
}

// Surface gaps (mm) of sphere k to the base at base_z and to the lid (plate_gaps.hpp).
inline PlateGaps sphere_gaps(const Model& m, const RodMotion& rod, double base_z, int k) {
  return plate_gaps(m, base_z, base_z + m.gap, sphere_height(m, rod, k),
                    m.rod.radius[std::size_t(k)]);
}

// The plates at one time, evaluated once for all of a rod's sphere-plate pairs then: the base's
// height (mm; the lid is m.gap above it) and the plates' vertical velocity (mm/s).
struct BaseHeight {
  double z;
};
struct PlateVelocity {
  double v;
};

// Surface gap (mm) of the sphere to its plate, negative when overlapping: with the base at
// `base`, or at time t.
inline double plate_gap(const Model& m, const RodMotion& rod, BaseHeight base, SpherePlate p) {
  const PlateGaps g = sphere_gaps(m, rod, base.z, p.k);
  return p.side > 0 ? g.below : g.above;
}
inline double plate_gap(const Model& m, const RodMotion& rod, double t, SpherePlate p) {
  return plate_gap(m, rod, BaseHeight{m.base_height(t)}, p);
}

// The gap's rate (mm/s): the contact point's normal velocity relative to the plate, moving at
// `plate`, or at time t.
inline double plate_gap_rate(const Model& m, const RodMotion& rod, PlateVelocity plate,
                             SpherePlate p) {
  const Vec3 lever = m.rod.offset[std::size_t(p.k)] * rod.axis;
  const double u = rod.velocity.z() + rod.angular_velocity.cross(lever).z();
  return p.side * (u - plate.v);
}
inline double plate_gap_rate(const Model& m, const RodMotion& rod, double t, SpherePlate p) {
  return plate_gap_rate(m, rod, PlateVelocity{m.base_velocity(t)}, p);
}

inline RodMotion rod_motion(const State& s, std::size_t r) {
  return {s.rods.position[r], s.rods.velocity[r], s.rods.axis[r], s.rods.angular_velocity[r]};
}

inline void set_rod_motion(State& s, std::size_t r, const RodMotion& rod) {
  s.rods.position[r] = rod.position;
  s.rods.velocity[r] = rod.velocity;
  s.rods.axis[r] = rod.axis;
  s.rods.angular_velocity[r] = rod.angular_velocity;
}

} // namespace rodbead
