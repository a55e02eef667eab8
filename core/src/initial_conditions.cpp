// Initial conditions, all at rest on the base at t = 0: rods horizontal with their tail spheres
// on the base, beads at random heights in the lower half of the gap. Every overlap test works
// with the particles' in-plane shadows (the disks of a rod's spheres, one disk per bead) and
// kMargin of clearance; since every sphere's shadow contains its 3D cross-sections, disjoint
// shadows mean disjoint spheres.
//
// Three ways, each used only where the cheaper one before it fails:
// 1. The original fast path, unchanged (same seed, same state as before, to the bit, wherever it
//    is still used): random sequential addition (RSA) of rods (random heading, or +x for
//    `aligned`), then beads on a random subset of the free sites of a triangular lattice
//    (commensurate with the periodic box, as wide as leaves ~10 % spare sites). RSA of rods jams
//    near Phi_r = 0.47 (0.55 aligned) and was slow before that (5.8 s at Phi_r = 0.45, L = 28),
//    so it is used up to kRsaRandom (kRsaAligned); rods between that and 0.47 now start from the
//    compression instead. The lattice runs out of free sites above Phi_b ~ 0.75 - 1.3 Phi_r
//    once Phi_r >~ 0.1 (each rod blocks every site within a bead radius of its shadow, about
//    twice its own area); below, it holds up to ~0.8 (0.80 at Phi_r = 0.03, L >= 14).
// 2. Dense rods: compression. RSA in the domain scaled up about the origin by f0 (box side,
//    circle and annulus radii and centre; the rods keep their size) such that the scaled Phi_r is
//    kStartRandom (kStartAligned), then the centres are scaled back to f = 1 in steps of
//    1 - gamma. After each step, Gauss-Seidel projection (position-based dynamics) removes the
//    overlaps the step made: each overlapping pair of disks, or disk and wall, is pushed apart
//    along its normal by its depth plus a slack, shared between the two rods by inverse mass and
//    inverse moment of inertia about z (a rod turns as well as slides; `aligned` rods only
//    slide). Then a few sweeps of hard-particle Monte Carlo (random translations and rotations,
//    accepted when they overlap nothing) spread the free space again. gamma adapts (up after
//    quick steps, halved and half a step undone when a step's overlaps do not clear). Without the
//    Monte Carlo sweeps the quench jams near Phi_r = 0.57 at L = 28; without the projection, a
//    global compression move is limited by the closest of 10^4 pairs, so hard-particle Monte
//    Carlo alone takes many sweeps per step. Translations and rotations are symmetric in x, y and
//    heading, so the random headings of the start stay isotropic.
// 3. Dense beads: sequential deposition (Bennett 1972, in 2D) around the placed rods. Starting
//    from the lowest point of the domain (a floor line y = 0 in the periodic box, which the
//    deposit reaches again from below), each bead goes to the lowest free position touching two
//    disks already there (beads, rod spheres, the floor line or a wall); then the beads keep a
//    random subset of those positions, as on the lattice. The deposit packs beads against the
//    rods (no blocked lattice sites) and reaches Phi_b ~ 0.80 - 1.2 Phi_r at L = 8-56 (0.62 at
//    Phi_r = 0.15, 0.55 at 0.21), but a disordered deposit wastes more than the lattice where
//    rods are few, so it comes after the lattice, not instead of it. Denser mixtures
//    (Phi_r + Phi_b ~ 0.8 and Phi_r >= 0.1) need crystalline beads fitted around every rod; the
//    compression above (with the beads, from a lattice or a deposit) reached them only at
//    L = 8-14 in 5-20 s, or stalled, so they fail with a message naming the key to lower.
// Deterministic: random numbers only from Philox keyed by (seed, particle id, counter), as for
// the dynamics; pairs and moves in a fixed order; budgets count passes, never time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "random.hpp"
#include "rodbead/simulator.hpp"

