// Narrow phase; see contacts.hpp. The lid test runs only with a lid, the lateral-wall tests only
// with a lateral boundary.
#include "contacts.hpp"
#include "plate_gaps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rodbead {
namespace {

Material plate_material(const Model& m, const Spheres& s, std::size_t i) {
  return s.is_rod_sphere(i) ? m.rod_plate : m.bead_wall;
}

Material side_material(const Model& m, const Spheres& s, std::size_t i) {
  return s.is_rod_sphere(i) ? m.rod_boundary : m.bead_wall;
}

Contact pair_contact(const Model& m, const Spheres& s, const SpherePair& p, const Centre& a,
                     double dx, double dy, double dz, double d2) {
  const double d = std::sqrt(d2);
  const Vec3 normal = d > 0 ? Vec3(dx / d, dy / d, dz / d) : Vec3::UnitZ();
  const double gap = d - p.reach;
  return {ContactKind::particle,
          p.first,
          p.second,
          s.body(p.first),
          s.body(p.second),
          normal,
          Vec3(a[0], a[1], a[2]) - normal * (s.radius(p.first) + 0.5 * gap),
          gap,
          m.particle_particle,
          Vec3(p.shift_x, p.shift_y, 0)};
}

// Centre-to-centre vector first - second of a pair and its squared length, with the first
// sphere's centre.
inline double pair_distance2(const Spheres& s, const SpherePair& p, Centre& a, double& dx,
                             double& dy, double& dz) {
  a = s.centre(p.first);
  const Centre b = s.centre(p.second);
  dx = a[0] - (b[0] + p.shift_x);
  dy = a[1] - (b[1] + p.shift_y);
  dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

// The rider allowance of pair p (mm per step, neighbour_list.hpp): a rider's velocity changes
// along z by far more than in the plane, and two spheres between the plates are never farther
// apart in height than the pair's vertical room allows, so only that share of the vertical change
// can close the pair.
double rider_allowance(const NeighbourList& list, const SpherePair& p) {
  const double share = std::min(1.0, std::max(0.0, list.pair_height_room - p.reach) / p.reach);
  return share * list.rider_vertical_allowance + list.rider_friction_allowance_per_step;
}

// Tests pair `index` at step `now`: records a contact if it overlaps, keeps the test (step, gap,
// closing per step) in the list; returns the steps until its next test. The closing is a bound
// on how fast the centre distance |r| can shrink while both bodies fly freely: r = r0 + (v_a -
// v_b) t plus the spheres' turns about their bodies' centres, at most (swing_a + swing_b) t, and
// |r0 + v t| >= |r0| + (r0 . v / |r0|) t since the norm is convex. So only the radial part of
// the bodies' relative velocity counts, and a separating pair of beads cannot close at all.
std::int64_t test_pair(const Model& m, const Spheres& s, NeighbourList& list, std::int32_t index,
                       std::int64_t now, std::vector<Contact>& out) {
  const SpherePair& p = list.pairs[index];
  Centre a;
  double dx, dy, dz;
  const double d2 = pair_distance2(s, p, a, dx, dy, dz);
  NeighbourList::PairTest& record = list.pair_test[index];
  if (d2 < p.reach * p.reach) {
    out.push_back(pair_contact(m, s, p, a, dx, dy, dz, d2));
    record = {now, -1.0, 0.0};
    return 1;
  }
  const double d = std::sqrt(d2);
  const Vec3 v = s.body_velocity(p.first) - s.body_velocity(p.second);
  const double approach = -(dx * v.x() + dy * v.y() + dz * v.z()) / d;
  const int riding = (list.riding[std::size_t(s.body(p.first))] != 0) +
                     (list.riding[std::size_t(s.body(p.second))] != 0);
  const int rods = s.is_rod_sphere(std::size_t(p.first)) + s.is_rod_sphere(std::size_t(p.second));
  const double closing =
      (std::max(approach, 0.0) + s.swing(p.first) + s.swing(p.second)) * m.dt * kBoundMargin +
      kRoundoff + (riding ? riding * rider_allowance(list, p) : 0.0) + rods * list.rod_allowance;
  const double gap = d - p.reach - rods * list.rod_jump_allowance;
  record = {now, gap, closing};
  return steps_to_close(gap, closing);
}

// Sphere i (centre c) touching the base or the lid at `plate_z` with surface gap `gap` < 0.
Contact sphere_plate_contact(const Model& m, const Spheres& s, std::size_t i, bool base,
                             const Centre& c, double plate_z, double gap) {
  return plate_contact(base, std::int32_t(i), s.body(i), c[0], c[1], plate_z, gap,
                       plate_material(m, s, i));
}

struct WallBounds {
  double base_z, lid_z;
  double plate_velocity; // the plates' vertical velocity now (mm/s)
  double plate_accel;    // the largest |acceleration| of the plates (mm/s^2)
  double gravity;        // mm/s^2
};

// Surface gaps (mm) of a sphere with centre height z and radius r to the plates (plate_gaps.hpp).
// Every plate test of the narrow phase takes them from here, so that a rider's gap and the same
// bead's gap from the wheel are the same number.
PlateGaps plate_gaps(const Model& m, const WallBounds& w, double z, double r) {
  return plate_gaps(m, w.base_z, w.lid_z, z, r);
}

// Steps until a plate gap g >= 0 can close, from g(t) >= g + rate t - accel t^2 / 2 (mm/s and
// mm/s^2, rate > 0 opening), with the bounds' margins and the positions' round-off per step.
std::int64_t plate_wait(const Model& m, double gap, double rate, double accel) {
  const double rate_per_step = (rate - std::abs(rate) * (kBoundMargin - 1)) * m.dt - kRoundoff;
  return steps_to_reach(gap, rate_per_step, std::max(accel, 0.0) * m.dt * m.dt * kBoundMargin);
}

// Tests bead sphere i (centre c) against the base and the lid; returns the steps until its next
// plate test (1 when touching). A lone plate contact (no pair contact in `in_pair_contact`, one
// plate, no lateral wall) goes to `lone` (when given), any other to `out`.
std::int64_t test_bead_plates(const Model& m, const Spheres& s, std::size_t i, const Centre& c,
                              const WallBounds& w, std::vector<Contact>& out,
                              std::vector<Contact>* lone,
                              const std::vector<char>* in_pair_contact) {
  const auto [below, above] = plate_gaps(m, w, c[2], s.bead_radius);
  std::vector<Contact>& plates = lone && m.periodic() &&
                                         !(*in_pair_contact)[std::size_t(s.body(i))] &&
                                         !(below < 0 && above < 0)
                                     ? *lone
                                     : out;
  bool touching = false;
  if (below < 0) {
    plates.push_back(sphere_plate_contact(m, s, i, true, c, w.base_z, below));
    touching = true;
  }
  if (above < 0) {
    plates.push_back(sphere_plate_contact(m, s, i, false, c, w.lid_z, above));
    touching = true;
  }
  if (touching)
    return 1;
  // Below: g'' = -gravity - (plate acceleration); above, the lid accelerates the same way and
  // gravity opens the gap. The bead's vertical velocity u and the plates' velocity enter with
  // their signs.
  const double u = s.bead_vertical_velocity(i);
  std::int64_t wait = plate_wait(m, below, u - w.plate_velocity, w.gravity + w.plate_accel);
  if (m.lid)
    wait = std::min(wait, plate_wait(m, above, w.plate_velocity - u, w.plate_accel - w.gravity));
  return wait;
}

// With solver.rod_plate_window tau > 0: the spheres of rod `rod` not yet on a plate that one of
// its spheres penetrates (`base`, `lid`) but that would reach it within tau at their present
// approach (0 <= gap < tau u), as contacts now.
void rod_plate_window_contacts(const Model& m, const Spheres& s, std::size_t rod,
                               const WallBounds& w, bool base, bool lid,
                               std::vector<Contact>& out) {
  const double tau = m.rod_plate_window;
  const Vec3 &v = s.rod_velocity[rod],
             axis_rate = s.rod_angular_velocity[rod].cross(s.rod_axis[rod]);
  for (std::size_t k = 0; k < s.per_rod; ++k) {
    const Centre c = s.rod_sphere_centre(rod, k);
    const auto [below, above] = plate_gaps(m, w, c[2], s.rod_radius[rod * s.per_rod + k]);
    const double u = v.z() + s.rod_signed_offset[k] * axis_rate.z() - w.plate_velocity;
    if (base && below >= 0 && below < -tau * u)
      out.push_back(sphere_plate_contact(m, s, rod * s.per_rod + k, true, c, w.base_z, below));
    if (lid && above >= 0 && above < tau * u)
      out.push_back(sphere_plate_contact(m, s, rod * s.per_rod + k, false, c, w.lid_z, above));
  }
}

// The plate contacts of every sphere of rod `rod`.
void rod_plate_contacts(const Model& m, const Spheres& s, std::size_t rod, const WallBounds& w,
                        std::vector<Contact>& out) {
  bool base = false, lid = false;
  for (std::size_t k = 0; k < s.per_rod; ++k) {
    const Centre c = s.rod_sphere_centre(rod, k);
    const auto [below, above] = plate_gaps(m, w, c[2], s.rod_radius[rod * s.per_rod + k]);
    if (below < 0)
      out.push_back(sphere_plate_contact(m, s, rod * s.per_rod + k, true, c, w.base_z, below));
    if (above < 0)
      out.push_back(sphere_plate_contact(m, s, rod * s.per_rod + k, false, c, w.lid_z, above));
    base |= below < 0;
    lid |= above < 0;
  }
  if (m.rod_plate_window > 0 && (base || lid))
    rod_plate_window_contacts(m, s, rod, w, base, lid, out);
}

// Tests every rod against the base and the lid, at every step: a rod's spheres are all within a
// few tenths of a millimetre of a plate, and testing them, rod by rod, costs less than scheduling
// them. A rod is skipped when its lowest sphere bottom and highest sphere top, taken over the
// spheres that can be extreme (Spheres::rod_extremes: one per radius for each, chosen by the sign
// of a_z), are clear of both plates by more than kRoundoff.
void test_rod_plates(const Model& m, const Spheres& s, const WallBounds& w,
                     std::vector<Contact>& out) {
  const double lid_z = m.lid ? w.lid_z : std::numeric_limits<double>::infinity();
  const Spheres::RodExtremes& e = s.rod_extremes;
  const double* radius = e.radius.data();
  const std::size_t radii = e.radius.size();
  for (std::size_t rod = 0; rod < s.rod_count; ++rod) {
    const double z = s.rod_position[rod].z(), a_z = s.rod_axis[rod].z();
    const double* down = (a_z >= 0 ? e.least_offset : e.greatest_offset).data();
    const double* up = (a_z >= 0 ? e.greatest_offset : e.least_offset).data();
    double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
    for (std::size_t k = 0; k < radii; ++k) { // heights as rod_sphere_centre's
      lowest = std::min(lowest, z + down[k] * a_z - radius[k]);
      highest = std::max(highest, z + up[k] * a_z + radius[k]);
    }
    if (lowest - w.base_z >= kRoundoff && lid_z - highest >= kRoundoff)
      continue;
    rod_plate_contacts(m, s, rod, w, out);
  }
}

// Tests sphere i against the walls the wheel schedules: the base and the lid for a bead (a rod's
// spheres have test_rod_plates), the lateral wall the scene has for any sphere; returns the
// steps until its next test. Plate contacts go as in test_bead_plates.
std::int64_t test_walls(const Model& m, const Spheres& s, std::size_t i, const WallBounds& w,
                        std::vector<Contact>& out, std::vector<Contact>* lone = nullptr,
                        const std::vector<char>* in_pair_contact = nullptr) {
  const Centre c = s.centre(i);
  const double r = s.radius(i);
  const std::int32_t id = std::int32_t(i), body = s.body(i);
  bool touching = false;
  std::int64_t wait = TimingWheel::kHorizon;
  if (!s.is_rod_sphere(i))
    wait = test_bead_plates(m, s, i, c, w, out, lone, in_pair_contact);
  if (!m.periodic()) {
    const Vec3 v = s.body_velocity(i);
    const double swing = s.swing(i);
    const double mid = 0.5 * m.box_length;
    const double rx = c[0] - mid, ry = c[1] - mid, rho = std::hypot(rx, ry);
    const Vec3 radial = rho > 0 ? Vec3(rx / rho, ry / rho, 0) : Vec3::UnitX();
    double lateral = m.boundary_outer_radius - rho - r;
    if (lateral < 0) {
      out.push_back({ContactKind::outer_wall, id, -1, body, -1, -radial,
                     Vec3(mid, mid, c[2]) + radial * m.boundary_outer_radius, lateral,
                     side_material(m, s, i), Vec3::Zero()});
      touching = true;
    }
    if (m.boundary == LateralBoundary::annulus) {
      const double inner = rho - m.boundary_inner_radius - r;
      if (inner < 0) {
        out.push_back({ContactKind::inner_wall, id, -1, body, -1, radial,
                       Vec3(mid, mid, c[2]) + radial * m.boundary_inner_radius, inner,
                       side_material(m, s, i), Vec3::Zero()});
        touching = true;
      }
      lateral = std::min(lateral, inner);
    }
    const double horizontal = (planar_length(v.x(), v.y()) + swing) * m.dt * kBoundMargin;
    wait = std::min(wait, steps_to_close(lateral, horizontal + kRoundoff));
  }
  return touching ? 1 : wait;
}

// The riders' plate tests (neighbour_list.hpp): a rider still touching its plate, and nothing
// else, gives a resting contact; one that has lifted off or touches a sphere leaves the riders
// and is tested from the wheel at this step. Returns the number tested.
std::uint64_t test_riders(const Model& m, const Spheres& s, NeighbourList& list,
                          const WallBounds& w, std::int64_t now, const std::vector<char>& paired,
                          std::vector<RestingContact>& resting) {
  std::size_t kept = 0;
  const std::size_t count = list.riders.size();
  for (std::size_t k = 0; k < count; ++k) {
    if (k + TimingWheel::kAhead < count)
      s.prefetch(std::size_t(list.riders[k + TimingWheel::kAhead]));
    const std::int32_t i = list.riders[k];
    const std::int32_t body = s.body(std::size_t(i));
    const PlateGaps gaps = plate_gaps(m, w, s.centre(std::size_t(i))[2], s.bead_radius);
    const std::int8_t side = list.riding[std::size_t(body)];
    const double gap = side > 0 ? gaps.below : gaps.above;
    if (paired[std::size_t(body)] || !(gap < 0)) {
      list.riding[std::size_t(body)] = 0;
      list.wall_schedule.bring_forward(i, now);
      continue;
    }
    resting.push_back({std::int32_t(std::size_t(i) - s.rod_spheres), side, gap});
    list.riders[kept++] = i;
  }
  const std::uint64_t tested = list.riders.size();
  list.riders.resize(kept);
  return tested;
}

// Model::check_schedule: tests every listed pair and every sphere's walls, and counts the
// contacts the schedule did not find, and the spheres that moved farther in the plane since the
// list's build than the drift bound says (the list could then miss a pair).
std::uint64_t schedule_misses(const Model& m, const Spheres& s, const NeighbourList& list,
                              const WallBounds& w, std::size_t found) {
  std::uint64_t misses = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Centre c = s.centre(i);
    const double moved =
        std::hypot(c[0] - list.check_anchor[2 * i], c[1] - list.check_anchor[2 * i + 1]);
    misses += moved > list.drift + kRoundoff;
  }
  std::vector<Contact> all;
  for (const SpherePair& p : list.pairs) {
    Centre a;
    double dx, dy, dz;
    const double d2 = pair_distance2(s, p, a, dx, dy, dz);
    if (d2 < p.reach * p.reach)
      all.push_back(pair_contact(m, s, p, a, dx, dy, dz, d2));
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    test_walls(m, s, i, w, all);
  for (std::size_t rod = 0; rod < s.rod_count; ++rod) // every sphere, not only the extremes
    rod_plate_contacts(m, s, rod, w, all);
  const std::size_t total = all.size();
  return misses + (total > found ? total - found : 0);
}

} // namespace

Contact plate_contact(bool base, std::int32_t sphere, std::int32_t body, double x, double y,
                      double plate_z, double gap, const Material& material) {
  return {base ? ContactKind::base : ContactKind::lid,
          sphere,
          -1,
          body,
          -1,
          base ? Vec3(Vec3::UnitZ()) : Vec3(-Vec3::UnitZ()),
          Vec3(x, y, plate_z),
          gap,
          material,
          Vec3::Zero()};
}

// Isolated contacts first (as found), then the others by (part, first sphere, kind, second
// sphere), where the parts are sphere pairs, plates, lateral walls. An isolated contact's bodies
// (one or two) have this one contact.
void order_contacts(const Model& m, const std::vector<Contact>& contacts, ContactOrder& order,
                    ContactScratch& scratch) {
  std::vector<int>& count = scratch.contacts_of_body;
  count.resize(m.rod_count + m.bead_count, 0);
  for (const Contact& c : contacts) {
    ++count[c.body_a];
    if (c.body_b >= 0)
      ++count[c.body_b];
  }
  auto lone = [&](int body) { return count[body] == 1; };
  order.index.clear();
  scratch.keys.clear();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (lone(c.body_a) && (c.body_b < 0 || lone(c.body_b))) {
      order.index.push_back(std::int32_t(i));
      continue;
    }
    const std::uint64_t part = c.kind == ContactKind::particle                             ? 0
                               : c.kind == ContactKind::base || c.kind == ContactKind::lid ? 1
                                                                                           : 2;
    scratch.keys.push_back({part << 60 | std::uint64_t(c.sphere_a) << 3 | std::uint64_t(c.kind),
                            std::uint32_t(c.sphere_b + 1), std::int32_t(i)});
  }
  order.isolated = order.index.size();
  std::sort(scratch.keys.begin(), scratch.keys.end(), [](const auto& a, const auto& b) {
    return a.major != b.major ? a.major < b.major : a.minor < b.minor;
  });
  for (const auto& key : scratch.keys)
    order.index.push_back(key.index);
  for (const Contact& c : contacts) {
    count[c.body_a] = 0;
    if (c.body_b >= 0)
      count[c.body_b] = 0;
  }
}

