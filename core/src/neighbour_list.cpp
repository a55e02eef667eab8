// Cell-list construction of the Verlet pair list and its drift bound; see neighbour_list.hpp.
#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "bodies.hpp"

namespace rodbead {
namespace {

struct Grid {
  int cells_per_side;
  double origin, cell;
};

Grid make_grid(const NeighbourList& list, double reach) {
  if (list.periodic) {
    const int n = std::max(3, int(std::floor(list.box / reach)));
    return {n, 0, list.box / n};
  }
  double lo = 0, hi = list.box;
  for (const Centre& c : list.build_centre) { // particles stay inside the lateral wall
    lo = std::min({lo, c[0], c[1]});
    hi = std::max({hi, c[0], c[1]});
  }
  const int n = std::max(1, int(std::floor((hi - lo) / reach)));
  return {n, lo, (hi - lo) / n * (1 + 1e-12)};
}

// The sphere's coordinate v wrapped into the box (periodic) or from the grid's origin, and the
// number of box sides taken off (0 without periodicity).
double wrapped(double v, const Grid& g, const NeighbourList& list, std::int32_t& image) {
  if (!list.periodic) {
    image = 0;
    return v - g.origin;
  }
  const double k = std::floor(v / list.box);
  image = std::int32_t(k);
  return v - list.box * k;
}

int cell_coord(double u, const Grid& g) {
  return std::clamp(int(u / g.cell), 0, g.cells_per_side - 1);
}

// Files every sphere under its cell, and copies what the pair search reads into `binned`, in
// cell order (contiguous per cell), each cell's spheres in index order: the build is
// deterministic.
void bin_spheres(const Spheres& s, const Grid& g, NeighbourList& list) {
  const int n = g.cells_per_side;
  list.cell_start.assign(std::size_t(n) * n + 1, 0);
  list.sphere_cell.resize(s.size());
  list.binned.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Centre& c = list.build_centre[i];
    std::int32_t image_x, image_y;
    const double x = wrapped(c[0], g, list, image_x), y = wrapped(c[1], g, list, image_y);
    list.sphere_cell[i] = cell_coord(y, g) * n + cell_coord(x, g);
    ++list.cell_start[list.sphere_cell[i] + 1];
    list.binned[i] = {x, y, s.radius(i), s.body(i), std::int32_t(i), image_x, image_y};
  }
  std::partial_sum(list.cell_start.begin(), list.cell_start.end(), list.cell_start.begin());
  list.cell_fill.assign(list.cell_start.begin(), list.cell_start.end() - 1);
  list.binned_scratch.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    list.binned_scratch[list.cell_fill[list.sphere_cell[i]]++] = list.binned[i];
  std::swap(list.binned, list.binned_scratch);
}

// The pairs of the spheres of `cell` with the binned spheres [first, last) (cells that are
// contiguous in cell order), whose wrapped positions are moved by (wrap_x, wrap_y) box sides to
// lie next to `cell`; with `self`, the range starts at `cell` itself and each sphere is paired
// with those after it. A pair is kept as (lower index, higher index), with the periodic shift, a
// whole number of box sides, to add to the higher's unwrapped centre.
void add_cell_pairs(NeighbourList& list, int cell, int first, int last, int wrap_x, int wrap_y,
                    bool self) {
  const std::vector<NeighbourList::BinnedSphere>& binned = list.binned;
  const double box = list.box;
  for (int ka = list.cell_start[cell]; ka < list.cell_start[cell + 1]; ++ka) {
    const NeighbourList::BinnedSphere& a = binned[std::size_t(ka)];
    for (int kb = self ? ka + 1 : first; kb < last; ++kb) {
      const NeighbourList::BinnedSphere& b = binned[std::size_t(kb)];
      if (a.body == b.body)
        continue;
      const double dx = b.x + wrap_x * box - a.x, dy = b.y + wrap_y * box - a.y;
      const double reach = a.radius + b.radius, listed = reach + list.skin;
      // (The tolerance keeps a pair that rounding in the wrapped frame would put just outside.)
      if (dx * dx + dy * dy > listed * listed * (1 + 1e-12))
        continue;
      // b's unwrapped centre + (wrap + a's image - b's image) box sides is a's neighbour.
      const int sx = wrap_x + a.image_x - b.image_x, sy = wrap_y + a.image_y - b.image_y;
      if (a.sphere < b.sphere)
        list.pairs.push_back({a.sphere, b.sphere, box * sx, box * sy, reach});
      else
        list.pairs.push_back({b.sphere, a.sphere, -box * sx, -box * sy, reach});
    }
  }
}

// Each cell against itself and half of its neighbours (the other half finds it), so every pair
// of cells is visited once (with at least 3 cells per side when periodic). Away from the grid's
// left and right edges, the cell and its right neighbour are one range of the binned spheres, and
// the three cells above are another (cells are in row-major order), so the search runs two loops
// per sphere instead of five; the pairs, sorted afterwards, are the same.
void collect_pairs(const Grid& g, NeighbourList& list) {
  static constexpr int kHalfStencil[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  const int n = g.cells_per_side;
  list.pairs.clear();
  for (int cy = 0; cy < n; ++cy)
    for (int cx = 0; cx < n; ++cx) {
      const int cell = cy * n + cx;
      if (cx >= 1 && cx + 1 < n && (cy + 1 < n || list.periodic)) {
        const int above = (cy + 1 < n ? cy + 1 : 0) * n + cx;
        add_cell_pairs(list, cell, 0, list.cell_start[cell + 2], 0, 0, true);
        add_cell_pairs(list, cell, list.cell_start[above - 1], list.cell_start[above + 2], 0,
                       cy + 1 < n ? 0 : 1, false);
        continue;
      }
      for (const auto& offset : kHalfStencil) {
        int x = cx + offset[0], y = cy + offset[1], wrap_x = 0, wrap_y = 0;
        if (list.periodic) {
          wrap_x = x < 0 ? -1 : x >= n ? 1 : 0;
          wrap_y = y >= n ? 1 : 0;
          x -= wrap_x * n;
          y -= wrap_y * n;
        } else if (x < 0 || x >= n || y >= n) {
          continue;
        }
        const int other = y * n + x;
        add_cell_pairs(list, cell, list.cell_start[other], list.cell_start[other + 1], wrap_x,
                       wrap_y, other == cell);
      }
    }
}

// The pairs in the order of (first sphere, second sphere): a counting sort by the first, then
// each first sphere's few pairs by the second. The order makes carrying tests over a rebuild a
// merge, and puts a rod's pairs with beads (whose first sphere is the rod's) together in memory.
void sort_pairs(const Spheres& s, NeighbourList& list) {
  std::vector<std::int32_t>& start = list.sphere_fill;
  start.assign(s.size() + 1, 0);
  for (const SpherePair& p : list.pairs)
    ++start[std::size_t(p.first) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  list.pair_scratch.resize(list.pairs.size());
  for (const SpherePair& p : list.pairs)
    list.pair_scratch[std::size_t(start[std::size_t(p.first)]++)] = p;
  std::swap(list.pairs, list.pair_scratch);
  for (std::size_t i = 1; i < list.pairs.size(); ++i) { // insertion sort: runs are short
    const SpherePair p = list.pairs[i];
    std::size_t k = i;
    for (; k > 0 && list.pairs[k - 1].first == p.first && list.pairs[k - 1].second > p.second; --k)
      list.pairs[k] = list.pairs[k - 1];
    list.pairs[k] = p;
  }
}

// Sphere -> pair indices, for bringing a touched body's pairs forward.
void index_pairs_by_sphere(const Spheres& s, NeighbourList& list) {
  list.pair_start.assign(s.size() + 1, 0);
  for (const SpherePair& p : list.pairs) {
    ++list.pair_start[p.first + 1];
    ++list.pair_start[p.second + 1];
  }
  std::partial_sum(list.pair_start.begin(), list.pair_start.end(), list.pair_start.begin());
  list.sphere_fill.assign(list.pair_start.begin(), list.pair_start.end() - 1);
  list.pair_index.resize(2 * list.pairs.size());
  for (std::size_t p = 0; p < list.pairs.size(); ++p) {
    list.pair_index[list.sphere_fill[list.pairs[p].first]++] = std::int32_t(p);
    list.pair_index[list.sphere_fill[list.pairs[p].second]++] = std::int32_t(p);
  }
}

// After a rebuild that the drift asked for: a pair the previous list had keeps its last test and
// its due step (both hold whatever the list), a new pair is tested at `now`. Both lists are in
// (first, second) order, so matching them is a merge.
void carry_pair_tests(NeighbourList& list, std::int64_t now) {
  NeighbourList::Previous& old = list.previous;
  old.due.resize(old.pairs.size());
  for (std::size_t q = 0; q < old.pairs.size(); ++q)
    old.due[q] = list.pair_schedule.due_step(std::int32_t(q));
  list.pair_test.resize(list.pairs.size());
  std::size_t q = 0;
  auto before = [](const SpherePair& x, const SpherePair& y) {
    return x.first != y.first ? x.first < y.first : x.second < y.second;
  };
  list.pair_schedule.refile(list.pairs.size(), now, [&](std::size_t p) {
    const SpherePair& pair = list.pairs[p];
    while (q < old.pairs.size() && before(old.pairs[q], pair))
      ++q;
    const bool kept = q < old.pairs.size() && old.pairs[q].first == pair.first &&
                      old.pairs[q].second == pair.second && old.pairs[q].shift_x == pair.shift_x &&
                      old.pairs[q].shift_y == pair.shift_y;
    if (!kept) {
      list.pair_test[p] = {now, -1.0, 0.0};
      return now;
    }
    list.pair_test[p] = old.pair_test[q];
    return old.due[q];
  });
}

// The bound on every body's horizontal speed from now on while it flies freely; a rider's
// friction can change its speed by the rider friction allowance before it lifts off.
double fastest_horizontal_speed(const NeighbourList& list, const State& state, const Spheres& s) {
  double fastest = 0;
  const int bodies = int(state.rods.size() + state.beads.size());
  for (int b = 0; b < bodies; ++b)
    fastest =
        std::max(fastest, horizontal_speed_bound(list, state, s, b) +
                              (list.riding[std::size_t(b)] ? list.rider_friction_allowance : 0.0));
  return fastest;
}

// The largest horizontal move of any sphere since the build (mm), measured.
double measured_drift(const Spheres& s, const NeighbourList& list) {
  double largest = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Centre c = s.centre(i);
    const Centre& b = list.build_centre[i];
    const double dx = c[0] - b[0], dy = c[1] - b[1];
    largest = std::max(largest, dx * dx + dy * dy);
  }
  return std::sqrt(largest);
}

// Rod r's budget starts again from its velocity and spin now.
void reset_rod_budget(NeighbourList& list, const State& state, std::size_t r, std::int64_t now) {
  list.rod_budget[r] = {state.rods.velocity[r], state.rods.angular_velocity[r].norm(), now, 0.0};
}

// Carries the last tests of the pairs of spheres [first, last) forward to `now`: the gap then is
// at least the last one less the closing since and the move `jump`, and closes from now on at
// most `extra_closing` per step faster; a pair is brought forward if its schedule no longer holds.
void carry_forward(NeighbourList& list, std::size_t first, std::size_t last, double extra_closing,
                   double jump, std::int64_t now) {
  const int end = list.pair_start[last];
  for (int k = list.pair_start[first]; k < end; ++k) {
    if (k + int(TimingWheel::kAhead) < end) { // the pairs are scattered: load ahead
      const std::int32_t ahead = list.pair_index[std::size_t(k) + TimingWheel::kAhead];
      __builtin_prefetch(&list.pair_test[std::size_t(ahead)]);
      list.pair_schedule.prefetch(ahead);
    }
    const std::int32_t p = list.pair_index[k];
    NeighbourList::PairTest& test = list.pair_test[p];
    const double gap = test.gap - double(now - test.step) * test.closing - jump * kBoundMargin;
    const double closing = test.closing + extra_closing;
    test = {now, gap, closing};
    // Brought forward only if the schedule no longer holds: no division for the others.
    if (gap < double(list.pair_schedule.due_step(p) - now) * closing)
      list.pair_schedule.bring_forward(p, now, gap < 0 ? 1 : steps_to_close(gap, closing));
  }
}

// A contact changed rod r's velocity or moved it by `jump`: within its budget nothing is carried
// forward; beyond it, its pairs are, with its change and moves since its reference, and the
// budget starts again.
bool touch_rod(const State& state, const Spheres& s, NeighbourList& list, std::size_t r,
               double jump, std::int64_t now) {
  NeighbourList::RodBudget& budget = list.rod_budget[r];
  Vec3 dv = state.rods.velocity[r] - budget.velocity; // gravity taken out: it moves all alike
  dv.z() += list.gravity * double(now - budget.step) * list.dt;
  const double change =
      dv.norm() + std::abs(state.rods.angular_velocity[r].norm() - budget.spin) * s.rod_reach;
  budget.jumped += jump;
  if (change <= list.rod_budget_speed && budget.jumped <= list.rod_budget_jump)
    return false;
  carry_forward(list, r * s.per_rod, (r + 1) * s.per_rod, change * list.dt * kBoundMargin,
                budget.jumped, now);
  reset_rod_budget(list, state, r, now);
  return true;
}

} // namespace

double horizontal_speed_bound(const NeighbourList& list, const State& state, const Spheres& s,
                              int body) {
  if (std::size_t(body) < state.rods.size()) {
    const Vec3& v = state.rods.velocity[body];
    const Vec3& w = state.rods.angular_velocity[body];
    const Vec3& a = state.rods.axis[body];
    const double ip = list.rod_inertia_perp;
    const Vec3 L = rod_angular_momentum(ip, list.rod_inertia_axis, w, a);
    const double swing = (std::abs(L.z()) + s.rod_tilt_bound * planar_length(L.x(), L.y())) / ip;
    return planar_length(v.x(), v.y()) + swing * s.rod_reach;
  }
  const Vec3& v = state.beads.velocity[std::size_t(body) - state.rods.size()];
  return planar_length(v.x(), v.y());
}

void init_neighbour_list(const Model& model, NeighbourList& list) {
  list.skin = model.neighbour_skin;
  list.box = model.box_length;
  list.periodic = model.periodic();
  list.built = false;
  list.dt = model.dt;
  list.rod_inertia_perp = model.rod.inertia_perp;
  list.rod_inertia_axis = model.rod.inertia_axis;
  const double plate_speed_range = 2 * model.amplitude * model.omega();
  list.rider_friction_allowance =
      model.bead_wall.mu * (plate_speed_range + model.gravity / model.frequency);
  const double vertical =
      plate_speed_range + model.gravity * double(TimingWheel::kHorizon) * model.dt;
  list.rider_allowance_speed = vertical + list.rider_friction_allowance;
  list.rider_vertical_allowance = vertical * model.dt * kBoundMargin;
  list.rider_friction_allowance_per_step = list.rider_friction_allowance * model.dt * kBoundMargin;
  const double resting_approach =
      (model.gravity + model.amplitude * model.omega() * model.omega()) * model.dt;
  list.riders_allowed =
      model.bead_wall.e == 0 || model.restitution_threshold > 1.01 * resting_approach + 1e-9;
  list.riders.clear();
  list.riding.assign(model.rod_count + model.bead_count, 0);
  list.pair_height_room =
      model.lid ? model.gap + 2 * kTiltTolerance : std::numeric_limits<double>::infinity();
  list.gravity = model.gravity;
  list.rod_budget_speed = model.rod_budget_speed;
  list.rod_allowance = 2 * model.rod_budget_speed * model.dt * kBoundMargin;
  list.rod_budget_jump = model.rod_budget_jump;
  list.rod_jump_allowance = model.rod_budget_jump * kBoundMargin;
  list.rod_budget.resize(model.rod_count);
}

ListRefresh refresh_neighbour_list(const Model& model, const State& state, const Spheres& s,
                                   NeighbourList& list, std::int64_t now) {
  list.drift += list.horizontal_speed * model.dt * kBoundMargin;
  if (list.built && !list.stale && list.drift <= 0.5 * list.skin)
    return ListRefresh::kept;
  // The bound takes the fastest sphere's speed as if it had kept it since the build; the spheres'
  // real moves are mostly far smaller. Measuring them costs a few steps' work, a rebuild hundreds.
  if (list.built && !list.stale) {
    const double moved = measured_drift(s, list) * kBoundMargin + kRoundoff;
    if (moved <= kRemeasuredDrift * 0.5 * list.skin) {
      list.drift = moved;
      list.horizontal_speed = fastest_horizontal_speed(list, state, s) * kBoundMargin;
      return ListRefresh::measured;
    }
  }
  double r_max = 0;
  list.build_centre.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    r_max = std::max(r_max, s.radius(i));
    list.build_centre[i] = s.centre(i);
  }
  const bool carry = list.built && !list.stale;
  if (carry) {
    std::swap(list.pairs, list.previous.pairs);
    std::swap(list.pair_test, list.previous.pair_test);
  }
  const Grid grid = make_grid(list, 2 * r_max + list.skin);
  bin_spheres(s, grid, list);
  collect_pairs(grid, list);
  sort_pairs(s, list);
  index_pairs_by_sphere(s, list);
  list.horizontal_speed = fastest_horizontal_speed(list, state, s) * kBoundMargin;
  list.check_anchor.clear();
  for (std::size_t i = 0; model.check_schedule && i < s.size(); ++i)
    list.check_anchor.insert(list.check_anchor.end(), list.build_centre[i].c,
                             list.build_centre[i].c + 2);
  list.drift = 0;
  if (carry) {
    carry_pair_tests(list, now);
  } else { // each pair is tested at `now` before any use of its record
    list.pair_test.assign(list.pairs.size(), NeighbourList::PairTest{now, -1.0, 0.0});
    list.pair_schedule.reset(list.pairs.size(), now);
    for (std::size_t r = 0; r < state.rods.size(); ++r)
      reset_rod_budget(list, state, r, now);
  }
  // The walls' schedules do not depend on the list: they carry over a rebuild that the drift
  // asks for, and start anew only when the State was changed from outside.
  if (!list.built || list.stale) {
    // In a periodic box a rod's spheres have no wall but the plates, tested every step.
    list.wall_schedule.reset(s.size(), now, list.periodic ? s.rod_spheres : 0);
    for (const std::int32_t i : list.riders) // every sphere is tested from the wheel now
      list.riding[std::size_t(s.body(std::size_t(i)))] = 0;
    list.riders.clear();
  }
  list.built = true;
  list.stale = false;
  return ListRefresh::rebuilt;
}