namespace rodbead {
namespace {

constexpr double kMargin = 0.01; // mm of clearance between placed particles

// Rod area fractions: RSA at f = 1 up to kRsa*, the compression's scaled start at kStart*.
constexpr double kRsaRandom = 0.35, kRsaAligned = 0.40;
constexpr double kStartRandom = 0.30, kStartAligned = 0.40;

double uniform(const Model& m, std::uint64_t id, std::uint64_t counter, int word) {
  return unit_interval(random_words(m.seed, RandomStream::initial_condition, id, counter)[word]);
}

// The region the particles are placed in: the model's domain scaled by `scale` about the origin.
struct Domain {
  bool periodic = true, annulus = false;
  double side = 0, centre = 0, outer = 0, inner = 0;
};

Domain scaled_domain(const Model& m, double scale) {
  Domain d;
  d.periodic = m.periodic();
  d.annulus = m.boundary == LateralBoundary::annulus;
  d.side = scale * m.box_length;
  d.centre = 0.5 * d.side;
  d.outer = scale * m.boundary_outer_radius;
  d.inner = scale * m.boundary_inner_radius;
  return d;
}

double domain_area(const Model& m) {
  const double pi = std::numbers::pi;
  if (m.periodic())
    return m.box_length * m.box_length;
  return pi * (m.boundary_outer_radius * m.boundary_outer_radius -
               m.boundary_inner_radius * m.boundary_inner_radius);
}

bool inside_domain(const Domain& d, double x, double y, double r) {
  if (d.periodic)
    return true;
  const double rho = std::hypot(x - d.centre, y - d.centre);
  if (rho + r > d.outer - kMargin)
    return false;
  return !d.annulus || rho - r > d.inner + kMargin;
}

// Minimum image of a coordinate difference v with |v| < 1.5 side (every caller's points lie in
// the box or within a rod length of it), the same as v - side * round(v / side) there.
double periodic_delta(const Domain& d, double v) {
  if (!d.periodic)
    return v;
  return v > 0.5 * d.side ? v - d.side : v < -0.5 * d.side ? v + d.side : v;
}

// ---------------------------------------------------------------------------------------------
// Fast path: RSA of rods, lattice of beads.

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

bool disks_overlap(const Model& m, const Domain& d, const State& s, int rod, double x, double y,
                   double r) {
  const Vec3& p = s.rods.position[rod];
  const Vec3& a = s.rods.axis[rod];
  for (std::size_t k = 0; k < m.rod.offset.size(); ++k) {
    const double dx = periodic_delta(d, x - (p.x() + m.rod.offset[k] * a.x()));
    const double dy = periodic_delta(d, y - (p.y() + m.rod.offset[k] * a.y()));
    const double reach = r + m.rod.radius[k] + kMargin;
    if (dx * dx + dy * dy < reach * reach)
      return true;
  }
  return false;
}

// Calls f(rod) for the rods whose centres are within two cells of (x, y) (every rod when the
// grid is too small for that), until f returns true.
template <class F> void for_rods_near(const Domain& d, const RodGrid& g, double x, double y, F f) {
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
      if (d.periodic) {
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

bool rod_fits(const Model& m, const Domain& d, const State& s, const RodGrid& g, int candidate) {
  const Vec3& p = s.rods.position[candidate];
  const Vec3& a = s.rods.axis[candidate];
  for (std::size_t k = 0; k < m.rod.offset.size(); ++k)
    if (!inside_domain(d, p.x() + m.rod.offset[k] * a.x(), p.y() + m.rod.offset[k] * a.y(),
                       m.rod.radius[k]))
      return false;
  bool clash = false;
  for_rods_near(d, g, p.x(), p.y(), [&](int other) {
    for (std::size_t k = 0; k < m.rod.offset.size() && !clash; ++k)
      clash = disks_overlap(m, d, s, other, p.x() + m.rod.offset[k] * a.x(),
                            p.y() + m.rod.offset[k] * a.y(), m.rod.radius[k]);
    return clash;
  });
  return !clash;
}

// Places the rods by RSA in d; returns the index of the first rod that did not fit, or
// rod_count when all did.
std::size_t place_rods(const Model& m, const Domain& d, State& s) {
  s.rods.resize(m.rod_count);
  if (!m.rod_count)
    return 0;
  RodGrid grid(d.side, m.rod.length);
  const double z = m.base_height(0) + m.rod.radius.front();
  constexpr int kAttempts = 20000;
  for (std::size_t r = 0; r < m.rod_count; ++r) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
      const double x = uniform(m, r, attempt, 0) * d.side;
      const double y = uniform(m, r, attempt, 1) * d.side;
      const double heading = m.initial == InitialCondition::aligned
                                 ? 0.0
                                 : 2 * std::numbers::pi * uniform(m, r, attempt, 2);
      s.rods.position[r] = Vec3(x, y, z);
      s.rods.axis[r] = Vec3(std::cos(heading), std::sin(heading), 0);
      placed = rod_fits(m, d, s, grid, int(r));
    }
    if (!placed)
      return r;
    grid.cells[grid.index(s.rods.position[r].x(), s.rods.position[r].y())].push_back(int(r));
  }
  return m.rod_count;
}

std::vector<Vec3> lattice_sites(const Model& m, const Domain& d, const State& s, double spacing) {
  const double r = m.bead_radius;
  const int columns = std::max(1, int(std::floor(d.side / spacing)));
  int rows = std::max(1, int(std::floor(d.side / (spacing * std::sqrt(3.0) / 2))));
  if (d.periodic && rows % 2)
    --rows; // an even row count keeps the lattice periodic
  const double sx = d.side / columns, sy = d.side / rows;
  RodGrid grid(d.side, m.rod.length);
  for (std::size_t rod = 0; rod < s.rods.size(); ++rod)
    grid.cells[grid.index(s.rods.position[rod].x(), s.rods.position[rod].y())].push_back(int(rod));
  std::vector<Vec3> sites;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < columns; ++col) {
      const double x = (col + 0.5 * (row % 2) + 0.25) * sx, y = (row + 0.5) * sy;
      if (!inside_domain(d, x, y, r))
        continue;
      bool clash = false;
      if (m.rod_count)
        for_rods_near(d, grid, x, y,
                      [&](int rod) { return clash = disks_overlap(m, d, s, rod, x, y, r); });
      if (!clash)
        sites.emplace_back(x, y, 0);
    }
  return sites;
}

// Beads on a random subset of `sites` (at least bead_count of them), at random heights in the
// lower half of the gap.
void beads_on(const Model& m, State& s, std::vector<Vec3> sites) {
  s.beads.resize(m.bead_count);
  for (std::size_t i = 0; i < m.bead_count; ++i) { // partial Fisher-Yates shuffle
    const std::size_t j =
        i + std::size_t(uniform(m, m.rod_count + i, 0, 0) * double(sites.size() - i));
    std::swap(sites[i], sites[std::min(j, sites.size() - 1)]);
    const double lift = 0.5 * (m.gap - 2 * m.bead_radius) * uniform(m, m.rod_count + i, 0, 1);
    s.beads.position[i] = Vec3(sites[i].x(), sites[i].y(), m.base_height(0) + m.bead_radius + lift);
  }
}

// Places the beads on free lattice sites of d; returns the number of free sites found (the
// beads are placed when that is >= bead_count).
std::size_t place_beads(const Model& m, const Domain& d, State& s) {
  // The widest triangular lattice that still leaves about 10 % spare free sites: beads start as
  // far apart as the area fraction allows, not in touching rows.
  const double densest = 2 * m.bead_radius + kMargin;
  const double area = d.periodic ? d.side * d.side : std::numbers::pi * d.outer * d.outer;
  double spacing = std::max(densest, std::sqrt(area * 2 / std::sqrt(3.0) / (1.1 * m.bead_count)));
  std::vector<Vec3> sites = lattice_sites(m, d, s, spacing);
  while (sites.size() < std::size_t(1.05 * double(m.bead_count)) && spacing > densest) {
    spacing = std::max(densest, 0.98 * spacing);
    sites = lattice_sites(m, d, s, spacing);
  }
  const std::size_t found = sites.size();
  if (found >= m.bead_count)
    beads_on(m, s, std::move(sites));
  return found;
}

// ---------------------------------------------------------------------------------------------
// Dense rods: compression by overlap projection and Monte Carlo.

class RodCompression {
public:
  RodCompression(const Model& m, State& s, double scale)
      : m_(m), s_(s), scale_(scale), d_(scaled_domain(m, scale)), nr_(m.rod_count),
        k_(m.rod.offset.size()), ex_(nr_ * k_), ey_(nr_ * k_) {
    // Inverse mass and moment of inertia of a uniform bar (the scale cancels in the projection);
    // aligned rods do not turn.
    inv_inertia_ =
        m.initial == InitialCondition::aligned ? 0.0 : 12 / (m.rod.length * m.rod.length);
    for (std::size_t k = 0; k < k_; ++k) {
      reach_max_ = std::max(reach_max_, 2 * m.rod.radius[k] + kMargin);
      max_offset_ = std::max(max_offset_, std::abs(m.rod.offset[k]));
      max_radius_ = std::max(max_radius_, m.rod.radius[k]);
    }
    for (std::size_t i = 0; i < nr_; ++i)
      place_elements(i);
    moved_.assign(nr_, 0);
  }

