#pragma once
// Broad phase: a Verlet list of sphere pairs (of different bodies) within r_i + r_j + skin, built
// from a cell list over the periodic box and rebuilt only when some sphere has moved more than
// half the skin since the last build. Between builds the step touches no cell, only the pairs.
// Each pair stores the periodic shift (a multiple of the box side) to add to its second sphere,
// fixed at build time, so the per-step distance test needs no minimum-image arithmetic.
#include <cstdint>
#include <vector>

#include "spheres.hpp"

namespace rodbead {

struct NeighbourList {
  double skin = 0;
  double box = 0;
  bool periodic = true;
  // Pairs as parallel arrays (first < second).
  std::vector<std::int32_t> first, second;
  std::vector<double> shift_x, shift_y;
  // Sphere positions at the last build, for the rebuild test.
  std::vector<double> x0, y0, z0;
  // Cell list scratch (kept between builds to avoid reallocation).
  std::vector<std::int32_t> cell_start, cell_items, sphere_cell;
  bool built = false;

  std::size_t size() const { return first.size(); }
};

void init_neighbour_list(const Model& model, NeighbourList& list);
// Rebuilds if needed; returns true when it did.
bool refresh_neighbour_list(const Spheres& spheres, NeighbourList& list);

}  // namespace rodbead
