// Contact solver: rigid-body impulses with restitution and Coulomb friction.
//
// Model (Stronge, Impact Mechanics, CUP 2000; Mirtich & Canny 1995; solved by sequential impulses
// as in Catto's Box2D and Moreau-Jean's nonsmooth Gauss-Seidel). For a contact with normal n (from
// b into a) and lever arms r_a, r_b from the centres of mass, an impulse P applied to a (and -P to
// b) changes the relative contact velocity u = (v_a + w_a x r_a) - (v_b + w_b x r_b) by K P, with
//     K = sum_bodies ( m^-1 1 - [r]x I^-1 [r]x ),
// and changes the kinetic energy by  dE(P) = P.u + (1/2) P.K P  (u before the impulse). The
// kinetic energy is measured in the frame of the walls (base, lid and side walls all move with
// the plate velocity V along z), where the walls are at rest: in that frame no wall does work,
// and a collision must not raise it.
//
// Phase 1, compression. Each Gauss-Seidel update of one contact proposes
//   normal:  dPn = -u_n / k_n, accumulated Pn clamped >= 0;
//   tangent: dPt = -(T^T K T)^-1 u_t (u_t after the normal change), accumulated Pt projected
//            onto the disk |Pt| <= mu Pn;
// the old and the proposed impulse both lie in the (convex) friction cone, and the step taken
// along the segment between them is the exact minimiser of dE, s = min(1, -dP.u / dP.K.dP), so
// no update raises the energy and the cone is never left (a plain projection can release
// energy when another contact's push shrinks this one's cone). For a sphere pair (K block-
// diagonal in n, t) s = 1 and the update is the textbook one. Sweeps stop when no update changes
// a contact velocity by more than the tolerance, or at the cap.
//
// Phase 2, restitution (only contacts that were real impacts, approach speed above the
// threshold): the normal target is u_n >= -e u_n^-, with u_n^- the approach speed at the start of
// the step (Newton's law), friction continuing in the enlarged disk |Pt| <= mu (Pn_c + Pn_r).
// For central impacts (sphere-sphere, sphere-plane) this is exactly Newton's and Poisson's law,
// with the Coulomb stick/slip result J_t = -min(mu (1+e) |J_n|, m_t |g_t|). For eccentric
// impacts with friction (a rod's off-axis sphere), Newton's law can gain energy when slip stops
// or reverses (Stronge 1991). Energy guard: per island of touching bodies, velocities after
// phase 2 are blended with those after phase 1, v(s) = v_1 + s (v_2 - v_1); E(s) is quadratic in s,
// and the largest s in [0, 1] with E(s) <= E(before the step) is taken. Restitution is then never
// a source of energy; each clamp is counted (diagnostics/energy_clamps).
//
// Contacts approaching slower than the restitution threshold (a resting contact builds up about
// (1 + Gamma) g dt per step) are perfectly inelastic: no micro-bouncing of resting contacts.
//
// Late impacts. An impact on a plate is found at the end of the step in which it happened. By
// default (solver.late_impacts = "first_order") it is solved against V(now - tau) - g tau, tau =
// -gap / approach its lateness, which to first order gives the velocity of the impact at its time
// followed by tau of free flight (wall_impact, contact_solver.hpp; the projection then leaves the
// rebound u_n' tau); "end_of_step" solves it against the plate's velocity V(now).
//
// A contact alone in its island (most often a rod's sphere on a plate: 7.6 of the flock's 8.5
// islands per step, most of them now off the workspace, below) is solved exactly instead, phase
// by phase (coulomb_impulse): the normal target is reached exactly, and the friction either sticks
// or slides exactly opposite to the final slip (maximal dissipation), a root in one variable. That
// is the law the Gauss-Seidel fixed point stands for; Gauss-Seidel with its energy line search can
// stall short of it on an eccentric contact (the line search stops at a zero step although the
// impulse is not Coulomb's: in random rod-plate impacts with e = 0, 5 % ended "sticking" while
// still slipping at up to 3 mm/s, and one still approaching; tests/core/test_contact_solver.cpp).
// Where the exact law has no solution (no approach to stop, or no convergence) the phase falls back
// to Gauss-Seidel, counted in WorkCounters::coulomb_fallbacks.
//
// An isolated contact with a rod (its bodies touch nothing else this step; most often a rod's
// sphere resting on a plate) without a restitution phase is that lone-contact solve of its
// compression, with its bodies on the stack instead of in the workspace and its islands
// (solve_lone_rod_contact): the same operations, so bitwise the same result, without the
// bookkeeping (the rods alone: 1.95 -> 1.86 CPU s per simulated s). A contact with a restitution
// phase, or one without an exact Coulomb solution, takes the general path.
//
// Isolated sphere contacts (most contacts of a bead bed: a bead on a plate, two beads meeting,
// with neither bead touching anything else this step) take a closed-form path. Both lever arms
// lie along n, so K is diagonal in (n, t):  k_n = 1/m_a + 1/m_b,
// k_t = k_n + |r_a|^2 / I_a + |r_b|^2 / I_b,  and each phase above is one exact update (the
// line-search step is 1: for diagonal K both the normal and the clipped tangential update
// minimise dE along their own direction). No energy guard is needed: for a central contact with
// e <= 1 the normal impulse cannot raise the energy and the tangential impulse only brings u_t
// towards zero.
#include "contact_solver.hpp"
#include "islands.hpp"
#include "random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rodbead {
namespace {

Mat3 cross_matrix(const Vec3& r) {
  Mat3 m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;
}

Mat3 body_k(const SolverBody& body, const Vec3& r) {
  const Mat3 rx = cross_matrix(r);
  return body.inverse_mass * Mat3::Identity() - rx * body.inverse_inertia * rx;
}

void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  t1 = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  t2 = n.cross(t1);
}