  // Compresses to scale 1; false when the projection stops converging (the budget is counted in
  // passes, so that the outcome does not depend on the machine).
  bool run() {
    constexpr int kMaxPasses = 40000, kQuickStep = 10, kStuckStep = 40, kSweeps = 3;
    constexpr double kMinStep = 1e-5, kMaxStep = 0.02;
    int since_step = 0;
    for (int pass = 0; pass < kMaxPasses; ++pass) {
      if (projection_pass() == 0) {
        for (int k = 0; k < kSweeps; ++k)
          mc_sweep();
        if (scale_ == 1.0)
          return true;
        if (since_step <= kQuickStep)
          step_ = std::min(kMaxStep, 1.3 * step_);
        compress(std::max(1 / scale_, 1 - step_));
        since_step = 0;
      } else if (++since_step > kStuckStep) {
        step_ *= 0.5; // undo half of the last step, then take smaller ones
        if (step_ < kMinStep)
          return false;
        compress(1 + step_);
        since_step = 0;
      }
    }
    return false;
  }

  double scale() const { return scale_; }

  // Periodic centres back into the box.
  void wrap_centres() {
    for (Vec3& p : s_.rods.position) {
      p.x() = wrap(p.x());
      p.y() = wrap(p.y());
    }
  }

private:
  // Monte Carlo moves: at most kMaxMove in x and in y and kMaxTurn, so that a sweep can use the
  // cells binned at its start.
  static constexpr double kMaxMove = 0.1, kMaxTurn = 0.05; // mm, rad
  // Between two cell lists of the projection, no sphere moves further than this.
  static constexpr double kSkin = 0.1; // mm

  struct Overlap {
    int a, b; // elements (sphere k of rod i is i * k_ + k); b < 0: a wall (-1 outer, -2 inner)
  };

  double wrap(double v) const { return d_.periodic ? v - d_.side * std::floor(v / d_.side) : v; }
  // Minimum image of a difference of two wrapped coordinates.
  double image(double v) const {
    if (!d_.periodic)
      return v;
    return v > 0.5 * d_.side ? v - d_.side : v < -0.5 * d_.side ? v + d_.side : v;
  }

  void place_elements(std::size_t i) {
    const Vec3& p = s_.rods.position[i];
    const Vec3& a = s_.rods.axis[i];
    for (std::size_t k = 0; k < k_; ++k) {
      ex_[i * k_ + k] = p.x() + m_.rod.offset[k] * a.x();
      ey_[i * k_ + k] = p.y() + m_.rod.offset[k] * a.y();
    }
  }

