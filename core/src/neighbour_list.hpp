#pragma once
// Broad phase in two layers.
//
// 1. A Verlet list of sphere pairs (of different bodies) whose horizontal centre distance is
//    within r_i + r_j + skin, built from a cell list over the periodic box. The test is
//    horizontal because every sphere stays between the plates: a pair farther apart in the
//    plane than r_i + r_j cannot touch, whatever the heights. Each pair stores the periodic shift
//    (a multiple of the box side) to add to its second sphere, fixed at build time, so the
//    distance test needs no minimum-image arithmetic, and its reach r_i + r_j.
//    The list stays valid while no sphere has moved more than half the skin in the plane since
//    the build. That is not measured sphere by sphere every step (an O(N) pass): `drift` bounds
//    it, growing each step by the largest horizontal speed any sphere can have (taken at the
//    build and raised whenever a contact changes a velocity) times dt, plus the largest move of
//    the overlap projection. When the bound passes half the skin, the spheres' moves since the
//    build are measured (an O(N) pass, but rare): the bound takes the fastest sphere's speed as
//    if it had kept it throughout, and the real moves are often smaller, so the list is kept and
//    the bound starts again from the measured moves unless they pass 0.8 of half the skin. A
//    rebuild keeps, for every pair it had, its last test and its due step (the schedules below
//    hold whatever the list), so only the pairs new to the list are tested at once. A rod
//    sphere's velocity relative to the rod's centre is s_k (L x a) / I_perp, with the angular
//    momentum L constant in free flight; its horizontal part is at most
//    s_k (|L_z| + |a_z| |L_xy|) / I_perp, and |a_z| is bounded by the gap (the rod's end spheres
//    are both between the plates), so the rods' rocking, which moves their ends up and down,
//    does not count as horizontal speed.
// 2. Schedules (neighbour_schedule.hpp): in this vibrated monolayer few pairs touch in any step,
//    so each pair is tested again only when it could touch. Between two contacts of its bodies,
//    the centres' relative velocity v of two free bodies is constant (gravity moves both alike),
//    and the norm is convex, so a pair at centre distance d along the unit vector n, with surface
//    gap g, closes at most at
//        c = max(0, -n . v) + swing_a + swing_b
//    (the spheres' turns about their bodies' centres add the swings) and cannot touch for
//    floor(g / (c dt)) steps; a separating pair of beads never closes. Each test keeps its step,
//    g and c dt. When a contact changes a body's velocity by dv (and its spin by dw) and moves it
//    by d, its pairs are not retested: the last test is carried forward in closed form, since
//    the gap now is at least g - (steps since) c dt - |d| and from now on closes at most at
//    c + |dv| + |dw| (largest sphere offset) (the triangle inequality), and the pair's next test
//    is brought forward if that says so. Its wall tests (a bead's plates, any sphere's lateral
//    wall; rods are tested against the plates at every step) are brought forward to the next step.
//    Riders: a bead resting on a plate is touched at every step of the part of the cycle in which
//    the plate pushes it. While it rides, its velocity is the plate's (after each perfectly
//    inelastic contact) plus a horizontal part that only friction changes, and once it lifts off
//    it falls: over the schedule horizon H its velocity differs from that at any earlier step by
//    at most 2 a0 (2 pi f) (the plate's velocity range) + g H dt (gravity after lift-off, or on
//    a falling partner) + mu (2 a0 (2 pi f) + g / f) (friction over a riding phase, shorter than
//    a period). That is the rider allowance: a pair test adds it to the closing of each riding
//    body, its vertical part (the first two terms) times the pair's share of it: with a lid, two
//    spheres' centres differ in height by at most the gap - r_i - r_j (plus twice the plate
//    penetration the tilt bound allows), and their distance is at least r_i + r_j, so a vertical
//    velocity change moves them together at most (gap - r_i - r_j) / (r_i + r_j) as fast (0.55
//    for two beads; the flock's pair tests 69.7 -> 65.7 per step). When a bead starts to ride its
//    pairs are carried forward with the whole allowance once; then its
//    contacts while it rides need not touch its pairs, and its plate test runs from the riders'
//    list at every step. The horizontal speed bound takes the friction part when it starts.
//    Rods' budgets: a rod in sustained contact with a plate is touched at every step too (7.9
//    rod touches per step in the L = 14 flock at 2.5 us), and each touch carried its ~24 pairs
//    forward. Instead, every pair test adds 2 B dt per step to the closing and takes J off the gap
//    for each rod of the pair (the rod allowance, Model::rod_budget_speed B = 3 mm/s and
//    rod_budget_jump J = 1e-5 mm), and each rod keeps a reference: its velocity and |omega| at
//    some step. A touch leaves the rod's pairs alone while its change since the reference,
//    |v - v_ref + g (t - t_ref) e_z| + ||omega| - |omega_ref|| (largest sphere offset) (gravity
//    taken out: it moves both bodies of a pair alike), is at most B and its moves since then
//    add up to at most J; otherwise its pairs are carried forward with that change and those
//    moves, and the reference starts again. Why that holds: every record of the rod's pairs
//    covers any velocity within B of the rod's current reference. A record tested since the
//    reference assumed the velocity then, itself within B of the reference, plus 2 B; a record
//    carried forward at a reset was valid within B of the old reference and gains the change
//    between the two references. (Between touches the change stays put: the relative velocity
//    of free bodies is constant and |omega| is constant in torque-free flight.) In the flock 94 %
//    of rod touches stay within budget, for 5 % more pair tests (69.7 per step against 66.3).
//    When pairs are tested changes; what they find does not (the trajectory is bitwise that of
//    carrying every touch forward).
//    A bead's plate tests use the quadratic bound g(t) >= g + u t - A t^2 / 2, with u the
//    signed rate at which the gap opens now (the bead's vertical velocity against the plate's)
//    and A the largest closing acceleration: gravity and the plates' a0 (2 pi f)^2. A rod's
//    spheres are not scheduled against the plates: with the paper's gap (1.2 mm) and tail
//    spheres (1.1 mm) they are never more than a few tenths of a millimetre from one, and testing
//    every rod at every step (contacts.cpp) costs less. The lateral wall's test is linear in the
//    sphere's horizontal speed bound. A pair or wall is therefore tested in every step in which it
//    could overlap, and the set of contacts found is exactly that of testing everything every step:
//    results do not depend on the schedule (check_schedule in Model verifies it, and a test reads
//    the count of misses).
#include <cmath>
#include <cstdint>
#include <vector>