SolverBody make_body(const Model& m, const State& s, int body) {
  SolverBody b;
  b.body = body;
  b.mass = body_mass(m, body);
  b.inverse_mass = 1 / b.mass;
  b.inverse_inertia = body_inverse_inertia(m, s, body);
  b.v = b.v_before = b.v_compressed = body_velocity(m, s, body);
  b.w = b.w_before = b.w_compressed = body_angular_velocity(m, s, body);
  return b;
}

int add_body(const Model& m, const State& s, int body, SolverWorkspace& ws) {
  if (ws.local_index[body] >= 0)
    return ws.local_index[body];
  SolverBody b = make_body(m, s, body);
  b.island = int(ws.bodies.size());
  ws.local_index[body] = int(ws.bodies.size());
  ws.bodies.push_back(b);
  return ws.local_index[body];
}

// The contact's two bodies as the solver holds them (b null for a wall): in the workspace for
// the general path, on the stack for a lone rod contact (solve_lone_rod_contact).
struct BodyPair {
  SolverBody& a;
  SolverBody* b;
};

BodyPair workspace_pair(SolverWorkspace& ws, int a, int b) {
  return {ws.bodies[std::size_t(a)], b >= 0 ? &ws.bodies[std::size_t(b)] : nullptr};
}

BodyPair bodies_of(SolverWorkspace& ws, const ContactConstraint& c) {
  return workspace_pair(ws, c.a, c.b);
}

Vec3 relative_velocity(const BodyPair& bodies, const ContactConstraint& c) {
  const SolverBody& a = bodies.a;
  Vec3 u = a.v + a.w.cross(c.ra);
  if (bodies.b) {
    const SolverBody& b = *bodies.b;
    u -= b.v + b.w.cross(c.rb);
  } else {
    u.z() -= c.wall_velocity;
  }
  return u;
}

void apply_impulse(const BodyPair& bodies, const ContactConstraint& c, const Vec3& p) {
  SolverBody& a = bodies.a;
  a.v += a.inverse_mass * p;
  a.w += a.inverse_inertia * c.ra.cross(p);
  if (!bodies.b)
    return;
  SolverBody& b = *bodies.b;
  b.v -= b.inverse_mass * p;
  b.w -= b.inverse_inertia * c.rb.cross(p);
}

// The constraint of `contact` between `bodies` (its solver indices a and b left to the caller).
ContactConstraint constraint_between(const Model& m, const State& s, const Contact& contact,
                                     const WallMotion& walls, const BodyPair& bodies) {
  const double wall_v = walls.velocity;
  ContactConstraint c;
  c.n = contact.normal;
  tangent_basis(c.n, c.t1, c.t2);
  c.ra = contact.point - body_position(m, s, contact.body_a);
  Mat3 k = body_k(bodies.a, c.ra);
  if (bodies.b) {
    c.rb = contact.point - (body_position(m, s, contact.body_b) + contact.shift_b);
    k += body_k(*bodies.b, c.rb);
  } else {
    c.rb = Vec3::Zero();
  }
  c.k = k;
  c.kn = k * c.n;
  c.normal_mass_inv = c.n.dot(c.kn);
  c.mu = contact.material.mu;
  c.wall_velocity = wall_v;
  c.approach_speed = std::max(0.0, -relative_velocity(bodies, c).dot(c.n));
  const WallImpact impact = bodies.b
                                ? WallImpact{wall_v, 0}
                                : wall_impact(m, walls.time, contact, c.approach_speed, wall_v);
  if (impact.tau > 0) { // a late impact: the approach against the plate as it moved then
    c.wall_velocity = impact.velocity;
    c.impact_tau = impact.tau;
    c.approach_speed = std::max(0.0, -relative_velocity(bodies, c).dot(c.n));
  }
  c.restitution_target =
      c.approach_speed > m.restitution_threshold ? contact.material.e * c.approach_speed : 0;
  return c;
}

