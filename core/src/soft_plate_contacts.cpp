// Soft rod-plate contact; the law and the reasons are in soft_plate_contacts.hpp.
#include "soft_plate_contacts.hpp"

#include <algorithm>
#include <cmath>

#include "bodies.hpp"
#include "plate_noise.hpp"
#include "rod_plate_motion.hpp"

namespace rodbead {
namespace {

// Per rod this step: bits for a plate contact, for anything else (another body, a side wall, a
// deep overlap) and for a contact going on from the last step; a rod without the second is
// solved soft.
constexpr std::uint8_t kPlatesOnly = 1, kOther = 2, kGoingOn = 4;

// The spring constant and damping ratio of the law (soft_plate_contacts.hpp), and what bounds how
// fast a sphere's gap can close: the farthest contact point from the centre of mass and the
// plate's peak speed.
struct SoftLaw {
  double stiffness, zeta;    // mg/s^2, 1
  double reach, plate_speed; // mm, mm/s
};

SoftLaw soft_law(const Model& m) {
  const double T = m.rod_plate_contact_time, e = m.rod_plate.e;
  const double pi2 = M_PI * M_PI;
  const double log_e = e > 0 ? std::log(e) : 0.0;
  const double stiffness = m.rod.mass * (pi2 + log_e * log_e) / (T * T);
  const double reach = std::max(std::abs(m.rod.offset.front()), std::abs(m.rod.offset.back())) +
                       *std::max_element(m.rod.radius.begin(), m.rod.radius.end());
  return {stiffness, e > 0 ? -log_e / std::sqrt(pi2 + log_e * log_e) : 1.0, reach,
          m.amplitude * m.omega()};
}

// Whether any sphere of the rod overlaps the base, and the lid, at time t.
struct Overlapping {
  bool base = false, lid = false;
  bool any() const { return base || lid; }
};
Overlapping overlapping_plates(const Model& m, const RodMotion& rod, double t) {
  const double base_z = m.base_height(t);
  Overlapping out;
  for (std::size_t k = 0; k < m.rod.radius.size(); ++k) {
    const PlateGaps g = sphere_gaps(m, rod, base_z, int(k));
    out.base |= g.below < 0;
    out.lid |= g.above < 0;
  }
  return out;
}

using PlateTouch = SoftPlateScratch::Touch;

// The rod's spheres pressed into the base at base_z or the lid, or close enough to reach one within
// `reach` seconds (the kick's window: its overlap is integrated over the window, kick below).
void gather(const Model& m, const RodMotion& rod, const RodInverseInertia& inverse_inertia,
            double base_z, double reach, const SoftLaw& law, std::vector<PlateTouch>& out) {
  // The fastest a sphere's gap can close: the rod's vertical speed, its spin times its reach to
  // a contact point, the plate's peak speed.
  const double closing =
      std::abs(rod.velocity.z()) + rod.angular_velocity.norm() * law.reach + law.plate_speed;
  const double margin = closing * reach * 1.01; // a margin for the gap's curvature
  out.clear();
  for (std::size_t k = 0; k < m.rod.radius.size(); ++k) {
    const PlateGaps g = sphere_gaps(m, rod, base_z, int(k));
    for (const int plate : {0, 1}) {
      const double gap = plate == 0 ? g.below : g.above;
      if (!(gap < margin))
        continue;
      const double side = plate == 0 ? 1.0 : -1.0, radius = m.rod.radius[k];
      const Vec3 lever = m.rod.offset[k] * rod.axis - Vec3(0, 0, side * radius);
      const Vec3 arm = lever.cross(Vec3(0, 0, side));
      const double mass = 1 / (1 / m.rod.mass + inverse_inertia.quadratic(arm));
      out.push_back({plate, side, -gap, lever, arm, 2 * law.zeta * std::sqrt(law.stiffness * mass),
                     2 * radius});
    }
  }
}

// The touches' mean force and torque about the centre over the window [t + lo, t + hi] at the
// rod's velocities in `rod`, the plates moving at plate_v: each sphere's overlap extrapolated
// linearly, delta(tau) = delta + delta' tau, and its force integrated over the part of the window
// in which that is positive, so that a contact beginning or ending within a sub-step gets the
// share of its force it has (without that, the first-order error at onset and separation made
// the lone rod 8-16 % slow at 50 sub-steps per contact time). Per plate, whether a sphere touches
// it within the window and the approach rate of the first that does.
struct PlateForces {
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  // The damping's dependence on the velocities: the generalised force Q(u) on u = (v, omega) is
  // Q(u0) - A (u - u0), and A acts on (v_z, omega_x, omega_y) alone (a plate's normal is along z):
  // A = sum of c_k (its share of the window) g_k g_k^T, g_k = (side, side r_y, -side r_x).
  Mat3 damping = Mat3::Zero();
  bool touching[2] = {false, false};
  double onset_speed[2] = {0, 0};
};

// The part [a, b] of the window [lo, hi] in which touch c's linearly extrapolated overlap is
// positive, at the rod's velocities (the plates moving at plate_v); false where there is none.
struct ContactWindow {
  Vec3 point_velocity;
  double approach; // delta' (mm/s)
  double a, b;
};
bool contact_window(const RodMotion& rod, const PlateTouch& c, double plate_v, double lo, double hi,
                    ContactWindow& w) {
  w.point_velocity = rod.velocity + rod.angular_velocity.cross(c.lever);
  w.approach = -c.side * (w.point_velocity.z() - plate_v);
  w.a = lo, w.b = hi;
  if (w.approach > 0)
    w.a = std::max(lo, -c.overlap / w.approach);
  else if (w.approach < 0)
    w.b = std::min(hi, -c.overlap / w.approach);
  else if (!(c.overlap > 0))
    return false;
  return w.b > w.a;
}

PlateForces plate_forces(const Model& m, const RodMotion& rod,
                         const RodInverseInertia& inverse_inertia,
                         const std::vector<PlateTouch>& touches, double plate_v, double lo,
                         double hi, double h, const SoftLaw& law) {
  PlateForces out;
  ContactWindow w;
  // Sticking: each sphere in contact within the window stops at most its share of its slip in
  // one sub-step, so that together they never reverse it (the gathered spheres that stay clear
  // of the plate in this window have no share).
  std::size_t in_contact = touches.size();
  if (in_contact > 1) {
    in_contact = 0;
    for (const PlateTouch& c : touches)
      in_contact += contact_window(rod, c, plate_v, lo, hi, w);
  }
  // (Reciprocals taken once per evaluation, not a division per sphere: with the kernel's other
  // changes of 0ce67ad, 2 % of the soft flock's time.)
  const double per_stop_time = 1 / (h * double(std::max<std::size_t>(in_contact, 1)));
  const double per_window = 1 / (hi - lo), per_mass = 1 / m.rod.mass;
  for (const PlateTouch& c : touches) {
    if (!contact_window(rod, c, plate_v, lo, hi, w))
      continue;
    const double a = w.a, b = w.b, approach = w.approach;
    const double share = (b - a) * per_window;
    const double normal =
        (law.stiffness * (c.overlap * (b - a) + approach * 0.5 * (b * b - a * a)) +
         c.damping * approach * (b - a)) *
        per_window;
    Vec3 f(0, 0, c.side * normal);
    const Vec3 g(c.side, c.arm.x(), c.arm.y()); // the normal's row in (v_z, omega_x, omega_y)
    out.damping += (c.damping * (b - a) * per_window) * g * g.transpose();
    const Vec3 slip(w.point_velocity.x(), w.point_velocity.y(), 0);
    const double slip_speed = slip.norm();
    if (slip_speed > 0) {
      const Vec3 along = slip * (1 / slip_speed), slip_arm = c.lever.cross(along);
      const double slip_mass = 1 / (per_mass + inverse_inertia.quadratic(slip_arm));
      f -= std::min(m.rod_plate.mu * std::max(normal, 0.0),
                    share * slip_mass * slip_speed * per_stop_time) *
           along;
    }
    out.force += f;
    out.torque += c.lever.cross(f);
    if (!out.touching[c.plate])
      out.onset_speed[c.plate] = approach;
    out.touching[c.plate] = true;
  }
  return out;
}

// One Newton step towards the velocities predicted `predict` seconds on, u_p = u + predict M^-1
// F(u_p), from `predicted` (u_k, at which f was evaluated) with the damping's Jacobian (A:
// PlateForces::damping): (M + predict A) d = predict F(u_k) - M (u_k - u). By the Woodbury identity
// in the three velocities that A acts on: d = y - M^-1 P (1 + predict A K)^-1 predict A P^T y, y =
// predict M^-1 F(u_k) - (u_k - u), K = P^T M^-1 P (1 / M for v_z, the x-y block of I^-1). With the
// plain fixed-point step instead (d = y), the damping of several spheres in contact at once made
// each pass correct the last by a factor near -0.4 at 50 sub-steps per contact time, and one pass
// left the lone rod 9 % slow.
void predict_velocities(const Model& m, const RodInverseInertia& inverse_inertia,
                        const PlateForces& f, double predict, const RodMotion& now,
                        RodMotion& predicted) {
  const Vec3 dv = f.force * (predict / m.rod.mass) - (predicted.velocity - now.velocity);
  const Vec3 dw =
      inverse_inertia * f.torque * predict - (predicted.angular_velocity - now.angular_velocity);
  const Vec3 unit_x = inverse_inertia * Vec3::UnitX(), unit_y = inverse_inertia * Vec3::UnitY();
  Mat3 k = Mat3::Zero();
  k(0, 0) = 1 / m.rod.mass;
  k(1, 1) = unit_x.x(), k(1, 2) = unit_y.x(), k(2, 1) = unit_x.y(), k(2, 2) = unit_y.y();
  const Vec3 y(dv.z(), dw.x(), dw.y());
  const Vec3 z =
      (Mat3::Identity() + predict * f.damping * k).inverse() * (predict * (f.damping * y));
  predicted.velocity += dv;
  predicted.velocity.z() -= z.x() / m.rod.mass;
  predicted.angular_velocity += dw - (z.y() * unit_x + z.z() * unit_y);
}

// A kick of the rod by its contact forces at time t over `h`. The forces depend on the velocities,
// which the leapfrog knows half a sub-step early: they are taken at the velocities predicted for
// t (`predict`: the time since the velocities' own, h / 2 within the step, 0 at its start), by
// solver.rod_plate_contact_passes Newton steps (predict_velocities). The lone rod at 50 sub-steps
// per contact time: 10.82, 10.77 and 10.76 (+- 0.11-0.12) mm/s after 1, 2 and 4 steps, against
// 10.52 at 800 and 10.56 at 25 (one step); with the plain fixed-point passes of before 9.61,
// 10.60, 10.79 and 10.75 after 1, 2, 3 and 5 (docs/ACCURACY.md (iv j)). `touching` holds, per
// plate (base, lid), whether a sphere of the rod touched it at the previous kick; a plate newly
// touched gives the rod its noise kick. Returns the deepest overlap over its sphere's diameter.
double kick(const Model& m, State& s, std::size_t r, RodMotion& rod, double t, double lo, double hi,
            double h_sub, double predict, const SoftLaw& law, bool touching[2],
            std::vector<PlateTouch>& touches) {
  const RodInverseInertia inverse_inertia{m, rod.axis};
  const Model::PlateMotion plate = m.base_motion(t);
  gather(m, rod, inverse_inertia, plate.height, std::max(-lo, hi), law, touches);
  if (touches.empty()) {
    touching[0] = touching[1] = false;
    return 0;
  }
  const double plate_v = plate.velocity, h = hi - lo;
  PlateForces f = plate_forces(m, rod, inverse_inertia, touches, plate_v, lo, hi, h_sub, law);
  RodMotion predicted = rod;
  for (int pass = 0; pass < m.rod_plate_contact_passes && predict > 0; ++pass) {
    predict_velocities(m, inverse_inertia, f, predict, rod, predicted);
    f = plate_forces(m, predicted, inverse_inertia, touches, plate_v, lo, hi, h_sub, law);
  }
  rod.velocity += f.force * (h / m.rod.mass);
  rod.angular_velocity += inverse_inertia * f.torque * h;
  for (const int plate : {0, 1}) {
    if (f.touching[plate] && !touching[plate] && m.noise_eps != 0 &&
        f.onset_speed[plate] > m.restitution_threshold) {
      rod.angular_velocity.z() =
          kicked_spin(m, s, r, f.onset_speed[plate], rod.angular_velocity.z());
      ++s.work.noise_draws;
    }
    touching[plate] = f.touching[plate];
  }
  double deepest = 0;
  for (const PlateTouch& c : touches)
    deepest = std::max(deepest, std::max(c.overlap, 0.0) / c.diameter);
  return deepest;
}

// Redoes rod r's step from its start (soft_plate_contacts.hpp); returns the deepest overlap over
// a diameter at the sub-steps' force evaluations.
double redo_step(const Model& m, State& s, std::size_t r, const SoftLaw& law,
                 std::vector<PlateTouch>& touches) {
  const double t_end = s.time, t_start = double(s.step - 1) * m.dt;
  const int substeps =
      int(std::ceil(m.dt * m.rod_plate_contact_substeps / m.rod_plate_contact_time - 1e-9));
  const double h = m.dt / substeps;
  RodMotion rod = fly_rod(m, rod_motion(s, r), t_start - t_end);
  const Overlapping start = overlapping_plates(m, rod, t_start);
  bool touching[2] = {start.base, start.lid}; // a contact going on: no new kick
  double deepest = kick(m, s, r, rod, t_start, 0, 0.5 * h, h, 0, law, touching, touches);
  for (int j = 1; j <= substeps; ++j) {
    rod = fly_rod(m, rod, h);
    const double t = j == substeps ? t_end : t_start + h * j;
    deepest = std::max(deepest, kick(m, s, r, rod, t, -0.5 * h, j == substeps ? 0 : 0.5 * h, h,
                                     0.5 * h, law, touching, touches));
  }
  set_rod_motion(s, r, rod);
  return deepest;
}

} // namespace

const std::vector<int>& rods_overlapping_plates(const Model& m, const State& s,
                                                SoftPlateScratch& scratch) {
  if (scratch.stale) {
    scratch.going_on.clear();
    for (std::size_t r = 0; r < m.rod_count; ++r)
      if (overlapping_plates(m, rod_motion(s, r), s.time).any())
        scratch.going_on.push_back(int(r));
    scratch.stale = false;
  }
  return scratch.going_on;
}

double solve_soft_plate_contacts(const Model& m, State& s, std::vector<Contact>& contacts,
                                 ContactOrder& order, ContactScratch& contact_scratch,
                                 SoftPlateScratch& scratch) {
  std::vector<std::uint8_t>& mark = scratch.mark;
  std::vector<int>& marked = scratch.marked;
  mark.resize(m.rod_count, 0);
  marked.clear();
  auto set = [&](int body, std::uint8_t value) {
    if (body < 0 || !is_rod(m, body))
      return;
    if (mark[std::size_t(body)] == 0)
      marked.push_back(body);
    mark[std::size_t(body)] |= value;
  };
  for (const int r : scratch.going_on)
    set(r, kGoingOn);
  const double deep = kDeepOverlapSpeed * m.rod_plate_contact_time / M_PI;
  for (const Contact& c : contacts) {
    const bool plate = c.kind == ContactKind::base || c.kind == ContactKind::lid;
    set(c.body_a, plate ? (c.gap > -deep ? kPlatesOnly : kPlatesOnly | kOther) : kOther);
    if (!plate)
      set(c.body_b, kOther);
  }
  const SoftLaw law = soft_law(m);
  double deepest = 0;
  bool any = false;
  for (const int r : marked) {
    if (mark[std::size_t(r)] & kOther) {
      // The impulse solver and the projection take its contacts.
      s.work.soft_plate_fallbacks += (mark[std::size_t(r)] & (kPlatesOnly | kGoingOn)) != 0;
      continue;
    }
    deepest = std::max(deepest, redo_step(m, s, std::size_t(r), law, scratch.touches));
    ++s.work.soft_plate_rods;
    any = true;
  }
  if (any) {
    scratch.kept.clear();
    for (const Contact& c : contacts)
      if (!is_rod(m, c.body_a) || (mark[std::size_t(c.body_a)] & kOther))
        scratch.kept.push_back(c);
    contacts.swap(scratch.kept);
    order_contacts(m, contacts, order, contact_scratch);
  }
  return deepest;
}

void finish_soft_plate_contacts(const Model& m, const State& s, SoftPlateScratch& scratch) {
  scratch.going_on.clear();
  for (const int r : scratch.marked) {
    if (overlapping_plates(m, rod_motion(s, std::size_t(r)), s.time).any())
      scratch.going_on.push_back(r);
    scratch.mark[std::size_t(r)] = 0;
  }
  scratch.marked.clear();
}

} // namespace rodbead
