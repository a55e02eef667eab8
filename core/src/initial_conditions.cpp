// Initial conditions, all at rest on the base at t = 0:
//   rods: random sequential placement of horizontal rods (random in-plane heading, or all along +x
//         for `aligned`), rejecting any overlap of their spheres' shadows, tail spheres on the
//         base;
//   beads: a random subset of the sites of a triangular lattice (commensurate with the periodic
//         box, as wide as leaves ~10 % spare sites) that do not touch a rod, at random heights in
//         the lower half of the gap. Random sequential placement jams near an area fraction of
//         0.55, below the paper's 0.6-0.8.
// Random numbers: Philox keyed by (seed, particle id, attempt), as for the dynamics.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "random.hpp"
#include "rodbead/simulator.hpp"

namespace rodbead {
namespace {

constexpr double kMargin = 0.01; // mm of clearance between placed particles

double uniform(const Model& m, std::uint64_t id, std::uint64_t counter, int word) {
  return unit_interval(random_words(m.seed, RandomStream::initial_condition, id, counter)[word]);
}

bool inside_domain(const Model& m, double x, double y, double r) {
  if (m.periodic())
    return true;
  const double c = 0.5 * m.box_length, rho = std::hypot(x - c, y - c);
  if (rho + r > m.boundary_outer_radius - kMargin)
    return false;
  return m.boundary != LateralBoundary::annulus || rho - r > m.boundary_inner_radius + kMargin;
}

double periodic_delta(const Model& m, double d) {
  return m.periodic() ? d - m.box_length * std::round(d / m.box_length) : d;
}

// Coarse grid of rod centres (cell = one rod length) for the overlap tests of the placement.
struct RodGrid {
  int n;
  double cell;
  std::vector<std::vector<int>> cells;
  RodGrid(double box, double length)
      : n(std::max(1, int(box / length))), cell(box / n), cells(std::size_t(n) * n) {}
  int index(double x, double y) const {
    auto c = [&](double v) { return std::clamp(int(std::floor(v / cell)), 0, n - 1); };
    return c(y) * n + c(x);
  }
};

bool disks_overlap(const Model& m, const State& s, int rod, double x, double y, double r) {
  const Vec3& p = s.rods.position[rod];
  const Vec3& a = s.rods.axis[rod];
  for (std::size_t k = 0; k < m.rod.offset.size(); ++k) {
    const double dx = periodic_delta(m, x - (p.x() + m.rod.offset[k] * a.x()));
    const double dy = periodic_delta(m, y - (p.y() + m.rod.offset[k] * a.y()));
    const double reach = r + m.rod.radius[k] + kMargin;
    if (dx * dx + dy * dy < reach * reach)
      return true;
  }
  return false;
}

// Calls f(rod) for the rods whose centres are within two cells of (x, y) (every rod when the
// grid is too small for that), until f returns true.
template <class F> void for_rods_near(const Model& m, const RodGrid& g, double x, double y, F f) {
  if (g.n < 5) {
    for (const auto& cell : g.cells)
      for (int rod : cell)
        if (f(rod))
          return;
    return;
  }
  const int cx = std::clamp(int(std::floor(x / g.cell)), 0, g.n - 1);
  const int cy = std::clamp(int(std::floor(y / g.cell)), 0, g.n - 1);
  for (int oy = -2; oy <= 2; ++oy)
    for (int ox = -2; ox <= 2; ++ox) {
      int ix = cx + ox, iy = cy + oy;
      if (m.periodic()) {
        ix = (ix + g.n) % g.n;
        iy = (iy + g.n) % g.n;
      } else if (ix < 0 || iy < 0 || ix >= g.n || iy >= g.n) {
        continue;
      }
      for (int rod : g.cells[std::size_t(iy) * g.n + ix])
        if (f(rod))
          return;
    }
}

bool rod_fits(const Model& m, const State& s, const RodGrid& g, int candidate) {
  const Vec3& p = s.rods.position[candidate];
  const Vec3& a = s.rods.axis[candidate];
  for (std::size_t k = 0; k < m.rod.offset.size(); ++k)
    if (!inside_domain(m, p.x() + m.rod.offset[k] * a.x(), p.y() + m.rod.offset[k] * a.y(),
                       m.rod.radius[k]))
      return false;
  bool clash = false;
  for_rods_near(m, g, p.x(), p.y(), [&](int other) {
    for (std::size_t k = 0; k < m.rod.offset.size() && !clash; ++k)
      clash = disks_overlap(m, s, other, p.x() + m.rod.offset[k] * a.x(),
                            p.y() + m.rod.offset[k] * a.y(), m.rod.radius[k]);
    return clash;
  });
  return !clash;
}

void place_rods(const Model& m, State& s) {
  s.rods.resize(m.rod_count);
  if (!m.rod_count)
    return;
  RodGrid grid(m.box_length, m.rod.length);
  const double z = m.base_height(0) + m.rod.radius.front();
  constexpr int kAttempts = 20000;
  for (std::size_t r = 0; r < m.rod_count; ++r) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
      const double x = uniform(m, r, attempt, 0) * m.box_length;
      const double y = uniform(m, r, attempt, 1) * m.box_length;
      const double heading = m.initial == InitialCondition::aligned
                                 ? 0.0
                                 : 2 * std::numbers::pi * uniform(m, r, attempt, 2);
      s.rods.position[r] = Vec3(x, y, z);
      s.rods.axis[r] = Vec3(std::cos(heading), std::sin(heading), 0);
      placed = rod_fits(m, s, grid, int(r));
    }
    if (!placed)
      throw std::runtime_error("cannot place rod " + std::to_string(r) + " of " +
                               std::to_string(m.rod_count) +
                               " without overlap: lower /rods/area_fraction or /rods/count");
    grid.cells[grid.index(s.rods.position[r].x(), s.rods.position[r].y())].push_back(int(r));
  }
}

