// Narrow phase; see contacts.hpp. Each pass runs only when the scene needs it: the lid pass only
// with a lid, the lateral-wall pass only with a lateral boundary.
#include "contacts.hpp"

#include <algorithm>
#include <cmath>

namespace rodbead {
namespace {

Material pair_material(const Model& m) { return m.particle_particle; }

Material plate_material(const Model& m, const Spheres& s, std::size_t i) {
  return s.is_rod_sphere(i) ? m.rod_plate : m.bead_wall;
}

Material side_material(const Model& m, const Spheres& s, std::size_t i) {
  return s.is_rod_sphere(i) ? m.rod_boundary : m.bead_wall;
}

void sphere_pairs(const Model& m, const Spheres& s, const NeighbourList& list,
                  std::vector<Contact>& out) {
  const std::size_t n = list.size();
  for (std::size_t p = 0; p < n; ++p) {
    const int i = list.first[p], j = list.second[p];
    const double dx = s.x[i] - (s.x[j] + list.shift_x[p]);
    const double dy = s.y[i] - (s.y[j] + list.shift_y[p]);
    const double dz = s.z[i] - s.z[j];
    const double reach = s.radius[i] + s.radius[j];
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 >= reach * reach) continue;
    const double d = std::sqrt(d2);
    const Vec3 normal = d > 0 ? Vec3(dx / d, dy / d, dz / d) : Vec3::UnitZ();
    const Vec3 centre_a(s.x[i], s.y[i], s.z[i]);
    const double gap = d - reach;
    out.push_back({ContactKind::particle, i, j, s.body[i], s.body[j], normal,
                   centre_a - normal * (s.radius[i] + 0.5 * gap), gap, pair_material(m),
                   Vec3(list.shift_x[p], list.shift_y[p], 0)});
  }
}

void plate(const Model& m, const Spheres& s, double height, bool is_lid,
           std::vector<Contact>& out) {
  const double sign = is_lid ? -1.0 : 1.0;  // the normal points into the gap
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double gap = sign * (s.z[i] - height) - s.radius[i];
    if (gap >= 0) continue;
    const Vec3 normal(0, 0, sign);
    const Vec3 point(s.x[i], s.y[i], height);
    out.push_back({is_lid ? ContactKind::lid : ContactKind::base, std::int32_t(i), -1, s.body[i],
                   -1, normal, point, gap, plate_material(m, s, i), Vec3::Zero()});
  }
}

void lateral_wall(const Model& m, const Spheres& s, std::vector<Contact>& out) {
  const double c = 0.5 * m.box_length;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double rx = s.x[i] - c, ry = s.y[i] - c;
    const double rho = std::hypot(rx, ry);
    const Vec3 radial = rho > 0 ? Vec3(rx / rho, ry / rho, 0) : Vec3::UnitX();
    const double outer_gap = m.boundary_outer_radius - rho - s.radius[i];
    if (outer_gap < 0)
      out.push_back({ContactKind::outer_wall, std::int32_t(i), -1, s.body[i], -1, -radial,
                     Vec3(c, c, s.z[i]) + radial * m.boundary_outer_radius, outer_gap,
                     side_material(m, s, i), Vec3::Zero()});
    if (m.boundary != LateralBoundary::annulus) continue;
    const double inner_gap = rho - m.boundary_inner_radius - s.radius[i];
    if (inner_gap < 0)
      out.push_back({ContactKind::inner_wall, std::int32_t(i), -1, s.body[i], -1, radial,
                     Vec3(c, c, s.z[i]) + radial * m.boundary_inner_radius, inner_gap,
                     side_material(m, s, i), Vec3::Zero()});
  }
}

bool contact_order(const Contact& a, const Contact& b) {
  if (a.kind != b.kind) return a.kind < b.kind;
  if (a.sphere_a != b.sphere_a) return a.sphere_a < b.sphere_a;
  return a.sphere_b < b.sphere_b;
}

}  // namespace

void find_contacts(const Model& m, const Spheres& s, const NeighbourList& list, double base_z,
                   double lid_z, std::vector<Contact>& contacts, ContactCounts& counts) {
  contacts.clear();
  sphere_pairs(m, s, list, contacts);
  counts.pair_checks += list.size();
  plate(m, s, base_z, false, contacts);
  counts.plate_checks += s.size();
  if (m.lid) {
    plate(m, s, lid_z, true, contacts);
    counts.lid_checks += s.size();
  }
  if (!m.periodic()) {
    lateral_wall(m, s, contacts);
    counts.boundary_checks += s.size();
  }
  std::sort(contacts.begin(), contacts.end(), contact_order);
}

}  // namespace rodbead