  // Scales every centre by g about the origin, the domain with them; the last step lands on
  // scale 1 exactly.
  void compress(double g) {
    const bool last = g < 1 && g * scale_ <= 1.0;
    if (last)
      g = 1 / scale_;
    scale_ = last ? 1.0 : scale_ * g;
    d_ = scaled_domain(m_, scale_);
    rebin_ = true;
    for (std::size_t i = 0; i < nr_; ++i) {
      s_.rods.position[i].x() *= g;
      s_.rods.position[i].y() *= g;
      place_elements(i);
    }
  }

  // Cell list of the elements (CSR, cells at least min_cell wide), with each cell's wrapped
  // positions, reaches (radius + margin) and rods stored contiguously.
  void bin(double min_cell) {
    n_ = std::max(1, int(d_.side / min_cell));
    if (d_.periodic && n_ < 3)
      n_ = 1; // a cell's neighbours would repeat: one cell, minimum image per pair
    cell_ = d_.side / n_;
    const std::size_t cells = std::size_t(n_) * n_, n = ex_.size();
    start_.assign(cells + 1, 0);
    stamp_.assign(cells, 0);
    stamp_now_ = 0;
    cell_of_.resize(n);
    for (std::size_t e = 0; e < n; ++e) {
      const int cx = std::clamp(int(std::floor(wrap(ex_[e]) / cell_)), 0, n_ - 1);
      const int cy = std::clamp(int(std::floor(wrap(ey_[e]) / cell_)), 0, n_ - 1);
      cell_of_[e] = cy * n_ + cx;
      ++start_[std::size_t(cell_of_[e]) + 1];
    }
    for (std::size_t c = 0; c < cells; ++c)
      start_[c + 1] += start_[c];
    fill_.assign(start_.begin(), start_.end() - 1);
    items_.resize(n);
    slot_.resize(n);
    cx_.resize(n);
    cy_.resize(n);
    cr_.resize(n);
    cb_.resize(n);
    for (std::size_t i = 0, e = 0; i < nr_; ++i)
      for (std::size_t k = 0; k < k_; ++k, ++e) {
        const int q = fill_[std::size_t(cell_of_[e])]++;
        items_[q] = int(e);
        slot_[e] = q;
        cx_[q] = wrap(ex_[e]);
        cy_[q] = wrap(ey_[e]);
        cr_[q] = m_.rod.radius[k] + kMargin;
        cb_[q] = int(i);
      }
  }

