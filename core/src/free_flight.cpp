// Free flight; see free_flight.hpp. For a symmetric top with axis a,
//   L = I_perp w + (I_axis - I_perp)(w.a) a,   da/dt = w x a = (L x a) / I_perp,
// so a rotates rigidly about L by the angle |L| dt / I_perp (Rodrigues' formula), after which
//   w = L / I_perp + (1/I_axis - 1/I_perp)(L.a) a.
// L, and with it the angle, is constant between contacts: it is computed at a rod's first flight
// after one (RodFlights) rather than again from w and a at every step, which would only add their
// round-off to a conserved quantity (and cost a sincos per rod and step).
#include "free_flight.hpp"

#include <cmath>

#include "bodies.hpp"

namespace rodbead {
namespace {

// sin x and the versine 1 - cos x of a step's rotation angle x >= 0. A step turns a rod by
// |omega| dt, about 1e-4 rad at 40 rad/s and 2.5 us: there the Taylor series to x^7 and x^8 are
// exact to round-off (the first terms left out are below 3e-22 of the sum for x < 0.01) and
// cost less than a library call, and the versine keeps its full precision where 1 - cos x
// cancels to about 1e-8 relative. Larger angles use 2 sin^2(x/2) for the versine, for the same
// reason.
struct Turn {
  double sine, versine;
};
Turn turn(double x) {
  if (x < 0.01) {
    const double x2 = x * x;
    return {x * (1 - x2 / 6 * (1 - x2 / 20 * (1 - x2 / 42))),
            x2 / 2 * (1 - x2 / 12 * (1 - x2 / 30 * (1 - x2 / 56)))};
  }
  const double half = std::sin(0.5 * x);
  return {std::sin(x), 2 * half * half};
}

// Rodrigues' formula for two rods at once, each lane in one SSE2 register: the axis a turned about
// the unit vector n (the flight's L / |L|) by the flight's angle, then the angular velocity of a
// symmetric top with that axis and angular momentum |L| n. Each lane's operations are the same
// whatever the other lane holds, so a rod ends where it would alone.
void rotate_two(const Model& m, const RodFlights::Flight& f0, const RodFlights::Flight& f1,
                Vec3& a0, Vec3& w0, Vec3& a1, Vec3& w1) {
  using Lane = Eigen::Array2d;
  const Lane nx(f0.unit_momentum.x(), f1.unit_momentum.x()),
      ny(f0.unit_momentum.y(), f1.unit_momentum.y()),
      nz(f0.unit_momentum.z(), f1.unit_momentum.z());
  const Lane sine(f0.sine, f1.sine), versine(f0.versine, f1.versine);
  const Lane ax(a0.x(), a1.x()), ay(a0.y(), a1.y()), az(a0.z(), a1.z());
  const Lane keep = 1 - versine, along = ((nx * ax + ny * ay) + nz * az) * versine;
  Lane bx = (ax * keep + (ny * az - nz * ay) * sine) + nx * along;
  Lane by = (ay * keep + (nz * ax - nx * az) * sine) + ny * along;
  Lane bz = (az * keep + (nx * ay - ny * ax) * sine) + nz * along;
  const Lane scale = 1 / ((bx * bx + by * by) + bz * bz).sqrt();
  bx *= scale, by *= scale, bz *= scale;
  const double ip = m.rod.inverse_inertia_perp, difference = m.rod.inverse_inertia_axis - ip;
  const Lane spin = difference * ((nx * bx + ny * by) + nz * bz);
  const Lane momentum(f0.momentum, f1.momentum);
  const Lane wx = momentum * (nx * ip + spin * bx), wy = momentum * (ny * ip + spin * by),
             wz = momentum * (nz * ip + spin * bz);
  a0 = Vec3(bx[0], by[0], bz[0]), a1 = Vec3(bx[1], by[1], bz[1]);
  w0 = Vec3(wx[0], wy[0], wz[0]), w1 = Vec3(wx[1], wy[1], wz[1]);
}

// One rod: the same in both lanes.
void rotate(const Model& m, const RodFlights::Flight& f, Vec3& a, Vec3& w) {
  rotate_two(m, f, f, a, w, a, w);
}

} // namespace

void free_flight_rods(const Model& m, RodState& rods, double dt, RodFlights& flights,
                      std::vector<double>& spin) {
  const double fall = 0.5 * m.gravity * dt * dt, dv = m.gravity * dt;
  const double ip = m.rod.inertia_perp, ia = m.rod.inertia_axis, rate = dt / ip;
  flights.flight.resize(rods.size());
  flights.turning.clear();
  for (std::size_t r = 0; r < rods.size(); ++r) {
    Vec3& x = rods.position[r];
    Vec3& v = rods.velocity[r];
    x += v * dt;
    x.z() -= fall;
    v.z() -= dv;
    Vec3& w = rods.angular_velocity[r];
    Vec3& a = rods.axis[r];
    RodFlights::Flight& f = flights.flight[r];
    if (!f.known) {
      const Vec3 L = rod_angular_momentum(ip, ia, w, a);
      f.momentum = L.norm();
      f.unit_momentum = f.momentum > 0 ? Vec3(L * (1 / f.momentum)) : Vec3(Vec3::Zero());
      const Turn t = turn(f.momentum * rate);
      f.sine = t.sine;
      f.versine = t.versine;
      f.known = true;
      spin[r] = w.norm();
    }
    if (f.momentum > 0) // a turns about L by the angle |L| dt / I_perp
      flights.turning.push_back(std::int32_t(r));
  }
  // The turns, two rods at a time.
  const std::vector<std::int32_t>& turning = flights.turning;
  std::size_t k = 0;
  for (; k + 1 < turning.size(); k += 2) {
    const std::size_t r0 = std::size_t(turning[k]), r1 = std::size_t(turning[k + 1]);
    rotate_two(m, flights.flight[r0], flights.flight[r1], rods.axis[r0], rods.angular_velocity[r0],
               rods.axis[r1], rods.angular_velocity[r1]);
  }
  if (k < turning.size()) {
    const std::size_t r = std::size_t(turning[k]);
    rotate(m, flights.flight[r], rods.axis[r], rods.angular_velocity[r]);
  }
}

RodMotion fly_rod(const Model& m, const RodMotion& rod, double t) {
  RodMotion out = rod;
  out.position += rod.velocity * t;
  out.position.z() -= 0.5 * m.gravity * t * t;
  out.velocity.z() -= m.gravity * t;
  const Vec3 L =
      rod_angular_momentum(m.rod.inertia_perp, m.rod.inertia_axis, rod.angular_velocity, rod.axis);
  const double momentum = L.norm(), angle = momentum * t / m.rod.inertia_perp;
  if (momentum > 0) {
    const Turn turned = turn(std::abs(angle));
    const RodFlights::Flight f{L * (1 / momentum), momentum, angle < 0 ? -turned.sine : turned.sine,
                               turned.versine, true};
    rotate(m, f, out.axis, out.angular_velocity);
  }
  return out;
}

} // namespace rodbead
