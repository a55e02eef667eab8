// Free flight; see free_flight.hpp. For a symmetric top with axis a,
//   L = I_perp w + (I_axis - I_perp)(w.a) a,   da/dt = w x a = (L x a) / I_perp,
// so a rotates rigidly about L by the angle |L| dt / I_perp (Rodrigues' formula), after which
//   w = L / I_perp + (1/I_axis - 1/I_perp)(L.a) a.
#include "free_flight.hpp"

#include <cmath>

#include "bodies.hpp"

namespace rodbead {
namespace {

Vec3 rotate(const Vec3& v, const Vec3& unit_axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + unit_axis.cross(v) * s + unit_axis * unit_axis.dot(v) * (1 - c);
}

} // namespace

void free_flight_rods(const Model& m, RodState& rods, double dt) {
  const double fall = 0.5 * m.gravity * dt * dt, dv = m.gravity * dt;
  const double ip = m.rod.inertia_perp, ia = m.rod.inertia_axis;
  // The constant quotients once, so that the loop divides only by |L| and |a|.
  const double inverse_ip = 1 / ip, axial = 1 / ia - 1 / ip, rate = dt / ip;
  for (std::size_t r = 0; r < rods.size(); ++r) {
    Vec3& x = rods.position[r];
    Vec3& v = rods.velocity[r];
    x += v * dt;
    x.z() -= fall;
    v.z() -= dv;
    Vec3& w = rods.angular_velocity[r];
    Vec3& a = rods.axis[r];
    const Vec3 L = ip * w + (ia - ip) * w.dot(a) * a;
    const double l = L.norm();
    if (l == 0)
      continue;
    a = rotate(a, L * (1 / l), l * rate);
    a *= 1 / a.norm();
    w = L * inverse_ip + axial * L.dot(a) * a;
  }
}

} // namespace rodbead