ContactConstraint make_constraint(const Model& m, const State& s, const Contact& contact,
                                  std::int32_t index, const WallMotion& walls,
                                  SolverWorkspace& ws) {
  const int a = add_body(m, s, contact.body_a, ws);
  const int b = contact.body_b >= 0 ? add_body(m, s, contact.body_b, ws) : -1;
  ContactConstraint c = constraint_between(m, s, contact, walls, workspace_pair(ws, a, b));
  c.a = a;
  c.b = b;
  c.contact = index;
  if (b >= 0)
    join_islands(ws.island_parent, a, b);
  return c;
}

// What the solve left of a constraint: counted as unresolved if still approaching faster than the
// tolerance, and a late impact's rebound (the separation times its lateness) kept in its contact.
void record_outcome(const Model& m, const BodyPair& bodies, const ContactConstraint& c,
                    Contact& contact, SolveReport& report) {
  const double separation = relative_velocity(bodies, c).dot(c.n);
  if (separation < -m.velocity_tolerance)
    ++report.unresolved;
  if (c.impact_tau > 0)
    contact.rebound = c.impact_tau * std::max(0.0, separation);
}

void write_back(const Model& m, State& s, const SolverBody& b) {
  body_velocity(m, s, b.body) = b.v;
  body_angular_velocity(m, s, b.body) = b.w;
}

// The tangential effective mass (T^T K T)^-1 that Gauss-Seidel needs, computed the first time a
// sweep visits the contact: a contact alone in its island is solved exactly without it.
void prepare_for_sweeps(ContactConstraint& c) {
  if (c.tangent_mass_known)
    return;
  Eigen::Matrix<double, 3, 2> t;
  t << c.t1, c.t2;
  c.tangent_mass = (t.transpose() * c.k * t).inverse();
  c.tangent_mass_known = true;
}

// One Gauss-Seidel update of one contact: the normal impulse of the current phase towards its
// target (clamped >= 0), then the tangential impulse towards sticking given that normal change
// (projected onto the disk |Pt| <= mu Pn). Both the old and the new impulse lie in the friction
// cone, so every point of the segment between them does too. In the compression phase the step
// along that segment is the exact minimiser of the kinetic energy, s = -dP.u / dP.K.dP clamped
// to [0, 1], so no update raises the energy. Returns the change of the contact velocity.
double solve_contact(SolverWorkspace& ws, ContactConstraint& c, bool restitution) {
  const Vec3 u = relative_velocity(bodies_of(ws, c), c);
  double& pn = restitution ? c.pn_restitution : c.pn_compression;
  const double target = restitution ? c.restitution_target : 0.0;
  const double dpn = std::max(pn - (u.dot(c.n) - target) / c.normal_mass_inv, 0.0) - pn;
  Eigen::Vector2d dpt = Eigen::Vector2d::Zero();
  if (c.mu > 0) {
    const Vec3 u_after_normal = u + dpn * c.kn;
    const Eigen::Vector2d ut(u_after_normal.dot(c.t1), u_after_normal.dot(c.t2));
    const double radius = c.mu * (c.pn_compression + c.pn_restitution + dpn);
    Eigen::Vector2d pt = c.pt - c.tangent_mass * ut;
    if (pt.norm() > radius)
      pt *= radius / pt.norm();
    dpt = pt - c.pt;
  }
  const Vec3 dp = dpn * c.n + dpt.x() * c.t1 + dpt.y() * c.t2;
  const Vec3 k_dp = c.k * dp; // the contact velocity's change per unit step
  double step = 1;
  if (!restitution) {
    const double slope = dp.dot(u), curvature = dp.dot(k_dp);
    step = slope >= 0 ? 0.0 : curvature > 0 ? std::min(1.0, -slope / curvature) : 1.0;
  }
  pn += step * dpn;
  c.pt += step * dpt;
  apply_impulse(bodies_of(ws, c), c, step * dp);
  return step * k_dp.norm();
}