bool touch_body(const State& state, const Spheres& s, NeighbourList& list, int body,
                double speed_change, double jump, std::int64_t now) {
  std::size_t first, last;
  bool carried = true;
  if (std::size_t(body) < state.rods.size()) {
    carried = touch_rod(state, s, list, std::size_t(body), jump, now);
    first = std::size_t(body) * s.per_rod;
    last = first + s.per_rod;
  } else {
    first = s.rod_spheres + std::size_t(body) - state.rods.size();
    last = first + 1;
    carry_forward(list, first, last, speed_change * list.dt * kBoundMargin, jump, now);
  }
  if (!list.periodic || first >= s.rod_spheres)
    for (std::size_t i = first; i < last; ++i)
      list.wall_schedule.bring_forward(std::int32_t(i), now + 1);
  list.horizontal_speed =
      std::max(list.horizontal_speed, horizontal_speed_bound(list, state, s, body) * kBoundMargin);
  return carried;
}

void start_riding(const State& state, const Spheres& s, NeighbourList& list, int body,
                  std::int8_t side) {
  const std::int32_t sphere = std::int32_t(s.rod_spheres + std::size_t(body) - state.rods.size());
  list.riding[std::size_t(body)] = side;
  list.riders.push_back(sphere);
  list.wall_schedule.cancel(sphere);
  list.horizontal_speed =
      std::max(list.horizontal_speed,
               (horizontal_speed_bound(list, state, s, body) + list.rider_friction_allowance) *
                   kBoundMargin);
}

} // namespace rodbead