  // Calls f(c2, shift_x, shift_y) for cell c's neighbours: all nine, or (forward) c itself and
  // the four after it, each pair of cells once. The shift is added to the neighbour's positions
  // to make them the images nearest to c.
  template <class F> void for_neighbour_cells(int c, bool forward, F f) const {
    constexpr int kAll[9][2] = {{-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {0, 0},
                                {1, 0},   {-1, 1}, {0, 1},  {1, 1}};
    const int cx = c % n_, cy = c / n_;
    for (int o = forward ? 4 : 0; o < 9; ++o) {
      const int ox = kAll[o][0], oy = kAll[o][1];
      if (n_ == 1 && (ox || oy))
        continue;
      int ix = cx + ox, iy = cy + oy;
      double sx = 0, sy = 0;
      if (d_.periodic && n_ > 1) {
        if (ix < 0 || ix >= n_) {
          sx = ix < 0 ? -d_.side : d_.side;
          ix = (ix + n_) % n_;
        }
        if (iy < 0 || iy >= n_) {
          sy = iy < 0 ? -d_.side : d_.side;
          iy = (iy + n_) % n_;
        }
      } else if (ix < 0 || iy < 0 || ix >= n_ || iy >= n_) {
        continue;
      }
      f(iy * n_ + ix, sx, sy);
    }
  }

  // The overlaps of the current positions: pairs of spheres of different rods (each once), then
  // spheres crossing a wall. After a compression step or a sweep, every pair in a fresh cell
  // list; after a projection pass, only the spheres of the rods it moved (the others kept their
  // distances), in the same cells while no sphere has moved more than kSkin since they were made.
  void find_overlaps() {
    overlaps_.clear();
    if (rebin_) {
      bin(reach_max_ + 2 * kSkin);
      base_x_ = ex_;
      base_y_ = ey_;
      rebin_ = false;
      const int cells = n_ * n_;
      for (int c = 0; c < cells; ++c)
        for_neighbour_cells(c, true, [&](int c2, double sx, double sy) {
          for (int q = start_[c]; q < start_[c + 1]; ++q)
            for (int p = c2 == c ? q + 1 : start_[c2]; p < start_[c2 + 1]; ++p) {
              if (cb_[p] == cb_[q])
                continue;
              double dx = cx_[q] - cx_[p] - sx, dy = cy_[q] - cy_[p] - sy;
              if (n_ == 1) {
                dx = image(dx);
                dy = image(dy);
              }
              const double reach = cr_[q] + cr_[p] - kMargin;
              if (dx * dx + dy * dy < reach * reach)
                overlaps_.push_back({items_[q], items_[p]});
            }
        });
      for (std::size_t e = 0; e < ex_.size(); ++e)
        wall_overlaps(e);
    } else {
      for (std::size_t i = 0; i < nr_; ++i) {
        if (!moved_[i])
          continue;
        const Vec3& c = s_.rods.position[i];
        const Vec3& a = s_.rods.axis[i];
        for_overlapping(i, wrap(c.x()), wrap(c.y()), a.x(), a.y(), [&](int p, std::size_t k) {
          const std::size_t j = std::size_t(cb_[p]);
          if (!moved_[j] || j > i) // a pair of moved rods is listed from the first
            overlaps_.push_back({int(i * k_ + k), items_[p]});
          return false;
        });
        for (std::size_t e = i * k_; e < (i + 1) * k_; ++e)
          wall_overlaps(e);
      }
      // In cell order, as a full pass: corrections then sweep across the box.
      std::sort(overlaps_.begin(), overlaps_.end(), [&](const Overlap& u, const Overlap& v) {
        const int cu = cell_of_[std::size_t(u.a)], cv = cell_of_[std::size_t(v.a)];
        return cu != cv ? cu < cv : u.a != v.a ? u.a < v.a : u.b < v.b;
      });
    }
    std::fill(moved_.begin(), moved_.end(), 0);
  }

  void wall_overlaps(std::size_t e) {
    if (d_.periodic)
      return;
    const double dx = ex_[e] - d_.centre, dy = ey_[e] - d_.centre;
    const double rho = std::sqrt(dx * dx + dy * dy), r = m_.rod.radius[e % k_];
    if (rho + r > d_.outer - kMargin)
      overlaps_.push_back({int(e), -1});
    if (d_.annulus && rho - r < d_.inner + kMargin)
      overlaps_.push_back({int(e), -2});
  }

  // Lever of a push along n at element e of rod i, and the rod's inverse effective mass there.
  double inverse_mass(std::size_t i, std::size_t e, double nx, double ny, double& lever) const {
    const Vec3& p = s_.rods.position[i];
    lever = (ex_[e] - p.x()) * ny - (ey_[e] - p.y()) * nx;
    return 1 + lever * lever * inv_inertia_;
  }

  // Moves rod i by lambda along n (slides by lambda n, turns by lambda * lever * inv_inertia).
  void push(std::size_t i, double lambda, double nx, double ny, double lever) {
    Vec3& p = s_.rods.position[i];
    p.x() += lambda * nx;
    p.y() += lambda * ny;
    if (inv_inertia_ > 0) {
      const double turn = lambda * lever * inv_inertia_;
      Vec3& a = s_.rods.axis[i];
      const double c = std::cos(turn), sn = std::sin(turn);
      const double ax = c * a.x() - sn * a.y(), ay = sn * a.x() + c * a.y();
      const double norm = std::sqrt(ax * ax + ay * ay);
      a = Vec3(ax / norm, ay / norm, 0);
    }
    place_elements(i);
    moved_[i] = 1;
    if (rebin_)
      return;
    for (std::size_t e = i * k_; e < (i + 1) * k_; ++e) {
      cx_[slot_[e]] = wrap(ex_[e]);
      cy_[slot_[e]] = wrap(ey_[e]);
      const double dx = ex_[e] - base_x_[e], dy = ey_[e] - base_y_[e];
      if (dx * dx + dy * dy > kSkin * kSkin)
        rebin_ = true;
    }
  }

  // One Gauss-Seidel pass over the overlaps found at its start, in their order, each with the
  // positions as they are by then; returns the number found.
  std::size_t projection_pass() {
    // Pushed beyond contact, so that the next small step does not touch again; small when the
    // steps are (dense states), never below rounding.
    const double slack = std::clamp(step_ * 1.0, 1e-4, 1e-2); // mm
    find_overlaps();
    for (const Overlap& o : overlaps_) {
      const std::size_t e = std::size_t(o.a), i = e / k_;
      const double re = m_.rod.radius[e % k_];
      double nx, ny, depth;
      if (o.b < 0) {
        const double dx = ex_[e] - d_.centre, dy = ey_[e] - d_.centre;
        const double rho = std::sqrt(dx * dx + dy * dy);
        const double ux = rho > 0 ? dx / rho : 1, uy = rho > 0 ? dy / rho : 0;
        const bool outer = o.b == -1; // pushed inwards; from the inner wall outwards
        depth = outer ? rho + re - (d_.outer - kMargin) : d_.inner + kMargin + re - rho;
        nx = outer ? -ux : ux;
        ny = outer ? -uy : uy;
        if (depth + slack <= 0)
          continue;
        double lever;
        const double w = inverse_mass(i, e, nx, ny, lever);
        push(i, (depth + slack) / w, nx, ny, lever);
        continue;
      }
      const std::size_t f = std::size_t(o.b), j = f / k_;
      const double dx = image(wrap(ex_[e]) - wrap(ex_[f]));
      const double dy = image(wrap(ey_[e]) - wrap(ey_[f]));
      const double dist = std::sqrt(dx * dx + dy * dy);
      depth = re + m_.rod.radius[f % k_] + kMargin + slack - dist;
      if (depth <= 0)
        continue;
      nx = dist > 0 ? dx / dist : 1;
      ny = dist > 0 ? dy / dist : 0;
      double li, lj;
      const double wi = inverse_mass(i, e, nx, ny, li), wj = inverse_mass(j, f, nx, ny, lj);
      const double lambda = depth / (wi + wj);
      push(i, lambda, nx, ny, li);
      push(j, -lambda, nx, ny, lj);
    }
    return overlaps_.size();
  }

  // Calls f(p, k) for each sphere p of another rod (a slot of the cell list) that overlaps sphere
  // k of rod i with its centre at the wrapped point (x, y) and axis (ax, ay), until f returns
  // true. Each sphere in the cells around the rod's binned spheres is first tested against the
  // rod's axis segment, then against the rod's spheres level with it. Valid while every sphere is
  // within half the cell width less the largest reach of where it was binned.
  template <class F>
  void for_overlapping(std::size_t i, double x, double y, double ax, double ay, F f) {
    ++stamp_now_;
    near_cells_.clear();
    int last = -1;
    for (std::size_t e = i * k_; e < (i + 1) * k_; ++e) {
      if (cell_of_[e] == last)
        continue;
      last = cell_of_[e];
      for_neighbour_cells(last, false, [&](int c2, double, double) {
        if (stamp_[std::size_t(c2)] != stamp_now_) {
          stamp_[std::size_t(c2)] = stamp_now_;
          near_cells_.push_back(c2);
        }
      });
    }
    const double lo = m_.rod.offset.front() - reach_max_, hi = m_.rod.offset.back() + reach_max_;
    for (int c2 : near_cells_)
      for (int p = start_[c2]; p < start_[c2 + 1]; ++p) {
        if (std::size_t(cb_[p]) == i)
          continue;
        const double dx = image(cx_[p] - x), dy = image(cy_[p] - y);
        const double along = dx * ax + dy * ay, across = dy * ax - dx * ay;
        if (along < lo || along > hi || std::abs(across) >= max_radius_ + cr_[p])
          continue;
        for (std::size_t k = 0; k < k_; ++k) {
          const double reach = m_.rod.radius[k] + cr_[p], u = along - m_.rod.offset[k];
          if (u * u + across * across < reach * reach && f(p, k))
            return;
        }
      }
  }

  bool outside_walls(std::size_t k, double x, double y) const {
    if (d_.periodic)
      return false;
    const double dx = x - d_.centre, dy = y - d_.centre;
    const double rho = std::sqrt(dx * dx + dy * dy), r = m_.rod.radius[k];
    return rho + r > d_.outer - kMargin || (d_.annulus && rho - r < d_.inner + kMargin);
  }

  // One sweep of hard-particle Monte Carlo: each rod in id order tries a random translation
  // and turn about its centre, accepted when it overlaps nothing. Move sizes adapt towards
  // 30-50 % acceptance. Draws: Philox (seed, rod id, 2^40 + sweep), apart from the RSA's.
  void mc_sweep() {
    bin(reach_max_ + 2 * (std::sqrt(2.0) * kMaxMove + kMaxTurn * max_offset_) + 1e-9);
    rebin_ = true; // the projection's cells are narrower
    const std::uint64_t counter = (std::uint64_t(1) << 40) + sweeps_++;
    std::size_t accepted = 0;
    trial_x_.resize(k_);
    trial_y_.resize(k_);
    for (std::size_t i = 0; i < nr_; ++i) {
      const auto w = random_words(m_.seed, RandomStream::initial_condition, i, counter);
      const double dx = move_ * (2 * unit_interval(w[0]) - 1);
      const double dy = move_ * (2 * unit_interval(w[1]) - 1);
      const double dt = inv_inertia_ > 0 ? turn_ * (2 * unit_interval(w[2]) - 1) : 0.0;
      const Vec3& p = s_.rods.position[i];
      const Vec3& a = s_.rods.axis[i];
      const double c = std::cos(dt), sn = std::sin(dt);
      const double ax = dt != 0 ? c * a.x() - sn * a.y() : a.x();
      const double ay = dt != 0 ? sn * a.x() + c * a.y() : a.y();
      for (std::size_t k = 0; k < k_; ++k) {
        trial_x_[k] = wrap(p.x() + dx + m_.rod.offset[k] * ax);
        trial_y_[k] = wrap(p.y() + dy + m_.rod.offset[k] * ay);
      }
      bool blocked = false;
      for (std::size_t k = 0; k < k_ && !blocked; ++k)
        blocked = outside_walls(k, trial_x_[k], trial_y_[k]);
      if (!blocked)
        for_overlapping(i, wrap(p.x() + dx), wrap(p.y() + dy), ax, ay,
                        [&](int, std::size_t) { return blocked = true; });
      if (blocked)
        continue;
      ++accepted;
      s_.rods.position[i] = Vec3(p.x() + dx, p.y() + dy, p.z());
      if (dt != 0)
        s_.rods.axis[i] = Vec3(ax, ay, 0);
      place_elements(i);
      for (std::size_t k = 0; k < k_; ++k) {
        cx_[slot_[i * k_ + k]] = trial_x_[k];
        cy_[slot_[i * k_ + k]] = trial_y_[k];
      }
    }
    const double rate = double(accepted) / double(nr_);
    const double factor = rate > 0.5 ? 1.2 : rate < 0.3 ? 0.8 : 1.0;
    move_ = std::min(kMaxMove, factor * move_);
    turn_ = std::min(kMaxTurn, factor * turn_);
  }

  const Model& m_;
  State& s_;
  double scale_;
  Domain d_;
  std::size_t nr_, k_;
  std::vector<double> ex_, ey_; // sphere centres, rod-major (sphere k of rod i at i * k_ + k)
  double inv_inertia_ = 0, reach_max_ = 0, max_offset_ = 0;
  double step_ = 0.005;              // compression per step
  double move_ = 0.05, turn_ = 0.02; // Monte Carlo move sizes, mm and rad
  std::uint64_t sweeps_ = 0;
  int n_ = 1;
  double cell_ = 0;
  std::vector<int> start_, fill_, items_, slot_, cell_of_, cb_;
  std::vector<double> cx_, cy_, cr_, trial_x_, trial_y_;
  std::vector<Overlap> overlaps_;
  std::vector<double> base_x_, base_y_; // sphere centres when the projection's cells were made
  std::vector<char> moved_;             // rods moved by the current projection pass
  bool rebin_ = true;
  std::vector<int> stamp_, near_cells_; // cells already listed for the current Monte Carlo trial
  int stamp_now_ = 0;
  double max_radius_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Dense beads: sequential deposition around the placed rods.

class Deposition {
public:
  Deposition(const Model& m, const Domain& d, const State& s)
      : d_(d), r_(m.bead_radius), contact_(2 * m.bead_radius + kMargin + kTouch) {
    double rod_radius = 0;
    for (double r : m.rod.radius)
      rod_radius = std::max(rod_radius, r);
    const double reach_max = r_ + std::max(r_, s.rods.size() ? rod_radius : 0.0) + kMargin;
    // Cells wide enough that a candidate's two partners, and anything that could block it, lie
    // in the 3 x 3 cells around it.
    n_ = std::max(1, int(d.side / (contact_ + reach_max)));
    if (d.periodic && n_ < 3)
      n_ = 1;
    cell_ = d.side / n_;
    cells_.resize(std::size_t(n_) * n_);
    for (std::size_t i = 0; i < s.rods.size(); ++i)
      for (std::size_t k = 0; k < m.rod.offset.size(); ++k) {
        const Vec3& p = s.rods.position[i];
        const Vec3& a = s.rods.axis[i];
        add(p.x() + m.rod.offset[k] * a.x(), p.y() + m.rod.offset[k] * a.y(), m.rod.radius[k]);
      }
    rod_spheres_ = x_.size();
  }

  // Deposits beads until no free position is left; returns their centres in deposition order.
  // seed_x: where the first bead touches the floor line (periodic box).
  std::vector<Vec3> run(double seed_x) {
    if (d_.periodic)
      push(seed_x, 0);
    else
      push(d_.centre, d_.centre - (d_.outer - r_ - kMargin - kTouch));
    for (std::size_t e = 0; e < rod_spheres_; ++e)
      boundary_candidates(x_[e], y_[e], r_ + radius_[e] + kMargin + kTouch);
    std::vector<Vec3> beads;
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), later);
      const Candidate c = heap_.back();
      heap_.pop_back();
      if (!fits(c.x, c.y))
        continue;
      beads.emplace_back(c.x, c.y, 0);
      const std::size_t self = add(c.x, c.y, r_);
      neighbour_candidates(self);
      boundary_candidates(c.x, c.y, contact_);
    }
    return beads;
  }

private:
  static constexpr double kTouch = 1e-7; // mm added to every contact distance against rounding
  struct Candidate {
    double key, x, y;
    std::uint64_t order;
  };
  // Heap order: lowest key (height) first, then lowest x, then first generated.
  static bool later(const Candidate& a, const Candidate& b) {
    if (a.key != b.key)
      return a.key > b.key;
    if (a.x != b.x)
      return a.x > b.x;
    return a.order > b.order;
  }

