// Overlap projection (Box2D's nonlinear position pass, without its velocity bias): after the
// velocities are resolved, any remaining overlap is removed by moving the bodies along the
// contact normal, shared in proportion to their generalised inverse mass
//     w = m_a^-1 + (r_a x n).I_a^-1 (r_a x n) + (same for b),
// with the correction d = -gap / w applied as a translation m^-1 d n and a rotation
// I^-1 (r x n) d of each body. Only positions move, so kinetic energy is unchanged; the
// potential energy gained is m g times the overlap removed, of order g dt^2 per step.
// Sweeps run until every overlap is below 1e-10 mm or the cap (solver.position_sweeps). In an
// island with a rod: first Jacobi sweeps (every correction from the same configuration, each
// body moved by the mean of its own), for up to half the cap, then Gauss-Seidel sweeps of
// alternating direction. Why both: a sequential pass over a rod's simultaneous plate contacts
// tilts it towards the end visited first, and that tilt, repeated every step, made a fore-aft
// symmetric rod creep along its axis at 0.1-0.2 mm/s; Jacobi sweeps are free of order, but the
// mean under-corrects a body with several independent overlaps (a rod against a wall and a
// bead). The Gauss-Seidel sweeps then finish what is left, which is small, so their bias is too.
// An island of beads alone has no orientation to tilt: it takes Gauss-Seidel sweeps from the
// start: in the flock (2.5 us) its islands took 10.8 sweeps on average, the last one finding
// nothing to move, with Jacobi's first and take 4.8 without (Jacobi's mean under-corrects a bead
// with two overlaps, a plate and a neighbour, by half at each sweep).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "bodies.hpp"
#include "contact_solver.hpp"
#include "islands.hpp"

