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

void free_flight_rods(const Model& m, RodState& rods, double dt, RodFlights& flights) {
  const double fall = 0.5 * m.gravity * dt * dt, dv = m.gravity * dt;
  const double ip = m.rod.inertia_perp, ia = m.rod.inertia_axis;
  const double inverse_ip = m.rod.inverse_inertia_perp;
  const double axial = m.rod.inverse_inertia_axis - m.rod.inverse_inertia_perp, rate = dt / ip;
  flights.flight.resize(rods.size());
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
      const double angle = f.momentum * rate;
      f.sine = std::sin(angle);
      f.versine = 1 - std::cos(angle);
      f.known = true;
    }
    if (f.momentum == 0)
      continue;
    // Rodrigues' formula: a turns about L by the angle |L| dt / I_perp.
    const Vec3& n = f.unit_momentum;
    a = a * (1 - f.versine) + n.cross(a) * f.sine + n * (n.dot(a) * f.versine);
    a *= 1 / a.norm();
    w = f.momentum * (n * inverse_ip + axial * n.dot(a) * a);
  }
}

} // namespace rodbead