  double wrap(double v) const { return d_.periodic ? v - d_.side * std::floor(v / d_.side) : v; }
  int cell_index(double x, double y) const {
    const int cx = std::clamp(int(std::floor(x / cell_)), 0, n_ - 1);
    const int cy = std::clamp(int(std::floor(y / cell_)), 0, n_ - 1);
    return cy * n_ + cx;
  }

  std::size_t add(double x, double y, double r) {
    x_.push_back(wrap(x));
    y_.push_back(wrap(y));
    radius_.push_back(r);
    cells_[std::size_t(cell_index(x_.back(), y_.back()))].push_back(int(x_.size() - 1));
    return x_.size() - 1;
  }

  // Calls f(disk) for the disks in the 3 x 3 cells around the wrapped point (x, y) until f
  // returns true.
  template <class F> void for_near(double x, double y, F f) const {
    const int c = cell_index(x, y), cx = c % n_, cy = c / n_;
    for (int oy = -1; oy <= 1; ++oy)
      for (int ox = -1; ox <= 1; ++ox) {
        if (n_ == 1 && (ox || oy))
          continue;
        int ix = cx + ox, iy = cy + oy;
        if (d_.periodic) {
          ix = (ix + n_) % n_;
          iy = (iy + n_) % n_;
        } else if (ix < 0 || iy < 0 || ix >= n_ || iy >= n_) {
          continue;
        }
        for (int e : cells_[std::size_t(iy) * n_ + ix])
          if (f(std::size_t(e)))
            return;
      }
  }

