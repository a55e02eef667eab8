#pragma once
// Narrow phase: the list of active contacts of one step. A contact is a pair of touching or
// overlapping spheres of different bodies, or a sphere touching the base, the lid or the lateral
// wall. Only the pairs and spheres whose schedule says they could touch are tested
// (neighbour_list.hpp). Contacts are listed in an order that depends only on the configuration
// (sphere pairs sorted by their sphere ids, then plate contacts and lateral-wall contacts in
// sphere order), never on how they were found, so that the Gauss-Seidel solver's result is
// reproducible.
#include <cstdint>
#include <vector>

#include "neighbour_list.hpp"
#include "spheres.hpp"

namespace rodbead {

enum class ContactKind : std::uint8_t {
  particle = 0,
  base = 1,
  lid = 2,
  outer_wall = 3,
  inner_wall = 4
};

struct Contact {
  ContactKind kind;
  std::int32_t sphere_a, sphere_b; // sphere_b = -1 for walls
  std::int32_t body_a, body_b;     // body_b = -1 for walls
  Vec3 normal;                     // unit, pointing from b (or the wall) into a
  Vec3 point;                      // contact point (mm, in a's unwrapped frame)
  double gap;                      // surface separation, negative when overlapping (mm)
  Material material;
  Vec3 shift_b; // periodic shift that brings body b next to a (zero for walls)
};

struct ContactCounts {
  std::uint64_t pair_checks = 0, plate_checks = 0, lid_checks = 0, boundary_checks = 0;
  std::uint64_t schedule_misses = 0; // with Model::check_schedule: contacts the schedule skipped
};

struct ContactScratch {
  std::vector<Contact> walls, sides; // plate and lateral-wall contacts before sorting
};

// Fills `contacts` (cleared first) with every contact of the current configuration at step
// `now`. base_z and lid_z are the plate heights now.
void find_contacts(const Model& model, const Spheres& spheres, NeighbourList& list, double base_z,
                   double lid_z, std::int64_t now, std::vector<Contact>& contacts,
                   ContactScratch& scratch, ContactCounts& counts);

} // namespace rodbead
