#pragma once
// The constituent spheres of every body, as a structure of arrays rebuilt from the bodies at each
// step: rods' spheres first (rod r owns spheres r*K .. r*K+K-1, K spheres per rod), then one
// sphere per bead. Positions are unwrapped (periodic images are handled by the neighbour list's
// shifts), so a sphere's coordinates are continuous in time.
#include <cstdint>
#include <vector>

#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

struct Spheres {
  std::size_t rod_spheres = 0;   // Nr * K
  std::size_t per_rod = 0;       // K
  std::vector<double> x, y, z;   // mm, unwrapped
  std::vector<double> radius;    // mm
  std::vector<std::int32_t> body;  // rods 0..Nr-1, beads Nr..

  std::size_t size() const { return x.size(); }
  bool is_rod_sphere(std::size_t s) const { return s < rod_spheres; }
  // Sphere k of a rod sits at position + offset[k] * axis.
  int rod_sphere_index(std::size_t s) const { return int(s % per_rod); }
};

// Sizes the arrays once (radii and owners never change).
void init_spheres(const Model& model, Spheres& spheres);
// Recomputes every sphere centre from the bodies (no allocation).
void update_spheres(const Model& model, const State& state, Spheres& spheres);

}  // namespace rodbead