namespace rodbead {
namespace {

// Index within its rod of sphere `sphere` of body `body` (0 for a bead).
int sphere_in_rod(const Model& m, int body, int sphere) {
  return is_rod(m, body) ? sphere - body * int(m.rod.radius.size()) : 0;
}

double sphere_radius(const Model& m, int body, int sphere) {
  return is_rod(m, body) ? m.rod.radius[sphere_in_rod(m, body, sphere)] : m.bead_radius;
}

struct Geometry {
  double gap;
  Vec3 n, point;
};

Geometry current_geometry(const Model& m, const State& s, const Contact& c, double base_z,
                          double lid_z) {
  const Vec3 ca = sphere_centre(m, s, c.body_a, sphere_in_rod(m, c.body_a, c.sphere_a));
  const double ra = sphere_radius(m, c.body_a, c.sphere_a);
  const double mid = 0.5 * m.box_length;
  switch (c.kind) {
  case ContactKind::base:
    return {ca.z() - ra - base_z, Vec3::UnitZ(), ca - ra * Vec3::UnitZ()};
  case ContactKind::lid:
    return {lid_z - ca.z() - ra, -Vec3::UnitZ(), ca + ra * Vec3::UnitZ()};
  case ContactKind::outer_wall:
  case ContactKind::inner_wall: {
    Vec3 radial(ca.x() - mid, ca.y() - mid, 0);
    const double rho = radial.norm();
    radial = rho > 0 ? Vec3(radial / rho) : Vec3(Vec3::UnitX());
    if (c.kind == ContactKind::outer_wall)
      return {m.boundary_outer_radius - rho - ra, -radial, ca + ra * radial};
    return {rho - m.boundary_inner_radius - ra, radial, ca - ra * radial};
  }
  case ContactKind::particle:
    break;
  }
  const Vec3 cb = sphere_centre(m, s, c.body_b, sphere_in_rod(m, c.body_b, c.sphere_b)) + c.shift_b;
  const double rb = sphere_radius(m, c.body_b, c.sphere_b);
  Vec3 d = ca - cb;
  const double dist = d.norm();
  const Vec3 n = dist > 0 ? Vec3(d / dist) : Vec3(Vec3::UnitZ());
  const double gap = dist - ra - rb;
  return {gap, n, ca - n * (ra + 0.5 * gap)};
}

double generalised_inverse_mass(const Model& m, const State& s, int body, const Vec3& r,
                                const Vec3& n) {
  const Vec3 rn = r.cross(n);
  const double rotation = is_rod(m, body) ? rn.dot(rod_inverse_inertia(m, s.rods.axis[body]) * rn)
                                          : 0.0; // through a sphere's centre: no torque
  return 1 / body_mass(m, body) + rotation;
}

double smaller_diameter(const Model& m, const Contact& c) {
  const double ra = sphere_radius(m, c.body_a, c.sphere_a);
  if (c.body_b < 0)
    return 2 * ra;
  return 2 * std::min(ra, sphere_radius(m, c.body_b, c.sphere_b));
}

int slot(ProjectionWorkspace& ws, int body) {
  if (ws.local_index[body] < 0) {
    ws.local_index[body] = int(ws.bodies.size());
    ws.bodies.push_back(body);
    ws.correction.push_back({});
  }
  return ws.local_index[body];
}

void accumulate(const Model& m, const State& s, ProjectionWorkspace& ws, int body, const Vec3& r,
                const Vec3& push) {
  ProjectionWorkspace::Correction& c = ws.correction[slot(ws, body)];
  c.translation += push / body_mass(m, body);
  if (is_rod(m, body))
    c.rotation += rod_inverse_inertia(m, s.rods.axis[body]) * r.cross(push);
  c.contacts += 1;
}

// Moves each of `bodies` (slots) by the mean of its accumulated corrections, and clears them.
void apply_corrections(const Model& m, State& s, ProjectionWorkspace& ws, const int* bodies,
                       std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) {
    ProjectionWorkspace::Correction& c = ws.correction[std::size_t(bodies[k])];
    if (c.contacts == 0)
      continue;
    const int body = ws.bodies[std::size_t(bodies[k])];
    body_position(m, s, body) += c.translation / c.contacts;
    if (is_rod(m, body)) {
      Vec3& axis = s.rods.axis[body];
      axis = (axis + (c.rotation / c.contacts).cross(axis)).normalized();
    }
    c = {};
  }
}

void move_body(const Model& m, State& s, int body, const Vec3& r, const Vec3& push) {
  body_position(m, s, body) += push / body_mass(m, body);
  if (!is_rod(m, body))
    return; // a sphere's orientation does not enter its geometry
  Vec3& axis = s.rods.axis[body];
  axis = (axis + (rod_inverse_inertia(m, axis) * r.cross(push)).cross(axis)).normalized();
}

constexpr double kResolved = 1e-10; // mm: overlap below this counts as removed

// The correction that removes one contact's overlap, as a push on body a (and -push on b at rb).
struct Push {
  bool needed;
  Vec3 ra, rb, push;
};

Push contact_push(const Model& m, const State& s, const Contact& c, double base_z, double lid_z) {
  const Geometry g = current_geometry(m, s, c, base_z, lid_z);
  const double gap = g.gap - c.rebound; // a late-found impact leaves its rebound (wall_impact)
  if (gap >= -kResolved)
    return {false, {}, {}, {}};
  const Vec3 ra = g.point - body_position(m, s, c.body_a);
  double w = generalised_inverse_mass(m, s, c.body_a, ra, g.n);
  Vec3 rb = Vec3::Zero();
  if (c.body_b >= 0) {
    rb = g.point - (body_position(m, s, c.body_b) + c.shift_b);
    w += generalised_inverse_mass(m, s, c.body_b, rb, g.n);
  }
  return {true, ra, rb, (-gap / w) * g.n};
}

using Island = ProjectionWorkspace::Island;

// One Jacobi sweep over an island's contacts: every correction from the same configuration, each
// body moved by the mean of its own. Returns false if nothing overlapped.
bool jacobi_sweep(const Model& m, State& s, const std::vector<Contact>& contacts,
                  const Island& island, double base_z, double lid_z, ProjectionWorkspace& ws) {
  bool moved = false;
  for (std::size_t k = 0; k < island.contact_count; ++k) {
    const Contact& c = contacts[std::size_t(ws.island_contacts[island.first_contact + k])];
    const Push p = contact_push(m, s, c, base_z, lid_z);
    if (!p.needed)
      continue;
    moved = true;
    accumulate(m, s, ws, c.body_a, p.ra, p.push);
    if (c.body_b >= 0)
      accumulate(m, s, ws, c.body_b, p.rb, -p.push);
  }
  apply_corrections(m, s, ws, ws.island_bodies.data() + island.first_body, island.body_count);
  return moved;
}

// Moves the contact's bodies apart by push `p` (body a by p.push at p.ra, b by the opposite at
// p.rb).
void push_apart(const Model& m, State& s, const Contact& c, const Push& p) {
  move_body(m, s, c.body_a, p.ra, p.push);
  if (c.body_b >= 0)
    move_body(m, s, c.body_b, p.rb, -p.push);
}

// One Gauss-Seidel sweep over an island's contacts in the given direction. Returns false if
// nothing overlapped.
bool gauss_seidel_sweep(const Model& m, State& s, const std::vector<Contact>& contacts,
                        const Island& island, double base_z, double lid_z, bool forward,
                        const ProjectionWorkspace& ws) {
  bool moved = false;
  const std::size_t n = island.contact_count;
  for (std::size_t i = 0; i < n; ++i) {
    const Contact& c =
        contacts[std::size_t(ws.island_contacts[island.first_contact + (forward ? i : n - 1 - i)])];
    const Push p = contact_push(m, s, c, base_z, lid_z);
    if (!p.needed)
      continue;
    moved = true;
    push_apart(m, s, c, p);
  }
  return moved;
}

// The general contacts (after the isolated ones in `order`) grouped into islands, bodies linked
// by contacts, each island's contacts in contact order. Islands share no body, so each is swept
// to its own convergence: the result is that of sweeping all contacts together (a resolved
// contact moves nothing), without evaluating the resolved islands' contacts again.
const std::vector<Island>& group_islands(const std::vector<Contact>& contacts,
                                         const ContactOrder& order, ProjectionWorkspace& ws) {
  for (std::size_t k = order.isolated; k < order.index.size(); ++k) {
    const Contact& c = contacts[std::size_t(order.index[k])];
    slot(ws, c.body_a);
    if (c.body_b >= 0)
      slot(ws, c.body_b);
  }
  ws.parent.resize(ws.bodies.size());
  std::iota(ws.parent.begin(), ws.parent.end(), 0);
  for (std::size_t k = order.isolated; k < order.index.size(); ++k) {
    const Contact& c = contacts[std::size_t(order.index[k])];
    if (c.body_b >= 0)
      join_islands(ws.parent, ws.local_index[c.body_a], ws.local_index[c.body_b]);
  }
  // Counting sorts by root slot: contacts in contact order, bodies in slot order.
  const std::size_t slots = ws.bodies.size();
  ws.contact_start.assign(slots + 1, 0);
  ws.body_start.assign(slots + 1, 0);
  for (std::size_t k = order.isolated; k < order.index.size(); ++k)
    ++ws.contact_start[std::size_t(find_root(
                           ws.parent,
                           ws.local_index[contacts[std::size_t(order.index[k])].body_a])) +
                       1];
  for (std::size_t i = 0; i < slots; ++i)
    ++ws.body_start[std::size_t(find_root(ws.parent, int(i))) + 1];
  std::partial_sum(ws.contact_start.begin(), ws.contact_start.end(), ws.contact_start.begin());
  std::partial_sum(ws.body_start.begin(), ws.body_start.end(), ws.body_start.begin());
  ws.islands.clear();
  for (std::size_t i = 0; i < slots; ++i)
    if (ws.parent[i] == int(i))
      ws.islands.push_back({ws.contact_start[i], ws.contact_start[i + 1] - ws.contact_start[i],
                            ws.body_start[i], ws.body_start[i + 1] - ws.body_start[i]});
  ws.island_contacts.resize(order.index.size() - order.isolated);
  ws.island_bodies.resize(slots);
  for (std::size_t k = order.isolated; k < order.index.size(); ++k) {
    const std::int32_t index = order.index[k];
    const int root = find_root(ws.parent, ws.local_index[contacts[std::size_t(index)].body_a]);
    ws.island_contacts[ws.contact_start[std::size_t(root)]++] = index;
  }
  for (std::size_t i = 0; i < slots; ++i)
    ws.island_bodies[ws.body_start[std::size_t(find_root(ws.parent, int(i)))]++] = int(i);
  return ws.islands;
}

// An isolated contact with a rod: the sweeps of project_overlaps for an island of this one
// contact (a Jacobi sweep moves each body by its one correction, as a Gauss-Seidel sweep does),
// without the islands' bookkeeping. The rod turns with its move, so a move removes the overlap
// only to first order, and the sweeps go on until none is left (or the cap).
double project_lone_rod_contact(const Model& m, State& s, const Contact& c, double base_z,
                                double lid_z, int sweeps) {
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    const Push p = contact_push(m, s, c, base_z, lid_z);
    if (!p.needed)
      break;
    push_apart(m, s, c, p);
  }
  return -current_geometry(m, s, c, base_z, lid_z).gap / smaller_diameter(m, c);
}

} // namespace

