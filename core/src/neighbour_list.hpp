#pragma once
// Broad phase in two layers.
//
// 1. A Verlet list of sphere pairs (of different bodies) within r_i + r_j + skin, built from a
//    cell list over the periodic box and rebuilt only when some sphere has moved more than half
//    the skin since the last build. Each pair stores the periodic shift (a multiple of the box
//    side) to add to its second sphere, fixed at build time, so the distance test needs no
//    minimum-image arithmetic.
// 2. A schedule of those pairs (a timing wheel). In this vibrated monolayer few pairs touch in
//    any step, so testing every pair every step wastes most of the step. If no sphere moves more
//    than D per step, a pair with surface gap g cannot touch for floor(g / 2D) steps, so it is
//    tested again only then. D is set from the measured moves, with margin; a step in which some
//    sphere moves more than D tests every pair and reschedules them with a new D. A pair is
//    therefore tested in every step in which it could overlap, and the set of contacts found is
//    exactly that of testing every pair every step: results do not depend on the schedule.
#include <cstdint>
#include <vector>

#include "spheres.hpp"

namespace rodbead {

struct SpherePair {
  std::int32_t first, second; // first < second
  double shift_x, shift_y;    // added to the second sphere's centre
};

struct NeighbourList {
  double skin = 0;
  double box = 0;
  bool periodic = true;
  std::vector<SpherePair> pairs;
  // Cell list scratch (kept between builds to avoid reallocation).
  std::vector<std::int32_t> cell_start, cell_items, sphere_cell, cell_fill;
  bool built = false;

  // The pair schedule: wheel[(step) % wheel.size()] holds the pairs due at that step.
  std::vector<std::vector<std::int32_t>> wheel;
  std::vector<std::int32_t> due;       // scratch: the pairs being tested this step
  std::int64_t step = 0;               // steps since the build
  double move_bound = 0;               // D: the largest per-step move the schedule assumes (mm)
  double inverse_closing_per_step = 0; // 1 / 2D
  double typical_move = 0;             // floor of D (mm per step)
  std::uint64_t full_passes = 0;       // steps in which every pair was tested

  std::size_t size() const { return pairs.size(); }
};

void init_neighbour_list(const Model& model, NeighbourList& list);
// Rebuilds the Verlet list if some sphere moved more than half the skin since the last build
// (the spheres' anchor is then reset). Returns true when it did.
bool refresh_neighbour_list(Spheres& spheres, NeighbourList& list);

// Surface gap of a pair (negative when overlapping), and its centre-to-centre vector first-second.
inline double pair_gap(const Spheres& s, const SpherePair& p, double& dx, double& dy, double& dz,
                       double& d2) {
  const SphereCentre& a = s.centre[p.first];
  const SphereCentre& b = s.centre[p.second];
  dx = a.x - (b.x + p.shift_x);
  dy = a.y - (b.y + p.shift_y);
  dz = a.z - b.z;
  d2 = dx * dx + dy * dy + dz * dz;
  const double reach = a.radius + b.radius;
  return d2 >= reach * reach ? std::sqrt(d2) - reach : -1.0; // exact value only when apart
}

// Calls touching(pair) for every pair that overlaps now, testing only the pairs the schedule
// says could; returns the number of pair tests made.
template <class F>
std::uint64_t for_touching_pairs(const Spheres& s, NeighbourList& list, F touching);

} // namespace rodbead

#include "neighbour_schedule.hpp"
