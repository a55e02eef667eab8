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
// coordinates, four beads (twelve doubles, three four-lane vectors [x0 y0 z0 x1] [y1 z1 x2 y2]
// [z2 x3 y3 z3]) at a time, with the z terms as constant patterns. Subtracting the patterns'
// zeros leaves x and y unchanged, so the result is bitwise that of the per-bead loop. GCC vector
// extensions, compiled for AVX2 and for the baseline (two SSE2 halves) and picked at load time
// (target_clones): the arithmetic is the same IEEE operations either way (no FMA:
// -ffp-contract=off), so the results do not depend on the machine.
__attribute__((target_clones("avx2", "default"))) void
free_flight_beads(const Model& m, BeadState& beads, double dt) {
  typedef double Lanes __attribute__((vector_size(32)));
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  const double fall = 0.5 * m.gravity * dt * dt, dv = m.gravity * dt;
  const Lanes step = {dt, dt, dt, dt};
  const Lanes fall0 = {0, 0, fall, 0}, fall1 = {0, fall, 0, 0}, fall2 = {fall, 0, 0, fall};
  const Lanes dv0 = {0, 0, dv, 0}, dv1 = {0, dv, 0, 0}, dv2 = {dv, 0, 0, dv};
  double* x = beads.position.data()->data();
  double* v = beads.velocity.data()->data();
  const std::size_t blocks = beads.size() / 4;
  for (std::size_t b = 0; b < blocks; ++b, x += 12, v += 12) {
    Lanes x0, x1, x2, v0, v1, v2;
    std::memcpy(&x0, x, 32), std::memcpy(&x1, x + 4, 32), std::memcpy(&x2, x + 8, 32);
    std::memcpy(&v0, v, 32), std::memcpy(&v1, v + 4, 32), std::memcpy(&v2, v + 8, 32);
    x0 = (x0 + v0 * step) - fall0;
    x1 = (x1 + v1 * step) - fall1;
    x2 = (x2 + v2 * step) - fall2;
    v0 = v0 - dv0, v1 = v1 - dv1, v2 = v2 - dv2;
    std::memcpy(x, &x0, 32), std::memcpy(x + 4, &x1, 32), std::memcpy(x + 8, &x2, 32);
    std::memcpy(v, &v0, 32), std::memcpy(v + 4, &v1, 32), std::memcpy(v + 8, &v2, 32);
  }
  for (std::size_t rest = beads.size() % 4; rest > 0; --rest, x += 3, v += 3) {
    for (int k = 0; k < 3; ++k)
      x[k] += v[k] * dt;
    x[2] -= fall;
    v[2] -= dv;
  }
}

} // namespace rodbead