  bool fits(double x, double y) const {
    if (!inside_domain(d_, x, y, r_))
      return false;
    bool clash = false;
    for_near(x, y, [&](std::size_t e) {
      const double dx = periodic_delta(d_, x - x_[e]), dy = periodic_delta(d_, y - y_[e]);
      const double reach = r_ + radius_[e] + kMargin;
      return clash = dx * dx + dy * dy < reach * reach;
    });
    return !clash;
  }

  void push(double x, double y) {
    x = wrap(x);
    y = wrap(y); // in the periodic box the deposit meets the floor row again from below
    if (!fits(x, y))
      return;
    heap_.push_back({y, x, y, order_++});
    std::push_heap(heap_.begin(), heap_.end(), later);
  }

  // Candidates at distance a from (px, py) and b from (qx, qy) (minimum image).
  void touching(double px, double py, double a, double qx, double qy, double b) {
    const double dx = periodic_delta(d_, qx - px), dy = periodic_delta(d_, qy - py);
    const double dd = dx * dx + dy * dy;
    if (dd <= 0 || dd > (a + b) * (a + b) || dd < (a - b) * (a - b))
      return;
    const double dist = std::sqrt(dd), l = (a * a - b * b + dd) / (2 * dist);
    const double h = std::sqrt(std::max(0.0, a * a - l * l));
    const double ux = dx / dist, uy = dy / dist;
    push(px + l * ux - h * uy, py + l * uy + h * ux);
    push(px + l * ux + h * uy, py + l * uy - h * ux);
  }