#include "neighbour_schedule.hpp"
#include "spheres.hpp"

namespace rodbead {

struct SpherePair {
  std::int32_t first, second; // first < second
  double shift_x, shift_y;    // added to the second sphere's centre
  double reach;               // r_first + r_second
};

struct NeighbourList {
  double skin = 0;
  double box = 0;
  bool periodic = true;
  std::vector<SpherePair> pairs;
  std::vector<std::int32_t> pair_start, pair_index; // sphere -> its pairs (CSR)
  // Build scratch (kept between builds to avoid reallocation): every sphere's centre at the
  // build, and the cell list.
  std::vector<Centre> build_centre;
  std::vector<std::int32_t> cell_start, sphere_cell, cell_fill; // cells: starts, each sphere's
  std::vector<std::int32_t> sphere_fill; // per sphere: fill counters of the pair sort and index
  // What the pair search reads of each sphere, in cell order: its centre at the build wrapped
  // into the box (periodic) or from the grid's origin, with the box sides taken off.
  struct BinnedSphere {
    double x, y, radius;
    std::int32_t body, sphere, image_x, image_y;
  };
  std::vector<BinnedSphere> binned, binned_scratch;
  std::vector<SpherePair> pair_scratch;
  bool built = false;
  bool stale = false; // the State was changed from outside: rebuild before the next step

  double rod_inertia_perp = 0, rod_inertia_axis = 0; // mg mm^2
  double horizontal_speed = 0; // bound on any sphere's horizontal speed since the build (mm/s)
  double drift = 0;            // bound on any sphere's horizontal move since the build (mm)

  std::vector<double> check_anchor; // with Model::check_schedule: (x, y) of each sphere at build

  // The last test of each pair, made or carried forward (touch_body): its step, the gap then
  // (mm) and the closing per step it assumed (mm), in one record (one cache line to touch).
  struct PairTest {
    std::int64_t step;
    double gap, closing;
  };
  std::vector<PairTest> pair_test;
  double dt = 0;
  // The list before the last rebuild, whose pairs that are still listed keep their last test and
  // their due step (a rebuild that the drift asks for changes no velocity and moves no sphere).
  struct Previous {
    std::vector<SpherePair> pairs;
    std::vector<PairTest> pair_test;
    std::vector<std::int64_t> due;
  } previous;