// Coulomb's law for one contact, exactly. In contact coordinates, with b = u0 - W P0 (u0 the
// contact velocity at the start of the phase, P0 the impulse before it), the total impulse P at
// the phase's end leaves the contact velocity u = b + W P with u_n = target, and either sticks
// (u_t = 0 with |P_t| <= mu P_n) or slides with its friction opposite to the final slip
// (maximal dissipation): u_t = -(1/s) P_t with s > 0 and |P_t| = mu P_n. The normal row gives
//     P_n = p0 - g . P_t,   p0 = (target - b_n) / W_nn,   g = W_nt / W_nn,
// and then the tangential rows u_t = c + A P_t, with c = b_t + W_tn p0 and A = W_tt -
// W_tn W_nt / W_nn (the Schur complement: symmetric positive definite). Sticking is
// P_t = -A^-1 c. Sliding is
//     P_t(s) = -s (s A + 1)^-1 c,   h(s) = |P_t(s)| - mu (p0 - g . P_t(s)) = 0,
// with h(0) = -mu p0 < 0 and h(s) -> (the sticking impulse's excess over the cone) > 0 as s grows,
// so a root lies between. For small mu it lies where s A << 1, P_t ~ -s c: h is then nearly
// linear in s, and Newton's method from s0 = mu p0 / (|c| - mu g . c) converges in a few steps;
// it is kept inside the bracket of the signs seen so far (bisection where it would leave it), and
// stops when h is at round-off (1e-15 mu p0) or the step is (1e-14 s).
// Returns false where p0 <= 0 (no approach to stop) or the iteration does not converge.
bool coulomb_impulse(const Mat3& w, const Vec3& b, double mu, double target, Vec3& p) {
  const double p0 = (target - b.x()) / w(0, 0);
  if (!(p0 > 0))
    return false;
  if (mu == 0) {
    p = Vec3(p0, 0, 0);
    return true;
  }
  const Eigen::Vector2d g(w(0, 1) / w(0, 0), w(0, 2) / w(0, 0));
  const Eigen::Vector2d c(b.y() + w(1, 0) * p0, b.z() + w(2, 0) * p0);
  const double a11 = w(1, 1) - w(1, 0) * g.x(), a12 = w(1, 2) - w(1, 0) * g.y(),
               a22 = w(2, 2) - w(2, 0) * g.y();
  const double det_a = a11 * a22 - a12 * a12;
  const Eigen::Vector2d stick(-(a22 * c.x() - a12 * c.y()) / det_a,
                              -(a11 * c.y() - a12 * c.x()) / det_a);
  if (stick.norm() <= mu * (p0 - g.dot(stick))) {
    p = Vec3(p0 - g.dot(stick), stick.x(), stick.y());
    return true;
  }
  // P_t(s) solves (s A + 1) P_t = -s c; its derivative (s A + 1) P_t' = -(c + A P_t).
  auto solve = [&](double s, const Eigen::Vector2d& rhs) {
    const double m11 = s * a11 + 1, m12 = s * a12, m22 = s * a22 + 1, det = m11 * m22 - m12 * m12;
    return Eigen::Vector2d((m22 * rhs.x() - m12 * rhs.y()) / det,
                           (m11 * rhs.y() - m12 * rhs.x()) / det);
  };
  // The start: the root of h's expansion to second order in s, P_t(s) = -s c + s^2 A c + O(s^3):
  //   h(s) = -mu p0 + s (|c| - mu g . c) + s^2 (mu g . A c - c . A c / |c|) + O(s^3)
  // (the first-order root where that has none). Newton then meets the tolerance at its first or
  // second step in the flock's rod-plate contacts, against two or three from the first-order root.
  const double slope0 = c.norm() - mu * g.dot(c);
  double s = slope0 > 0 ? mu * p0 / slope0 : 1 / (a11 + a22);
  if (slope0 > 0) {
    const Eigen::Vector2d ac(a11 * c.x() + a12 * c.y(), a12 * c.x() + a22 * c.y());
    const double curvature = mu * g.dot(ac) - c.dot(ac) / c.norm();
    const double discriminant = slope0 * slope0 + 4 * curvature * mu * p0;
    if (discriminant > 0)
      s = 2 * mu * p0 / (slope0 + std::sqrt(discriminant));
  }
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 60; ++k) {
    const Eigen::Vector2d pt = solve(s, -s * c);
    const double size = pt.norm(), value = size - mu * (p0 - g.dot(pt));
    if (std::abs(value) <= 1e-15 * mu * p0) {
      p = Vec3(p0 - g.dot(pt), pt.x(), pt.y());
      return p.x() > 0;
    }
    (value < 0 ? lo : hi) = s;
    const Eigen::Vector2d dpt =
        solve(s, -(c + Eigen::Vector2d(a11 * pt.x() + a12 * pt.y(), a12 * pt.x() + a22 * pt.y())));
    const double derivative = (size > 0 ? pt.dot(dpt) / size : 0) + mu * g.dot(dpt);
    double next = derivative > 0 ? s - value / derivative : -1;
    if (!(next > lo && next < hi))
      next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2 * s;
    const bool converged = std::abs(next - s) <= 1e-14 * s;
    s = next;
    if (converged) {
      const Eigen::Vector2d slip_impulse = solve(s, -s * c);
      p = Vec3(p0 - g.dot(slip_impulse), slip_impulse.x(), slip_impulse.y());
      return p.x() > 0;
    }
  }
  return false;
}

