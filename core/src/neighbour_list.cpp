// Cell-list construction of the Verlet pair list; see neighbour_list.hpp.
#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace rodbead {
namespace {

constexpr std::size_t kWheelSlots = 256; // a power of two; longest wait between two tests, in steps

double wrap(double x, double box) {
  return x - box * std::floor(x / box);
}

struct Grid {
  int cells_per_side;
  double origin, cell;
};

Grid make_grid(const Spheres& s, const NeighbourList& list, double reach) {
  if (list.periodic) {
    const int n = std::max(3, int(std::floor(list.box / reach)));
    return {n, 0, list.box / n};
  }
  double lo = 0, hi = list.box;
  for (const SphereCentre& c : s.centre) { // particles stay inside the lateral wall
    lo = std::min({lo, c.x, c.y});
    hi = std::max({hi, c.x, c.y});
  }
  const int n = std::max(1, int(std::floor((hi - lo) / reach)));
  return {n, lo, (hi - lo) / n * (1 + 1e-12)};
}

int cell_coord(double v, const Grid& g, const NeighbourList& list) {
  const double u = list.periodic ? wrap(v, list.box) : v - g.origin;
  return std::clamp(int(u / g.cell), 0, g.cells_per_side - 1);
}

void bin_spheres(const Spheres& s, const Grid& g, NeighbourList& list) {
  const int n = g.cells_per_side;
  list.cell_start.assign(std::size_t(n) * n + 1, 0);
  list.sphere_cell.resize(s.size());
  list.cell_items.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const SphereCentre& c = s.centre[i];
    list.sphere_cell[i] = cell_coord(c.y, g, list) * n + cell_coord(c.x, g, list);
    ++list.cell_start[list.sphere_cell[i] + 1];
  }
  for (std::size_t c = 1; c < list.cell_start.size(); ++c)
    list.cell_start[c] += list.cell_start[c - 1];
  list.cell_fill.assign(list.cell_start.begin(), list.cell_start.end() - 1);
  for (std::size_t i = 0; i < s.size(); ++i) // in index order: the build is deterministic
    list.cell_items[list.cell_fill[list.sphere_cell[i]]++] = std::int32_t(i);
}

void add_pairs_in_cell(const Spheres& s, NeighbourList& list, int i, int cell) {
  const SphereCentre& a = s.centre[i];
  for (int k = list.cell_start[cell]; k < list.cell_start[cell + 1]; ++k) {
    const int j = list.cell_items[k];
    if (j <= i || s.body[i] == s.body[j])
      continue;
    const SphereCentre& b = s.centre[j];
    double dx = b.x - a.x, dy = b.y - a.y;
    const double sx = list.periodic ? -list.box * std::round(dx / list.box) : 0;
    const double sy = list.periodic ? -list.box * std::round(dy / list.box) : 0;
    dx += sx;
    dy += sy;
    const double dz = b.z - a.z;
    const double reach = a.radius + b.radius + list.skin;
    if (dx * dx + dy * dy + dz * dz > reach * reach)
      continue;
    list.pairs.push_back({i, j, sx, sy});
  }
}

void collect_pairs(const Spheres& s, const Grid& g, NeighbourList& list) {
  const int n = g.cells_per_side;
  list.pairs.clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const int cx = list.sphere_cell[i] % n, cy = list.sphere_cell[i] / n;
    for (int oy = -1; oy <= 1; ++oy)
      for (int ox = -1; ox <= 1; ++ox) {
        int x = cx + ox, y = cy + oy;
        if (list.periodic) {
          x = (x + n) % n;
          y = (y + n) % n;
        } else if (x < 0 || y < 0 || x >= n || y >= n) {
          continue;
        }
        add_pairs_in_cell(s, list, int(i), y * n + x);
      }
  }
}

} // namespace

void init_neighbour_list(const Model& model, NeighbourList& list) {
  list.skin = model.neighbour_skin;
  list.box = model.box_length;
  list.periodic = model.periodic();
  list.built = false;
  list.wheel.assign(kWheelSlots, {});
  list.typical_move = std::max(3 * model.amplitude * model.omega(), 1.0) * model.dt;
}

bool refresh_neighbour_list(Spheres& s, NeighbourList& list) {
  if (list.built && s.max_anchor_move <= 0.5 * list.skin)
    return false;
  double r_max = 0;
  for (const SphereCentre& c : s.centre)
    r_max = std::max(r_max, c.radius);
  const Grid grid = make_grid(s, list, 2 * r_max + list.skin);
  bin_spheres(s, grid, list);
  collect_pairs(s, grid, list);
  s.anchor = s.centre;
  s.max_anchor_move = 0;
  s.anchor_bound = 0;
  s.anchor_check = 0.5 * list.skin;
  list.built = true;
  list.step = 0; // the next pair pass tests every pair and schedules them afresh
  return true;
}

} // namespace rodbead