  // Candidates touching the new bead and one of the disks near it.
  void neighbour_candidates(std::size_t self) {
    near_.clear();
    for_near(x_[self], y_[self], [&](std::size_t e) {
      if (e != self)
        near_.push_back(e);
      return false;
    });
    for (std::size_t e : near_)
      touching(x_[self], y_[self], contact_, x_[e], y_[e], r_ + radius_[e] + kMargin + kTouch);
  }

  // Candidates touching a disk at (x, y) (at centre distance `reach`) and the floor line y = 0
  // (periodic box) or a wall.
  void boundary_candidates(double x, double y, double reach) {
    if (d_.periodic) {
      const double h = periodic_delta(d_, y);
      if (std::abs(h) < reach) {
        const double w = std::sqrt(reach * reach - h * h);
        push(x - w, 0);
        push(x + w, 0);
      }
      return;
    }
    const double c = d_.centre, rho = std::hypot(x - c, y - c);
    const double outer = d_.outer - r_ - kMargin - kTouch;
    if (rho + reach > outer)
      touching(c, c, outer, x, y, reach);
    const double inner = d_.inner + r_ + kMargin + kTouch;
    if (d_.annulus && rho - reach < inner)
      touching(c, c, inner, x, y, reach);
  }

  Domain d_;
  double r_, contact_;
  int n_ = 1;
  double cell_ = 0;
  std::vector<double> x_, y_, radius_; // rod spheres, then the deposited beads (wrapped)
  std::size_t rod_spheres_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<Candidate> heap_;
  std::vector<std::size_t> near_;
  std::uint64_t order_ = 0;
};

std::string fraction(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v);
  return text;
}

void place_dense_rods(const Model& m, State& s, double phi_r) {
  const double start = m.initial == InitialCondition::aligned ? kStartAligned : kStartRandom;
  double scale = std::sqrt(std::max(1.0, phi_r / start));
  for (int tries = 0; place_rods(m, scaled_domain(m, scale), s) < m.rod_count; ++tries) {
    if (tries == 10)
      throw std::runtime_error(
          "cannot place " + std::to_string(m.rod_count) + " rods without overlap even at Phi_r = " +
          fraction(phi_r / (scale * scale)) + ": lower /rods/area_fraction or /rods/count");
    scale *= 1.1;
  }
  RodCompression compression(m, s, scale);
  if (!compression.run())
    throw std::runtime_error(
        "cannot place " + std::to_string(m.rod_count) + " rods without overlap: compression " +
        "stalled at Phi_r = " + fraction(phi_r / (compression.scale() * compression.scale())) +
        " of " + fraction(phi_r) + "; lower /rods/area_fraction or /rods/count");
  compression.wrap_centres();
}

} // namespace

State make_initial_state(const Model& m) {
  State s;
  const Domain domain = scaled_domain(m, 1.0);
  const double area = domain_area(m);
  const double phi_r = double(m.rod_count) * m.rod.projected_area / area;
  const double rsa = m.initial == InitialCondition::aligned ? kRsaAligned : kRsaRandom;
  if (phi_r > rsa || place_rods(m, domain, s) < m.rod_count)
    place_dense_rods(m, s, phi_r);
  s.beads.resize(m.bead_count);
  if (m.bead_count && place_beads(m, domain, s) < m.bead_count) {
    std::vector<Vec3> sites =
        Deposition(m, domain, s).run(uniform(m, m.rod_count, 1, 0) * domain.side);
    if (sites.size() < m.bead_count) {
      const double bead_area = std::numbers::pi * m.bead_radius * m.bead_radius;
      throw std::runtime_error("cannot place " + std::to_string(m.bead_count) + " beads: only " +
                               std::to_string(sites.size()) + " fit (Phi_b <= " +
                               fraction(double(sites.size()) * bead_area / area) + " at Phi_r = " +
                               fraction(phi_r) + "); lower /beads/area_fraction or /beads/count");
    }
    beads_on(m, s, std::move(sites));
  }
  return s;
}

} // namespace rodbead