// A contact alone in its island (most often a rod's sphere on a plate) is solved exactly: the
// phase's impulse is Coulomb's law's (coulomb_impulse), its normal target met exactly. Returns
// false, changing nothing, where that has no solution or would need the normal impulse to shrink
// (then the phase is left to Gauss-Seidel).
bool solve_lone_contact(const BodyPair& bodies, ContactConstraint& c, bool restitution) {
  Mat3 basis;
  basis << c.n, c.t1, c.t2;
  const Mat3 w = basis.transpose() * c.k * basis;
  const Vec3 u0 = basis.transpose() * relative_velocity(bodies, c);
  const Vec3 p0(c.pn_compression, c.pt.x(), c.pt.y());
  const double target = restitution ? c.restitution_target : 0.0;
  if (!restitution && u0.x() >= 0)
    return true; // not approaching: no impulse (as Gauss-Seidel's first update finds)
  Vec3 p;
  if (!coulomb_impulse(w, u0 - w * p0, c.mu, target, p) || !(p.x() >= p0.x()))
    return false;
  (restitution ? c.pn_restitution : c.pn_compression) = p.x() - p0.x();
  c.pt = Eigen::Vector2d(p.y(), p.z());
  apply_impulse(bodies, c, basis * (p - p0));
  return true;
}

// Sweeps one island's constraints (indices [begin, end) of ws.island_order) until no update
// changes a contact velocity by more than the tolerance, or the cap, the first sweep backwards
// if `backward_first`; returns the sweeps used.
int sweep_island(const Model& m, SolverWorkspace& ws, std::size_t begin, std::size_t end,
                 bool restitution, bool backward_first) {
  if (end - begin == 1) {
    ContactConstraint& c = ws.constraints[std::size_t(ws.island_order[begin])];
    if (solve_lone_contact(bodies_of(ws, c), c, restitution))
      return 1;
    ++ws.lone_fallbacks;
  }
  for (std::size_t i = begin; i < end; ++i)
    prepare_for_sweeps(ws.constraints[ws.island_order[i]]);
  for (int sweep = 1; sweep <= m.max_sweeps; ++sweep) {
    double change = 0;
    // Symmetric Gauss-Seidel: alternate the direction of the sweep, so that the order in which
    // simultaneous contacts are visited biases neither end of a body.
    const bool forward = (sweep % 2 == 1) != backward_first;
    for (std::size_t i = 0; i < end - begin; ++i) {
      const std::size_t k = forward ? begin + i : end - 1 - i;
      change = std::max(change, solve_contact(ws, ws.constraints[ws.island_order[k]], restitution));
    }
    if (change <= m.velocity_tolerance)
      return sweep;
  }
  return m.max_sweeps;
}

// Whether an island with a rod starts its sweeps backwards: a fair coin keyed by (seed, the
// island's lowest rod id, step and phase). The sweeps of a rod's plate contacts often stop short
// of convergence or at one of several solutions (up to 13 contacts of one rigid body on a plate,
// whose K has rank 3; docs/ACCURACY.md (iv m)), and where they stop depends on which end of the
// rod was visited first: always forwards, from the tail, a rod of equal spheres drifted along its
// axis at 0.10 mm/s with late_impacts = time_of_impact and -0.14 mm/s with first_order at rod-plate
// e = 0.5. The coin leaves each solve's answer as arbitrary as the rigid model leaves it, and takes
// its sign away. Islands of beads alone keep forwards first (no end to favour).
bool starts_backwards(const Model& m, const State& s, const SolverWorkspace& ws, std::size_t begin,
                      std::size_t end, bool restitution) {
  if (end - begin < 2)
    return false;
  int rod = -1;
  for (std::size_t k = begin; k < end; ++k) {
    const ContactConstraint& c = ws.constraints[std::size_t(ws.island_order[k])];
    for (const int body : {c.a, c.b})
      if (body >= 0 && is_rod(m, ws.bodies[std::size_t(body)].body) &&
          (rod < 0 || ws.bodies[std::size_t(body)].body < rod))
        rod = ws.bodies[std::size_t(body)].body;
  }
  if (rod < 0)
    return false;
  const std::uint64_t counter = 2 * std::uint64_t(s.step) + (restitution ? 1 : 0);
  return random_words(m.seed, RandomStream::sweep_order, std::uint64_t(rod), counter)[0] & 1u;
}

// Islands are independent (they share no body), so each is swept to its own convergence; the
// sweep count reported is the largest over islands.
int run_sweeps(const Model& m, const State& s, SolverWorkspace& ws, bool restitution) {
  int most = 0;
  for (std::size_t k = 0; k < ws.island_order.size();) {
    const int island = ws.bodies[ws.constraints[ws.island_order[k]].a].island;
    std::size_t end = k;
    bool impact = false;
    while (end < ws.island_order.size() &&
           ws.bodies[ws.constraints[ws.island_order[end]].a].island == island)
      impact |= ws.constraints[ws.island_order[end++]].restitution_target > 0;
    if (!restitution || impact)
      most = std::max(most, sweep_island(m, ws, k, end, restitution,
                                         starts_backwards(m, s, ws, k, end, restitution)));
    k = end;
  }
  return most;
}

