// Rod-plate impacts at their own time; see rod_impacts.hpp.
#include "rod_impacts.hpp"

#include <algorithm>
#include <cmath>

#include "bodies.hpp"
#include "free_flight.hpp"
#include "neighbour_list.hpp"
#include "rod_plate_motion.hpp"

namespace rodbead {
namespace {

// Calls visit(p) for each sphere-plate pair p of a rod, in sphere order, the base's before the
// lid's.
template <class Visit> void for_each_sphere_plate(const Model& m, Visit visit) {
  for (int k = 0; k < int(m.rod.radius.size()); ++k)
    for (const double side : {1.0, -1.0})
      if (side > 0 || m.lid)
        visit(SpherePlate{k, side});
}

// Where a gap reaches zero: the time, and the gap's rate there (mm/s, negative approaching).
struct Root {
  double time, rate;
};

// The root in [t0, t1] of the gap, the rod flying from `rod` at t0, where g(t0) = g0 >= 0 >
// g(t1) = g1: safeguarded Newton, kept inside the sign bracket (bisection where it would leave
// it), stopped at |g| <= 1e-14 mm or a bracket of round-off width.
Root contact_time(const Model& m, const RodMotion& rod, double t0, double t1, double g0, double g1,
                  SpherePlate p) {
  double lo = t0, hi = t1;
  double t = t0 + (t1 - t0) * g0 / (g0 - g1);
  for (int iteration = 0; iteration < 60; ++iteration) {
    const RodMotion at = fly_rod(m, rod, t - t0);
    const double g = plate_gap(m, at, t, p), rate = plate_gap_rate(m, at, t, p);
    if (std::abs(g) <= 1e-14)
      return {t, rate};
    (g > 0 ? lo : hi) = t;
    if (hi - lo <= 1e-15 * t1)
      return {hi, rate};
    double next = rate < 0 ? t - g / rate : -1;
    if (!(next > lo && next < hi))
      next = 0.5 * (lo + hi);
    t = next;
  }
  return {hi, plate_gap_rate(m, fly_rod(m, rod, hi - t0), hi, p)};
}

// The rod's next impact in (t0, t1]: the earliest time at which a sphere that is clear of its
// plate at t0 reaches it approaching faster than the restitution threshold, if no sphere is in
// resting contact within the segment (on its plate at t0, or reaching it slower than the
// threshold). A segment with a resting contact is left to the solve at its end, where all of
// the rod's contacts are solved together, as the end-of-step solver solves those of a step: an
// impact solved on its own while another sphere rests would be a sequence of single impacts
// where the time-stepped limit has one simultaneous impact (with them, the lone rod's head-first
// cycle ran at 13-14 mm/s at every step down to 0.3125 us, against 12.4 for the time-stepped
// schemes, docs/ACCURACY.md (iv g)).
struct NextImpact {
  bool found = false;
  double time = 0;
};

NextImpact next_impact(const Model& m, const RodMotion& rod, double t0, double t1) {
  const RodMotion end = fly_rod(m, rod, t1 - t0);
  const BaseHeight base0{m.base_height(t0)}, base1{m.base_height(t1)};
  NextImpact next;
  bool resting = false;
  for_each_sphere_plate(m, [&](SpherePlate p) {
    const double g1 = resting ? 0 : plate_gap(m, end, base1, p);
    if (g1 >= 0)
      return;
    const double g0 = plate_gap(m, rod, base0, p);
    if (g0 < 0) {
      resting = true; // on its plate at the start
      return;
    }
    const Root root = contact_time(m, rod, t0, t1, g0, g1, p);
    if (!(-root.rate > m.restitution_threshold))
      resting = true; // reaching it too slowly for an impact
    else if (!next.found || root.time < next.time)
      next = {true, root.time};
  });
  return resting ? NextImpact{} : next;
}

// Sphere p.k of rod r (in state) touching its plate, the base at `base`, with surface gap `gap`.
Contact rod_plate_contact(const Model& m, const State& s, std::size_t r, SpherePlate p,
                          BaseHeight base, double gap) {
  const std::size_t per_rod = m.rod.radius.size();
  const Vec3 centre = sphere_centre(m, s, int(r), p.k);
  const double plate_z = base.z + (p.side > 0 ? 0 : m.gap);
  return plate_contact(p.side > 0, std::int32_t(r * per_rod + std::size_t(p.k)), std::int32_t(r),
                       centre.x(), centre.y(), plate_z, gap, m.rod_plate);
}

struct InTime {
  SolverWorkspace& solver;
  NoiseScratch& noise;
  ProjectionWorkspace& projection;
  RodImpactScratch& scratch;
  SolveReport& report;
};

void add(SolveReport& sum, State& s, const SolveReport& part) {
  sum.sweeps = std::max(sum.sweeps, part.sweeps);
  sum.unresolved += part.unresolved;
  sum.energy_clamps += part.energy_clamps;
  s.work.coulomb_fallbacks += part.coulomb_fallbacks;
}

// The contacts of rod r's pose in state, the base at `base`, in sphere order.
void add_plate_contacts(const Model& m, const State& s, std::size_t r, BaseHeight base,
                        std::vector<Contact>& out) {
  const RodMotion rod = rod_motion(s, r);
  for_each_sphere_plate(m, [&](SpherePlate p) {
    const double gap = plate_gap(m, rod, base, p);
    if (gap < 0)
      out.push_back(rod_plate_contact(m, s, r, p, base, gap));
  });
}

// The rod's contacts (rod in state) solved at time t, against the plates' velocity then, by the
// solver that solves a step's contacts, with the noise kick of the fastest impact.
void solve_at(const Model& m, State& s, double t, InTime& in) {
  std::vector<Contact>& contacts = in.scratch.one;
  ContactOrder& order = in.scratch.one_order;
  order.isolated = 0;
  order.index.resize(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i)
    order.index[i] = std::int32_t(i);
  add(in.report, s, solve_contacts(m, s, contacts, order, {t, m.base_velocity(t)}, in.solver));
  s.work.noise_draws += apply_plate_noise(m, s, contacts, in.solver.approach_speed, in.noise);
}

// The impact of rod r (in state) at time t, the earliest root of one of its sphere-plate gaps:
// that contact, with every other sphere-plate contact of the rod that is approaching and within
// kSimultaneousGap of closing then (landing at the same time to within round-off), solved
// together as one simultaneous impact.
void solve_impact(const Model& m, State& s, std::size_t r, double t, InTime& in) {
  const RodMotion rod = rod_motion(s, r);
  const BaseHeight base{m.base_height(t)};
  const PlateVelocity plate{m.base_velocity(t)};
  in.scratch.one.clear();
  for_each_sphere_plate(m, [&](SpherePlate p) {
    if (plate_gap(m, rod, base, p) <= kSimultaneousGap && plate_gap_rate(m, rod, plate, p) < 0)
      in.scratch.one.push_back(rod_plate_contact(m, s, r, p, base, 0.0));
  });
  solve_at(m, s, t, in);
  ++s.work.rod_impacts_in_time;
}

// The end of a sub-step at time t: the rod's contacts there (rod in state) solved together as at
// the end of a step (impacts found late to first order, wall_impact), and their overlap projected
// away, leaving late impacts' rebounds. Returns whether there was any.
bool rest_on_plates(const Model& m, State& s, std::size_t r, double t, InTime& in) {
  std::vector<Contact>& contacts = in.scratch.one;
  contacts.clear();
  const BaseHeight base{m.base_height(t)};
  add_plate_contacts(m, s, r, base, contacts);
  if (contacts.empty())
    return false;
  solve_at(m, s, t, in);
  in.report.overlap = std::max(in.report.overlap,
                               project_overlaps(m, s, contacts, in.scratch.one_order, base.z,
                                                base.z + m.gap, m.position_sweeps, in.projection));
  return true;
}

// Redoes rod r's step from its start (rod_impacts.hpp) in m.rod_plate_substeps sub-steps;
// returns whether anything was solved (otherwise the rod is left exactly as it was).
bool redo_step(const Model& m, State& s, std::size_t r, InTime& in) {
  const double t_end = s.time, t_start = double(s.step - 1) * m.dt;
  const int substeps = m.rod_plate_substeps;
  const RodMotion original = rod_motion(s, r);
  RodMotion rod = fly_rod(m, original, t_start - t_end);
  double t = t_start;
  int impacts = 0;
  bool changed = false;
  for (int j = 1; j <= substeps; ++j) {
    const double t_sub = j == substeps ? t_end : t_start + m.dt * j / substeps;
    while (impacts < kMaxImpactsPerStep) {
      const NextImpact next = next_impact(m, rod, t, t_sub);
      if (!next.found)
        break;
      set_rod_motion(s, r, fly_rod(m, rod, next.time - t));
      solve_impact(m, s, r, next.time, in);
      rod = rod_motion(s, r);
      t = next.time;
      ++impacts;
      changed = true;
    }
    rod = fly_rod(m, rod, t_sub - t);
    t = t_sub;
    if (j < substeps) {
      set_rod_motion(s, r, rod);
      changed |= rest_on_plates(m, s, r, t, in);
      rod = rod_motion(s, r);
    }
  }
  s.work.rod_impact_caps += impacts == kMaxImpactsPerStep;
  set_rod_motion(s, r, changed ? rod : original);
  return changed;
}

// How much a rod sphere's approach to a plate can change within one step (mm/s): the relative
// acceleration is at most gravity, the plate's peak acceleration and the sphere's rotational
// acceleration; for a torque-free symmetric top its centripetal and its precession parts are each
// at most |w|^2 |offset|.
double approach_change_bound(const Model& m, const RodMotion& rod) {
  const double reach = std::max(std::abs(m.rod.offset.front()), std::abs(m.rod.offset.back()));
  const double accel = m.gravity + m.amplitude * m.omega() * m.omega() +
                       2 * rod.angular_velocity.squaredNorm() * reach;
  return accel * m.dt * kBoundMargin;
}

} // namespace

void solve_rod_impacts_in_time(const Model& m, State& s, std::vector<Contact>& contacts,
                               ContactOrder& order, ContactScratch& contact_scratch,
                               SolverWorkspace& solver, NoiseScratch& noise,
                               ProjectionWorkspace& projection, RodImpactScratch& scratch,
                               SolveReport& report) {
  using Mark = RodImpactScratch::Mark;
  std::vector<Mark>& mark = scratch.mark;
  std::vector<int>& marked = scratch.marked;
  mark.resize(m.rod_count, Mark::none);
  marked.clear();
  auto set = [&](int body, Mark value) {
    if (body < 0 || !is_rod(m, body) || mark[std::size_t(body)] == Mark::other)
      return;
    if (mark[std::size_t(body)] == Mark::none)
      marked.push_back(body);
    if (value > mark[std::size_t(body)])
      mark[std::size_t(body)] = value;
  };
  const PlateVelocity plate{m.base_velocity(s.time)};
  for (const Contact& c : contacts) {
    if (c.kind != ContactKind::base && c.kind != ContactKind::lid) {
      set(c.body_a, Mark::other);
      set(c.body_b, Mark::other);
    } else if (is_rod(m, c.body_a)) {
      const int k = c.sphere_a - c.body_a * int(m.rod.radius.size());
      const SpherePlate p{k, c.kind == ContactKind::base ? 1.0 : -1.0};
      const RodMotion rod = rod_motion(s, std::size_t(c.body_a));
      const double approach = -plate_gap_rate(m, rod, plate, p);
      set(c.body_a, approach + approach_change_bound(m, rod) > m.restitution_threshold
                        ? Mark::impact
                        : Mark::resting);
    }
  }
  InTime in{solver, noise, projection, scratch, report};
  bool any = false;
  for (const int r : marked)
    if ((mark[std::size_t(r)] == Mark::impact ||
         (mark[std::size_t(r)] == Mark::resting && m.rod_plate_substeps > 1)) &&
        redo_step(m, s, std::size_t(r), in)) {
      mark[std::size_t(r)] = Mark::redone;
      any = true;
    }
  if (any) {
    scratch.kept.clear();
    for (const Contact& c : contacts)
      if (!is_rod(m, c.body_a) || mark[std::size_t(c.body_a)] != Mark::redone)
        scratch.kept.push_back(c);
    const BaseHeight base{m.base_height(s.time)};
    for (const int r : marked)
      if (mark[std::size_t(r)] == Mark::redone)
        add_plate_contacts(m, s, std::size_t(r), base, scratch.kept);
    contacts.swap(scratch.kept);
    order_contacts(m, contacts, order, contact_scratch);
  }
  for (const int r : marked)
    mark[std::size_t(r)] = Mark::none;
}

} // namespace rodbead
