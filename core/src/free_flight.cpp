// Free flight; see free_flight.hpp. For a symmetric top with axis a,
//   L = I_perp w + (I_axis - I_perp)(w.a) a,   da/dt = w x a = (L x a) / I_perp,
// so a rotates rigidly about L by the angle |L| dt / I_perp (Rodrigues' formula), after which
//   w = L / I_perp + (1/I_axis - 1/I_perp)(L.a) a.
#include "free_flight.hpp"

#include <cmath>
#include <cstring>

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
    a = rotate(a, L / l, l * dt / ip).normalized();
    w = L / ip + (1 / ia - 1 / ip) * L.dot(a) * a;
  }
}

// Beads: x += v dt, then x_z -= g dt^2 / 2 and v_z -= g dt, over the flat arrays of
// coordinates, two beads (six doubles, three two-lane vectors [x0 y0] [z0 x1] [y1 z1]) at a
// time, with the z terms as constant patterns. Subtracting the patterns' zeros leaves x and y
// unchanged, so the result is bitwise that of the per-bead loop. GCC vector extensions: SSE2 on
// x86-64, NEON on ARM, plain scalar code elsewhere.
void free_flight_beads(const Model& m, BeadState& beads, double dt) {
  typedef double Lanes __attribute__((vector_size(16)));
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  const double fall = 0.5 * m.gravity * dt * dt, dv = m.gravity * dt;
  const Lanes step = {dt, dt}, fall_z0 = {fall, 0}, fall_z1 = {0, fall}, dv_z0 = {dv, 0},
              dv_z1 = {0, dv};
  double* x = beads.position.data()->data();
  double* v = beads.velocity.data()->data();
  const std::size_t pairs = beads.size() / 2;
  for (std::size_t p = 0; p < pairs; ++p, x += 6, v += 6) {
    Lanes x0, x1, x2, v0, v1, v2;
    std::memcpy(&x0, x, 16), std::memcpy(&x1, x + 2, 16), std::memcpy(&x2, x + 4, 16);
    std::memcpy(&v0, v, 16), std::memcpy(&v1, v + 2, 16), std::memcpy(&v2, v + 4, 16);
    x0 = x0 + v0 * step;
    x1 = (x1 + v1 * step) - fall_z0;
    x2 = (x2 + v2 * step) - fall_z1;
    v1 = v1 - dv_z0;
    v2 = v2 - dv_z1;
    std::memcpy(x, &x0, 16), std::memcpy(x + 2, &x1, 16), std::memcpy(x + 4, &x2, 16);
    std::memcpy(v + 2, &v1, 16), std::memcpy(v + 4, &v2, 16);
  }
  if (beads.size() % 2) { // the last bead
    for (int k = 0; k < 3; ++k)
      x[k] += v[k] * dt;
    x[2] -= fall;
    v[2] -= dv;
  }
}

} // namespace rodbead