// Constraint indices grouped by island (in the order of the islands' roots), in contact order
// within each island: a counting sort, stable, into the workspace's arrays (no allocation).
void order_by_island(SolverWorkspace& ws) {
  std::vector<int>& start = ws.island_start;
  start.assign(ws.bodies.size() + 1, 0);
  for (const ContactConstraint& c : ws.constraints)
    ++start[std::size_t(ws.bodies[c.a].island) + 1];
  for (std::size_t i = 1; i < start.size(); ++i)
    start[i] += start[i - 1];
  ws.island_order.resize(ws.constraints.size());
  for (std::size_t i = 0; i < ws.constraints.size(); ++i)
    ws.island_order[std::size_t(start[std::size_t(ws.bodies[ws.constraints[i].a].island)]++)] =
        int(i);
}

double kinetic_energy(const SolverBody& b, const Mat3& inertia, const Vec3& v, const Vec3& w,
                      double wall_v) {
  const Vec3 rel = v - Vec3(0, 0, wall_v);
  return 0.5 * b.mass * rel.squaredNorm() + 0.5 * w.dot(inertia * w);
}

// Blends restitution back where it would raise an island's energy; returns the clamp count.
// (The inertia tensors are taken here, the only place that needs them: the bodies have not
// turned since the solve began.)
std::uint64_t guard_energy(const Model& m, const State& s, SolverWorkspace& ws, double wall_v) {
  const std::size_t n = ws.bodies.size();
  ws.island_energy_before.assign(n, 0);
  ws.island_energy_compressed.assign(n, 0);
  ws.island_a.assign(n, 0);
  ws.island_b.assign(n, 0);
  for (auto& b : ws.bodies) {
    const int root = b.island;
    const Mat3 inertia = body_inertia(m, s, b.body);
    const Vec3 dv = b.v - b.v_compressed, dw = b.w - b.w_compressed;
    ws.island_energy_before[root] += kinetic_energy(b, inertia, b.v_before, b.w_before, wall_v);
    ws.island_energy_compressed[root] +=
        kinetic_energy(b, inertia, b.v_compressed, b.w_compressed, wall_v);
    ws.island_a[root] +=
        b.mass * (b.v_compressed - Vec3(0, 0, wall_v)).dot(dv) + b.w_compressed.dot(inertia * dw);
    ws.island_b[root] += b.mass * dv.squaredNorm() + dw.dot(inertia * dw);
  }
  std::uint64_t clamps = 0;
  std::vector<double>& scale = ws.island_a; // reused: a -> s once computed
  for (std::size_t i = 0; i < n; ++i) {
    if (ws.bodies[i].island != int(i))
      continue;
    const double e0 = ws.island_energy_before[i], e1 = ws.island_energy_compressed[i];
    const double a = ws.island_a[i], b = ws.island_b[i];
    const double e2 = e1 + a + 0.5 * b;
    double s = 1;
    if (e2 > e0 * (1 + 1e-12) && b > 0) {
      const double room = std::max(0.0, e0 - e1);
      s = std::clamp((-a + std::sqrt(std::max(0.0, a * a + 2 * b * room))) / b, 0.0, 1.0);
      ++clamps;
    }
    scale[i] = s;
  }
  for (auto& b : ws.bodies) {
    const double s = scale[b.island];
    if (s == 1)
      continue;
    b.v = b.v_compressed + s * (b.v - b.v_compressed);
    b.w = b.w_compressed + s * (b.w - b.w_compressed);
  }
  return clamps;
}

// An isolated contact with a rod (contacts.hpp: its bodies touch nothing else this step, most
// often a rod's sphere resting on a plate) without a restitution phase: what the general path
// does for an island of one such contact (compression solved exactly by solve_lone_contact;
// no restitution, so nothing for the energy guard to blend), with its bodies on the stack
// instead of in the workspace. Returns false, changing nothing, for a contact with a restitution
// target or where Coulomb's law has no solution: the general path then takes the contact.
// Otherwise sets its approach speed and its rebound and counts it in `report` as the general
// path would.
bool solve_lone_rod_contact(const Model& m, State& s, Contact& contact, const WallMotion& walls,
                            SolveReport& report, double& approach_speed) {
  SolverBody a = make_body(m, s, contact.body_a), b;
  const BodyPair bodies{a, contact.body_b >= 0 ? &(b = make_body(m, s, contact.body_b)) : nullptr};
  ContactConstraint c = constraint_between(m, s, contact, walls, bodies);
  if (c.restitution_target > 0 || !solve_lone_contact(bodies, c, false))
    return false;
  record_outcome(m, bodies, c, contact, report);
  report.sweeps = std::max(report.sweeps, 1);
  approach_speed = c.approach_speed;
  write_back(m, s, a);
  if (bodies.b)
    write_back(m, s, b);
  return true;
}

