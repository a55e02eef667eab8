#pragma once
// Narrow phase: the list of active contacts of one step. A contact is a pair of touching or
// overlapping spheres of different bodies, or a sphere touching the base, the lid or the lateral
// wall. Only the pairs and spheres whose schedule says they could touch are tested
// (neighbour_list.hpp), and the contacts are listed in the order they were found, which depends
// on the schedules' history. The order in which the solver visits them is a ContactOrder, in two
// parts. First the isolated contacts: a contact whose bodies touch nothing else this step (most
// often a bead or a rod on a plate). Each is solved on its own, a sphere pair's in closed form,
// a rod's exactly (contact_solver.cpp), so their order cannot change any result. Then every
// other contact, in an order that depends only on the
// configuration (sphere pairs by their sphere ids, then plate contacts, then lateral-wall
// contacts, by sphere), so that the Gauss-Seidel solver's result is reproducible (and a run
// resumed from a checkpoint, with fresh schedules, is bitwise the uninterrupted one).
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
  // How far the body has moved off a plate since an impact found late (mm, >= 0): the solver sets
  // it (wall_impact, contact_solver.hpp), the overlap projection leaves that separation.
  double rebound = 0;
};

// A rider's contact with its plate (neighbour_list.hpp): a bead resting on the base (side 1) or
// the lid (side -1), touching nothing else, with its surface gap (mm, negative). It needs no
// Contact record: the normal is the plate's, the material bead-wall.
struct RestingContact {
  std::int32_t bead; // index among the beads
  std::int8_t side;
  double gap;
};

struct ContactCounts {
  std::uint64_t pair_checks = 0, plate_checks = 0, lid_checks = 0, boundary_checks = 0;
  std::uint64_t schedule_misses = 0; // with Model::check_schedule: contacts the schedule skipped
};

// The order in which the solver and the projection visit the contacts (indices into the list).
struct ContactOrder {
  std::vector<std::int32_t> index; // the isolated contacts first, then the others, canonically
  std::size_t isolated = 0;        // how many of `index` are isolated
};

struct ContactScratch {
  std::vector<int> contacts_of_body; // per global body id, zero between steps
  std::vector<char> in_pair_contact; // per global body id, zero between steps
  struct OrderKey {
    std::uint64_t major; // part, first sphere, kind
    std::uint32_t minor; // second sphere + 1
    std::int32_t index;  // in the list
  };
  std::vector<OrderKey> keys;
};

// Fills `contacts` (cleared first) with every contact of the current configuration at step
// `now`, and `order` with the order of visit above, except the lone plate contacts: a bead
// touching the base or the lid and nothing else this step (in a box without a lateral wall),
// which go to `lone_plate` (cleared first). Most contacts of a vibrated bed are those: beads
// resting on a plate, touching it at every step of the part of the cycle in which it pushes them,
// and their own list spares them the general bookkeeping. The riders' contacts, lone plate
// contacts of beads already resting, go to `resting` (cleared first). base_z and lid_z are the
// plate heights now.
void find_contacts(const Model& model, const Spheres& spheres, NeighbourList& list, double base_z,
                   double lid_z, std::int64_t now, std::vector<Contact>& contacts,
                   std::vector<Contact>& lone_plate, std::vector<RestingContact>& resting,
                   ContactOrder& order, ContactScratch& scratch, ContactCounts& counts);

// Fills `order` for `contacts` as find_contacts does (for a list changed after it).
void order_contacts(const Model& model, const std::vector<Contact>& contacts, ContactOrder& order,
                    ContactScratch& scratch);

// Sphere `sphere` of body `body`, its centre at (x, y) in the plane, touching the base (`base`)
// or the lid at height plate_z with surface gap `gap` (mm, negative when overlapping).
Contact plate_contact(bool base, std::int32_t sphere, std::int32_t body, double x, double y,
                      double plate_z, double gap, const Material& material);

} // namespace rodbead