double project_isolated_contact(const Model& m, State& s, const Contact& c, double base_z,
                                double lid_z) {
  // A sphere's move has no rotational part, so its generalised inverse mass is 1 / m: a bead
  // on a wall moves by the whole overlap, two beads by half of it each.
  if (c.kind == ContactKind::base || c.kind == ContactKind::lid) {
    // Nothing has moved the bead since the contact was found: its gap is still c.gap, and the
    // move is along z only.
    if (c.gap - c.rebound < -kResolved)
      body_position(m, s, c.body_a).z() -= (c.gap - c.rebound) * c.normal.z();
  } else {
    const Geometry g = current_geometry(m, s, c, base_z, lid_z);
    if (g.gap < -kResolved) {
      const Vec3 move = (c.body_b >= 0 ? -0.5 * g.gap : -g.gap) * g.n;
      body_position(m, s, c.body_a) += move;
      if (c.body_b >= 0)
        body_position(m, s, c.body_b) -= move;
    }
  }
  return -current_geometry(m, s, c, base_z, lid_z).gap / smaller_diameter(m, c);
}

double project_overlaps(const Model& m, State& s, const std::vector<Contact>& contacts,
                        const ContactOrder& order, double base_z, double lid_z, int sweeps,
                        ProjectionWorkspace& ws) {
  // An isolated contact shares no body with any other: one move removes a sphere pair's exactly.
  double worst = 0;
  for (std::size_t k = 0; k < order.isolated; ++k) {
    const Contact& c = contacts[std::size_t(order.index[k])];
    worst = std::max(worst, involves_rod(m, c)
                                ? project_lone_rod_contact(m, s, c, base_z, lid_z, sweeps)
                                : project_isolated_contact(m, s, c, base_z, lid_z));
  }
  ws.local_index.resize(m.rod_count + m.bead_count, -1);
  for (const Island& island : group_islands(contacts, order, ws)) {
    bool moved = true;
    int sweep = 0;
    const int* body = ws.island_bodies.data() + island.first_body;
    const bool has_rod = std::any_of(body, body + island.body_count,
                                     [&](int slot) { return is_rod(m, ws.bodies[slot]); });
    for (; has_rod && sweep < sweeps / 2 && moved; ++sweep)
      moved = jacobi_sweep(m, s, contacts, island, base_z, lid_z, ws);
    for (; sweep < sweeps && moved; ++sweep)
      moved = gauss_seidel_sweep(m, s, contacts, island, base_z, lid_z, sweep % 2 == 0, ws);
  }
  for (int body : ws.bodies)
    ws.local_index[body] = -1;
  ws.bodies.clear();
  ws.correction.clear();
  for (std::size_t k = order.isolated; k < order.index.size(); ++k) {
    const Contact& c = contacts[order.index[k]];
    worst = std::max(worst, -current_geometry(m, s, c, base_z, lid_z).gap / smaller_diameter(m, c));
  }
  return worst;
}

} // namespace rodbead