void find_contacts(const Model& m, const Spheres& s, NeighbourList& list, double base_z,
                   double lid_z, std::int64_t now, std::vector<Contact>& contacts,
                   std::vector<Contact>& lone_plate, std::vector<RestingContact>& resting,
                   ContactOrder& order, ContactScratch& scratch, ContactCounts& counts) {
  contacts.clear();
  lone_plate.clear();
  resting.clear();
  counts.pair_checks += list.pair_schedule.for_due(
      now, [&](std::int32_t p) { return test_pair(m, s, list, p, now, contacts); },
      [&](std::int32_t p) {
        __builtin_prefetch(&list.pairs[std::size_t(p)]);
        __builtin_prefetch(&list.pair_test[std::size_t(p)]);
      });
  std::vector<char>& paired = scratch.in_pair_contact;
  paired.resize(m.rod_count + m.bead_count, 0);
  for (const Contact& c : contacts)
    paired[c.body_a] = paired[c.body_b] = 1;
  const WallBounds w{base_z, lid_z, m.base_velocity(double(now) * m.dt),
                     m.amplitude * m.omega() * m.omega(), m.gravity};
  const std::size_t pairs = contacts.size();
  test_rod_plates(m, s, w, contacts);
  const std::uint64_t ridden = test_riders(m, s, list, w, now, paired, resting);
  std::uint64_t bead_tests = ridden;
  const std::uint64_t wall_tests = list.wall_schedule.for_due(
      now,
      [&](std::int32_t i) {
        bead_tests += !s.is_rod_sphere(std::size_t(i));
        return test_walls(m, s, std::size_t(i), w, contacts, &lone_plate, &paired);
      },
      [&](std::int32_t i) { s.prefetch(std::size_t(i)); });
  for (std::size_t i = 0; i < pairs; ++i)
    paired[contacts[i].body_a] = paired[contacts[i].body_b] = 0;
  // A plate penetrated deeper than the rods' tilt bound allows: the drift bound may not hold,
  // so the list is rebuilt at the next step.
  auto too_deep = [&](const Contact& c) {
    return c.kind != ContactKind::outer_wall && c.kind != ContactKind::inner_wall &&
           c.gap < -s.tilt_tolerance;
  };
  for (std::size_t i = pairs; i < contacts.size(); ++i)
    list.stale |= too_deep(contacts[i]);
  for (const Contact& c : lone_plate)
    list.stale |= too_deep(c);
  for (const RestingContact& c : resting)
    list.stale |= c.gap < -s.tilt_tolerance;
  // Plate tests: the beads' and one per rod; lateral-wall tests: every sphere's from the wheel.
  const std::uint64_t plate_tests = bead_tests + s.rod_count;
  counts.plate_checks += plate_tests;
  if (m.lid)
    counts.lid_checks += plate_tests;
  if (!m.periodic())
    counts.boundary_checks += wall_tests;
  if (m.check_schedule)
    counts.schedule_misses +=
        schedule_misses(m, s, list, w, contacts.size() + lone_plate.size() + resting.size());
  order_contacts(m, contacts, order, scratch);
}

} // namespace rodbead