std::vector<Vec3> lattice_sites(const Model& m, const State& s, double spacing) {
  const double r = m.bead_radius;
  const int columns = std::max(1, int(std::floor(m.box_length / spacing)));
  int rows = std::max(1, int(std::floor(m.box_length / (spacing * std::sqrt(3.0) / 2))));
  if (m.periodic() && rows % 2)
    --rows; // an even row count keeps the lattice periodic
  const double sx = m.box_length / columns, sy = m.box_length / rows;
  RodGrid grid(m.box_length, m.rod.length);
  for (std::size_t rod = 0; rod < s.rods.size(); ++rod)
    grid.cells[grid.index(s.rods.position[rod].x(), s.rods.position[rod].y())].push_back(int(rod));
  std::vector<Vec3> sites;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < columns; ++col) {
      const double x = (col + 0.5 * (row % 2) + 0.25) * sx, y = (row + 0.5) * sy;
      if (!inside_domain(m, x, y, r))
        continue;
      bool clash = false;
      if (m.rod_count)
        for_rods_near(m, grid, x, y,
                      [&](int rod) { return clash = disks_overlap(m, s, rod, x, y, r); });
      if (!clash)
        sites.emplace_back(x, y, 0);
    }
  return sites;
}

void place_beads(const Model& m, State& s) {
  s.beads.resize(m.bead_count);
  if (!m.bead_count)
    return;
  // The widest triangular lattice that still leaves about 10 % spare free sites: beads start as
  // far apart as the area fraction allows, not in touching rows.
  const double densest = 2 * m.bead_radius + kMargin;
  const double area = m.periodic()
                          ? m.box_length * m.box_length
                          : std::numbers::pi * m.boundary_outer_radius * m.boundary_outer_radius;
  double spacing = std::max(densest, std::sqrt(area * 2 / std::sqrt(3.0) / (1.1 * m.bead_count)));
  std::vector<Vec3> sites = lattice_sites(m, s, spacing);
  while (sites.size() < std::size_t(1.05 * double(m.bead_count)) && spacing > densest) {
    spacing = std::max(densest, 0.98 * spacing);
    sites = lattice_sites(m, s, spacing);
  }
  if (sites.size() < m.bead_count)
    throw std::runtime_error("cannot place " + std::to_string(m.bead_count) + " beads: only " +
                             std::to_string(sites.size()) +
                             " free lattice sites; lower /beads/area_fraction or /beads/count");
  for (std::size_t i = 0; i < m.bead_count; ++i) { // partial Fisher-Yates shuffle
    const std::size_t j =
        i + std::size_t(uniform(m, m.rod_count + i, 0, 0) * double(sites.size() - i));
    std::swap(sites[i], sites[std::min(j, sites.size() - 1)]);
    const double lift = 0.5 * (m.gap - 2 * m.bead_radius) * uniform(m, m.rod_count + i, 0, 1);
    s.beads.position[i] = Vec3(sites[i].x(), sites[i].y(), m.base_height(0) + m.bead_radius + lift);
  }
}

} // namespace

State make_initial_state(const Model& m) {
  State s;
  place_rods(m, s);
  place_beads(m, s);
  return s;
}

} // namespace rodbead
