#pragma once
// The constituent spheres of every body, rebuilt from the bodies at each step: rods' spheres
// first (rod r owns spheres r*K .. r*K+K-1, K spheres per rod), then one sphere per bead.
// Centre and radius share one 32-byte record, so a pair test touches two cache lines.
// Positions are unwrapped (periodic images are handled by the neighbour list's shifts), so a
// sphere's coordinates are continuous in time. The update also measures how far spheres moved,
// which drives the neighbour list's rebuilds and its pair schedule.
#include <cstdint>
#include <vector>

#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

struct alignas(32) SphereCentre {
  double x, y, z, radius;
};

struct Spheres {
  std::size_t rod_spheres = 0;      // Nr * K
  std::size_t per_rod = 0;          // K
  std::vector<SphereCentre> centre; // mm, unwrapped
  std::vector<std::int32_t> body;   // rods 0..Nr-1, beads Nr..
  // Set by update_spheres: the largest move of any sphere in the last step, and since `anchor`.
  double max_step_move = 0, max_anchor_move = 0;
  std::vector<SphereCentre> anchor; // centres at the last neighbour-list build
  double anchor_bound = 0;          // upper bound on every sphere's distance from its anchor
  double anchor_check = 0; // measure exactly once anchor_bound exceeds this (half the skin)

  std::size_t size() const { return centre.size(); }
  bool is_rod_sphere(std::size_t s) const { return s < rod_spheres; }
};

// Sizes the arrays once (radii and owners never change).
void init_spheres(const Model& model, Spheres& spheres);
// Recomputes every sphere centre from the bodies and measures the moves (no allocation).
void update_spheres(const Model& model, const State& state, Spheres& spheres);

} // namespace rodbead