// Bodies of an isolated sphere contact: velocities, lever arms, inverse mass and inertia (b is
// absent, inverse mass zero, for a wall).
struct SpherePairBodies {
  Vec3 *va, *wa, *vb = nullptr, *wb = nullptr;
  Vec3 ra, rb = Vec3::Zero();
  double inv_ma, inv_ia, inv_mb = 0, inv_ib = 0;

  Vec3 velocity(double wall_v) const {
    Vec3 u = *va + wa->cross(ra);
    if (vb)
      u -= *vb + wb->cross(rb);
    else
      u.z() -= wall_v;
    return u;
  }
  void apply(const Vec3& p) {
    *va += inv_ma * p;
    *wa += inv_ia * ra.cross(p);
    if (!vb)
      return;
    *vb -= inv_mb * p;
    *wb -= inv_ib * rb.cross(p);
  }
};

// The tangential impulse that stops the slip u_t (1 / k_t the tangential effective mass),
// clipped to the Coulomb disk of radius `limit`.
Vec3 coulomb(const Vec3& u, const Vec3& n, double inverse_k_t, double limit, const Vec3& pt) {
  const Vec3 ut = u - u.dot(n) * n;
  Vec3 next = pt - ut * inverse_k_t;
  const double size2 = next.squaredNorm();
  if (size2 > limit * limit)
    next *= limit / std::sqrt(size2);
  return next;
}

// Closed-form compression and restitution of one isolated sphere contact (see the top of the
// file). Returns the approach speed; counts an unresolved contact.
} // namespace

WallImpact wall_impact(const Model& m, double now, const Contact& c, double approach,
                       double wall_v) {
  if (m.late_impacts == LateImpacts::end_of_step ||
      (c.kind != ContactKind::base && c.kind != ContactKind::lid) || c.gap >= 0 ||
      !restitutes(m, c.material, approach))
    return {wall_v, 0};
  const double tau = std::min(-c.gap / approach, m.dt);
  return {wall_v + (m.base_velocity(now - tau) - m.base_velocity(now)) - m.gravity * tau, tau};
}

double solve_isolated_contact(const Model& m, State& s, Contact& c, const WallMotion& walls,
                              SolveReport& report) {
  SpherePairBodies b{&body_velocity(m, s, c.body_a),
                     &body_angular_velocity(m, s, c.body_a),
                     nullptr,
                     nullptr,
                     c.point - body_position(m, s, c.body_a),
                     Vec3::Zero(),
                     m.bead_inverse_mass,
                     m.bead_inverse_inertia};
  if (c.body_b >= 0) {
    b.vb = &body_velocity(m, s, c.body_b);
    b.wb = &body_angular_velocity(m, s, c.body_b);
    b.rb = c.point - (body_position(m, s, c.body_b) + c.shift_b);
    b.inv_mb = m.bead_inverse_mass;
    b.inv_ib = m.bead_inverse_inertia;
  }
  const Vec3& n = c.normal;
  double wall_v = walls.velocity;
  Vec3 u = b.velocity(wall_v);
  const WallImpact impact = c.body_b < 0
                                ? wall_impact(m, walls.time, c, std::max(0.0, -u.dot(n)), wall_v)
                                : WallImpact{wall_v, 0};
  if (impact.tau > 0) { // a late plate impact: solved against the plate as it moved then
    wall_v = impact.velocity;
    u = b.velocity(wall_v);
  }
  const double k_n = b.inv_ma + b.inv_mb, normal_mass = 1 / k_n;
  const double k_t = k_n + b.ra.squaredNorm() * b.inv_ia + b.rb.squaredNorm() * b.inv_ib;
  const double inverse_k_t = 1 / k_t;
  const double approach = std::max(0.0, -u.dot(n));
  const double pn_c = approach * normal_mass;
  const double mu = c.material.mu;
  const Vec3 pt_c = mu > 0 ? coulomb(u, n, inverse_k_t, mu * pn_c, Vec3::Zero()) : Vec3::Zero();
  b.apply(pn_c * n + pt_c);
  if (restitutes(m, c.material, approach)) {
    const Vec3 u1 = b.velocity(wall_v);
    const double pn_r = std::max(0.0, (c.material.e * approach - u1.dot(n)) * normal_mass);
    const Vec3 pt_r = mu > 0 ? coulomb(u1, n, inverse_k_t, mu * (pn_c + pn_r), pt_c) : pt_c;
    b.apply(pn_r * n + (pt_r - pt_c));
  }
  const double separation = b.velocity(wall_v).dot(n);
  if (separation < -m.velocity_tolerance)
    ++report.unresolved;
  c.rebound = impact.tau * std::max(0.0, separation);
  return approach;
}

