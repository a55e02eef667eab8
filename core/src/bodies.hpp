#pragma once
// Uniform access to the rigid bodies of both species by global id (rods 0..Nr-1, then beads):
// mass, world-frame inverse inertia and the mutable pose and velocities. Used by the contact
// solver and the overlap projection, which treat rods and beads alike.
#include <Eigen/Dense>

#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

using Mat3 = Eigen::Matrix3d;

inline bool is_rod(const Model& m, int body) {
  return std::size_t(body) < m.rod_count;
}
inline std::size_t bead_index(const Model& m, int body) {
  return std::size_t(body) - m.rod_count;
}

inline double body_mass(const Model& m, int body) {
  return is_rod(m, body) ? m.rod.mass : m.bead_mass;
}

// Inertia tensor of a rod about its centre of mass, in the world frame: the rod is a symmetric
// top, I = I_perp (1 - a a^T) + I_axis a a^T.
inline Mat3 rod_inertia(const Model& m, const Vec3& axis) {
  return m.rod.inertia_perp * Mat3::Identity() +
         (m.rod.inertia_axis - m.rod.inertia_perp) * axis * axis.transpose();
}
inline Mat3 rod_inverse_inertia(const Model& m, const Vec3& axis) {
  return Mat3::Identity() * m.rod.inverse_inertia_perp +
         (m.rod.inverse_inertia_axis - m.rod.inverse_inertia_perp) * axis * axis.transpose();
}

// The same inverse inertia applied without forming the matrix, for kernels that apply it several
// times per sphere (soft_plate_contacts.cpp); its products may differ from the matrix's in the
// last bit.
struct RodInverseInertia {
  RodInverseInertia(const Model& m, const Vec3& axis_)
      : axis(axis_), perp(m.rod.inverse_inertia_perp),
        difference(m.rod.inverse_inertia_axis - m.rod.inverse_inertia_perp) {}
  Vec3 operator*(const Vec3& x) const { return perp * x + (difference * axis.dot(x)) * axis; }
  double quadratic(const Vec3& x) const { // x . I^-1 x
    const double along = axis.dot(x);
    return perp * x.squaredNorm() + difference * along * along;
  }
  Vec3 axis;
  double perp, difference;
};

// Angular momentum of a rod (a symmetric top) with axis a spinning at w, about its centre:
// L = I_perp w + (I_axis - I_perp) (w . a) a.
inline Vec3 rod_angular_momentum(double inertia_perp, double inertia_axis, const Vec3& w,
                                 const Vec3& a) {
  return inertia_perp * w + (inertia_axis - inertia_perp) * w.dot(a) * a;
}

inline Mat3 body_inertia(const Model& m, const State& s, int body) {
  return is_rod(m, body) ? rod_inertia(m, s.rods.axis[body])
                         : Mat3(Mat3::Identity() * m.bead_inertia);
}
inline Mat3 body_inverse_inertia(const Model& m, const State& s, int body) {
  return is_rod(m, body) ? rod_inverse_inertia(m, s.rods.axis[body])
                         : Mat3(Mat3::Identity() / m.bead_inertia);
}

inline Vec3& body_position(const Model& m, State& s, int body) {
  return is_rod(m, body) ? s.rods.position[body] : s.beads.position[bead_index(m, body)];
}
inline Vec3& body_velocity(const Model& m, State& s, int body) {
  return is_rod(m, body) ? s.rods.velocity[body] : s.beads.velocity[bead_index(m, body)];
}
inline Vec3& body_angular_velocity(const Model& m, State& s, int body) {
  return is_rod(m, body) ? s.rods.angular_velocity[body]
                         : s.beads.angular_velocity[bead_index(m, body)];
}

inline const Vec3& body_position(const Model& m, const State& s, int body) {
  return is_rod(m, body) ? s.rods.position[body] : s.beads.position[bead_index(m, body)];
}
inline const Vec3& body_velocity(const Model& m, const State& s, int body) {
  return is_rod(m, body) ? s.rods.velocity[body] : s.beads.velocity[bead_index(m, body)];
}
inline const Vec3& body_angular_velocity(const Model& m, const State& s, int body) {
  return is_rod(m, body) ? s.rods.angular_velocity[body]
                         : s.beads.angular_velocity[bead_index(m, body)];
}

// Centre of a constituent sphere (k = index within a rod; ignored for beads).
inline Vec3 sphere_centre(const Model& m, const State& s, int body, int k) {
  if (!is_rod(m, body))
    return s.beads.position[bead_index(m, body)];
  return s.rods.position[body] + m.rod.offset[k] * s.rods.axis[body];
}

} // namespace rodbead
