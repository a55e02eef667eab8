// Narrow phase; see contacts.hpp. Each pass runs only when the scene needs it: the lid pass only
// with a lid, the lateral-wall pass only with a lateral boundary.
#include "contacts.hpp"

#include <algorithm>
#include <cmath>

namespace rodbead {
namespace {

Material pair_material(const Model& m) {
  return m.particle_particle;
}

Material plate_material(const Model& m, const Spheres& s, std::size_t i) {
  return s.is_rod_sphere(i) ? m.rod_plate : m.bead_wall;
}

Material side_material(const Model& m, const Spheres& s, std::size_t i) {
  return s.is_rod_sphere(i) ? m.rod_boundary : m.bead_wall;
}

std::uint64_t sphere_pairs(const Model& m, const Spheres& s, NeighbourList& list,
                           std::vector<Contact>& out) {
  return for_touching_pairs(
      s, list, [&](const SpherePair& p, double dx, double dy, double dz, double d2) {
        const SphereCentre& a = s.centre[p.first];
        const double reach = a.radius + s.centre[p.second].radius;
        const double d = std::sqrt(d2);
        const Vec3 normal = d > 0 ? Vec3(dx / d, dy / d, dz / d) : Vec3::UnitZ();
        const double gap = d - reach;
        out.push_back({ContactKind::particle, p.first, p.second, s.body[p.first], s.body[p.second],
                       normal, Vec3(a.x, a.y, a.z) - normal * (a.radius + 0.5 * gap), gap,
                       pair_material(m), Vec3(p.shift_x, p.shift_y, 0)});
      });
}

// Base and (if present) lid in one pass over the spheres: the gap tests are two subtractions and
// nearly always fail, so one loop costs little more than the base alone.
void plates(const Model& m, const Spheres& s, double base_z, double lid_z,
            std::vector<Contact>& out) {
  const bool lid = m.lid;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const SphereCentre& c = s.centre[i];
    const double below = c.z - c.radius - base_z, above = lid_z - c.z - c.radius;
    if (below < 0)
      out.push_back({ContactKind::base, std::int32_t(i), -1, s.body[i], -1, Vec3::UnitZ(),
                     Vec3(c.x, c.y, base_z), below, plate_material(m, s, i), Vec3::Zero()});
    if (lid && above < 0)
      out.push_back({ContactKind::lid, std::int32_t(i), -1, s.body[i], -1, -Vec3::UnitZ(),
                     Vec3(c.x, c.y, lid_z), above, plate_material(m, s, i), Vec3::Zero()});
  }
}

void lateral_wall(const Model& m, const Spheres& s, std::vector<Contact>& out) {
  const double c = 0.5 * m.box_length;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const SphereCentre& sc = s.centre[i];
    const double rx = sc.x - c, ry = sc.y - c;
    const double rho = std::hypot(rx, ry);
    const Vec3 radial = rho > 0 ? Vec3(rx / rho, ry / rho, 0) : Vec3::UnitX();
    const double outer_gap = m.boundary_outer_radius - rho - sc.radius;
    if (outer_gap < 0)
      out.push_back({ContactKind::outer_wall, std::int32_t(i), -1, s.body[i], -1, -radial,
                     Vec3(c, c, sc.z) + radial * m.boundary_outer_radius, outer_gap,
                     side_material(m, s, i), Vec3::Zero()});
    if (m.boundary != LateralBoundary::annulus)
      continue;
    const double inner_gap = rho - m.boundary_inner_radius - sc.radius;
    if (inner_gap < 0)
      out.push_back({ContactKind::inner_wall, std::int32_t(i), -1, s.body[i], -1, radial,
                     Vec3(c, c, sc.z) + radial * m.boundary_inner_radius, inner_gap,
                     side_material(m, s, i), Vec3::Zero()});
  }
}

bool pair_order(const Contact& a, const Contact& b) {
  return a.sphere_a != b.sphere_a ? a.sphere_a < b.sphere_a : a.sphere_b < b.sphere_b;
}

} // namespace

void find_contacts(const Model& m, const Spheres& s, NeighbourList& list, double base_z,
                   double lid_z, std::vector<Contact>& contacts, ContactCounts& counts) {
  contacts.clear();
  counts.pair_checks += sphere_pairs(m, s, list, contacts);
  // Pairs come in schedule order, which depends on history: sort them. The wall passes below
  // append in sphere order (base and lid interleaved per sphere), which is deterministic too.
  std::sort(contacts.begin(), contacts.end(), pair_order);
  plates(m, s, base_z, lid_z, contacts);
  counts.plate_checks += s.size();
  if (m.lid)
    counts.lid_checks += s.size();
  if (!m.periodic()) {
    lateral_wall(m, s, contacts);
    counts.boundary_checks += s.size();
  }
}

} // namespace rodbead
