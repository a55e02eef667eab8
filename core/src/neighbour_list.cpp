// Cell-list construction of the Verlet pair list; see neighbour_list.hpp.
#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace rodbead {
namespace {

double wrap(double x, double box) { return x - box * std::floor(x / box); }

bool needs_rebuild(const Spheres& s, const NeighbourList& list) {
  if (!list.built) return true;
  const double limit = 0.25 * list.skin * list.skin;  // (skin / 2)^2
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double dx = s.x[i] - list.x0[i], dy = s.y[i] - list.y0[i], dz = s.z[i] - list.z0[i];
    if (dx * dx + dy * dy + dz * dz > limit) return true;
  }
  return false;
}

struct Grid {
  int cells_per_side;
  double origin_x, origin_y, cell;
};

Grid make_grid(const Spheres& s, const NeighbourList& list, double reach) {
  if (list.periodic) {
    const int n = std::max(3, int(std::floor(list.box / reach)));
    return {n, 0, 0, list.box / n};
  }
  double lo = 0, hi = list.box;
  for (std::size_t i = 0; i < s.size(); ++i) {  // particles stay inside the lateral wall
    lo = std::min({lo, s.x[i], s.y[i]});
    hi = std::max({hi, s.x[i], s.y[i]});
  }
  const int n = std::max(1, int(std::floor((hi - lo) / reach)));
  return {n, lo, lo, (hi - lo) / n * (1 + 1e-12)};
}

int cell_coord(double v, double origin, const Grid& g, bool periodic, double box) {
  const double u = periodic ? wrap(v, box) : v - origin;
  return std::clamp(int(u / g.cell), 0, g.cells_per_side - 1);
}

void bin_spheres(const Spheres& s, const Grid& g, NeighbourList& list) {
  const int n = g.cells_per_side;
  list.cell_start.assign(std::size_t(n) * n + 1, 0);
  list.sphere_cell.resize(s.size());
  list.cell_items.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const int cx = cell_coord(s.x[i], g.origin_x, g, list.periodic, list.box);
    const int cy = cell_coord(s.y[i], g.origin_y, g, list.periodic, list.box);
    list.sphere_cell[i] = cy * n + cx;
    ++list.cell_start[list.sphere_cell[i] + 1];
  }
  for (std::size_t c = 1; c < list.cell_start.size(); ++c)
    list.cell_start[c] += list.cell_start[c - 1];
  std::vector<std::int32_t> fill(list.cell_start.begin(), list.cell_start.end() - 1);
  for (std::size_t i = 0; i < s.size(); ++i)  // in index order: the build is deterministic
    list.cell_items[fill[list.sphere_cell[i]]++] = std::int32_t(i);
}

void add_pairs_in_cell(const Spheres& s, NeighbourList& list, int i, int cell) {
  for (int k = list.cell_start[cell]; k < list.cell_start[cell + 1]; ++k) {
    const int j = list.cell_items[k];
    if (j <= i || s.body[i] == s.body[j]) continue;
    double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
    const double sx = list.periodic ? -list.box * std::round(dx / list.box) : 0;
    const double sy = list.periodic ? -list.box * std::round(dy / list.box) : 0;
    dx += sx;
    dy += sy;
    const double dz = s.z[j] - s.z[i];
    const double reach = s.radius[i] + s.radius[j] + list.skin;
    if (dx * dx + dy * dy + dz * dz > reach * reach) continue;
    list.first.push_back(i);
    list.second.push_back(j);
    list.shift_x.push_back(sx);
    list.shift_y.push_back(sy);
  }
}

void collect_pairs(const Spheres& s, const Grid& g, NeighbourList& list) {
  const int n = g.cells_per_side;
  list.first.clear();
  list.second.clear();
  list.shift_x.clear();
  list.shift_y.clear();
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

}  // namespace

void init_neighbour_list(const Model& model, NeighbourList& list) {
  list.skin = model.neighbour_skin;
  list.box = model.box_length;
  list.periodic = model.periodic();
  list.built = false;
}

bool refresh_neighbour_list(const Spheres& s, NeighbourList& list) {
  if (!needs_rebuild(s, list)) return false;
  double r_max = 0;
  for (double r : s.radius) r_max = std::max(r_max, r);
  const Grid grid = make_grid(s, list, 2 * r_max + list.skin);
  bin_spheres(s, grid, list);
  collect_pairs(s, grid, list);
  list.x0 = s.x;
  list.y0 = s.y;
  list.z0 = s.z;
  list.built = true;
  return true;
}

}  // namespace rodbead