  // Riders: beads resting on a plate (their last contact, lone and perfectly inelastic, left them
  // moving with it). Their plate test runs at every step from this list instead of the wheel,
  // and their pairs' closing bounds include a rider allowance instead of being carried forward
  // at each of their contacts: see "Riders" above.
  std::vector<std::int32_t> riders;    // sphere indices
  std::vector<std::int8_t> riding;     // per global body id: 1 base, -1 lid, 0 not riding
  double rider_allowance_speed = 0;    // its bound on a rider's velocity change, mm/s
  double rider_friction_allowance = 0; // the horizontal part of it (mm/s)
  // Per step, for the pair tests: the vertical part (mm per step), of which a pair counts the
  // share its vertical room allows (contacts.cpp), and the horizontal part (mm per step).
  double rider_vertical_allowance = 0, rider_friction_allowance_per_step = 0;
  // The largest height difference between two sphere centres plus their reach (mm): the gap and
  // the plate penetration up to which the tilt bound holds (infinite without a lid).
  double pair_height_room = 0;
  // Rods' budgets (see "Rods' budgets" above): every pair test adds `rod_allowance` (mm per
  // step) to the closing and takes `rod_jump_allowance` (mm) off the gap for each rod of the
  // pair; a rod's contacts carry its pairs forward only when its velocity and spin have changed by
  // more than `rod_budget_speed` (mm/s) since its reference, or its moves add up to more than
  // the jump allowance.
  struct RodBudget {
    Vec3 velocity;     // the rod's velocity at the reference step (mm/s)
    double spin;       // |omega| then (rad/s)
    std::int64_t step; // the reference step
    double jumped;     // the rod's moves since then (mm)
  };
  std::vector<RodBudget> rod_budget;
  double rod_budget_speed = 0, rod_budget_jump = 0, rod_allowance = 0, rod_jump_allowance = 0;
  double gravity = 0; // mm/s^2

  // Whether beads may ride: a rider's contacts must have no restitution phase, so the approach
  // speed a resting contact builds up in a step, at most (g + a0 (2 pi f)^2) dt, must be below
  // the restitution threshold (or e = 0).
  bool riders_allowed = false;

  TimingWheel pair_schedule; // items: pair indices
  TimingWheel wall_schedule; // items: sphere indices

  std::size_t size() const { return pairs.size(); }
};

void init_neighbour_list(const Model& model, NeighbourList& list);
// What a refresh did: nothing, measured the spheres' moves (and kept the list), or rebuilt.
enum class ListRefresh { kept, measured, rebuilt };
// Adds this step's flight to the drift bound; when the bound passes half the skin (or when
// stale) measures the spheres' moves and rebuilds the Verlet list unless they allow keeping it.
// A rebuild keeps the last test and the schedule of every pair it had and schedules the new
// pairs' tests for step `now`; when stale or at the first build, every pair test and every wall
// test the wheel holds (not the rods' spheres' in a periodic box: they have no wall but the
// plates) is due at `now`.
ListRefresh refresh_neighbour_list(const Model& model, const State& state, const Spheres& spheres,
                                   NeighbourList& list, std::int64_t now);
// A contact changed body `body`'s velocity by speed_change (|dv| + |dw| times the largest sphere
// offset) and moved its spheres by at most `jump` at step `now`: its pairs' last tests are
// carried forward (a rod's only beyond its budget, which takes the change from the rod's state
// instead), its wall tests (those the wheel holds) are due at the next step, and the horizontal
// speed bound takes its new velocity. Returns whether the pairs were carried forward.
bool touch_body(const State& state, const Spheres& spheres, NeighbourList& list, int body,
                double speed_change, double jump, std::int64_t now);

// Relative margin on every speed and move bound (the bounds are exact in exact arithmetic; the
// positions' updates round at 1e-16 relative), and the round-off of unwrapped positions per step.
inline constexpr double kBoundMargin = 1 + 1e-9;
inline constexpr double kRoundoff = 1e-12; // mm
// When the drift bound passes half the skin, the spheres' moves are measured; the list is rebuilt
// only when they pass this fraction of half the skin (else the bound starts again from them, and
// would soon be measured again).
inline constexpr double kRemeasuredDrift = 0.8;

// Length of a horizontal vector, for the bounds (std::hypot's care for overflow is not needed
// here and costs a library call; the bounds' 1e-9 margin covers the difference in rounding).
inline double planar_length(double x, double y) {
  return std::sqrt(x * x + y * y);
}

// Horizontal speed bound of one body in free flight: its horizontal speed, plus for a rod its
// spheres' largest horizontal speed about the centre.
double horizontal_speed_bound(const NeighbourList& list, const State& state, const Spheres& spheres,
                              int body);

// Bead `body` starts to ride (touch_body has taken its contact): its wall tests leave the wheel
// for the riders' list and the horizontal speed bound takes the friction allowance.
void start_riding(const State& state, const Spheres& spheres, NeighbourList& list, int body,
                  std::int8_t side);

} // namespace rodbead