// A resting contact of a bead with a plate has no restitution phase (a rider's approach speed,
// at most (g + a0 (2 pi f)^2) dt, is below the threshold: NeighbourList::riders_allowed). With
// the normal n = side e_z and the lever arm r_a = -side (r + gap) e_z from the centre to the
// contact point on the plate's surface, K is diagonal: k_n = 1/m, k_t = 1/m + r_a^2 / I. The
// normal impulse brings the bead to the plate's vertical velocity; the tangential one stops the
// slip u_t = v_t + (w x r_a)_t, clipped to mu times the normal impulse; then the bead moves out
// of the plate along z by the gap, which leaves no overlap and no approach to report.
void solve_resting_contact(const Model& m, State& s, std::size_t bead, double side, double gap,
                           double wall_v) {
  const double inverse_mass = m.bead_inverse_mass, inverse_inertia = m.bead_inverse_inertia;
  const double mu = m.bead_wall.mu;
  Vec3& v = s.beads.velocity[bead];
  Vec3& w = s.beads.angular_velocity[bead];
  const double approach = plate_approach(side, wall_v, v.z());
  v.z() += side * approach;
  if (mu > 0 && approach > 0) {
    const double lever = -side * (m.bead_radius + gap); // r_a's z component
    const double slip_x = v.x() + w.y() * lever, slip_y = v.y() - w.x() * lever;
    const double k_t = inverse_mass + lever * lever * inverse_inertia;
    double px = -slip_x / k_t, py = -slip_y / k_t; // the impulse that sticks
    const double limit = mu * approach * m.bead_mass, size2 = px * px + py * py;
    if (size2 > limit * limit) {
      const double scale = limit / std::sqrt(size2);
      px *= scale;
      py *= scale;
    }
    v.x() += px * inverse_mass;
    v.y() += py * inverse_mass;
    w.x() -= lever * py * inverse_inertia; // (r_a x p) / I
    w.y() += lever * px * inverse_inertia;
  }
  s.beads.position[bead].z() -= side * gap;
}

void solve_resting_contacts(const Model& m, State& s, Spheres& spheres,
                            const std::vector<RestingContact>& resting, double wall_v) {
  for (const RestingContact& c : resting) {
    bring_bead_forward(spheres, s, std::size_t(c.bead));
    solve_resting_contact(m, s, std::size_t(c.bead), c.side, c.gap, wall_v);
  }
}

SolveReport solve_contacts(const Model& m, State& s, std::vector<Contact>& contacts,
                           const ContactOrder& order, const WallMotion& walls,
                           SolverWorkspace& ws) {
  const double wall_v = walls.velocity;
  SolveReport report;
  if (contacts.empty())
    return report;
  ws.approach_speed.resize(contacts.size());
  ws.local_index.resize(m.rod_count + m.bead_count, -1);
  ws.bodies.clear();
  ws.constraints.clear();
  ws.island_parent.resize(2 * contacts.size());
  for (std::size_t i = 0; i < ws.island_parent.size(); ++i)
    ws.island_parent[i] = int(i);
  for (std::size_t k = 0; k < order.index.size(); ++k) {
    const std::int32_t i = order.index[k];
    Contact& contact = contacts[std::size_t(i)];
    if (k < order.isolated) {
      if (!involves_rod(m, contact)) {
        ws.approach_speed[i] = solve_isolated_contact(m, s, contact, walls, report);
        report.sweeps = std::max(report.sweeps, 1);
        continue;
      }
      if (solve_lone_rod_contact(m, s, contact, walls, report, ws.approach_speed[i]))
        continue;
    }
    ws.constraints.push_back(make_constraint(m, s, contact, i, walls, ws));
    ws.approach_speed[i] = ws.constraints.back().approach_speed;
  }
  if (ws.constraints.empty())
    return report;
  for (auto& b : ws.bodies)
    b.island = find_root(ws.island_parent, b.island);
  order_by_island(ws);

  report.sweeps = std::max(report.sweeps, run_sweeps(m, s, ws, false));
  for (auto& b : ws.bodies) {
    b.v_compressed = b.v;
    b.w_compressed = b.w;
  }
  const bool any_impact = std::any_of(ws.constraints.begin(), ws.constraints.end(),
                                      [](const auto& c) { return c.restitution_target > 0; });
  if (any_impact) { // without one, phase 2 changed nothing and there is no energy to guard
    report.sweeps += run_sweeps(m, s, ws, true);
    report.energy_clamps = guard_energy(m, s, ws, wall_v);
  }
  report.coulomb_fallbacks = ws.lone_fallbacks;
  ws.lone_fallbacks = 0;

  for (const ContactConstraint& c : ws.constraints)
    record_outcome(m, bodies_of(ws, c), c, contacts[std::size_t(c.contact)], report);
  for (const auto& b : ws.bodies) {
    write_back(m, s, b);
    ws.local_index[b.body] = -1;
  }
  return report;
}

} // namespace rodbead
