// Rod-plate impacts solved at their own time (solver.late_impacts = "time_of_impact",
// core/src/rod_impacts.hpp): a rod bouncing between the vibrating plates against an exact
// event-driven reference written here, independently of the engine; a rod without impacts left
// exactly as the default scheme leaves it; no energy gained.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using rodbead::testing::model_with;

namespace {

// A rod moving in the x-z plane: axis (cos theta, 0, sin theta), angular velocity (0, Omega, 0),
// so d theta / dt = -Omega. Without friction every impulse is vertical and its torque is along y:
// the motion stays planar, and between impacts it is exact in closed form.
struct PlanarRod {
  double z, vz, theta, omega, t;
};

PlanarRod fly(const Model& m, PlanarRod r, double t) {
  const double h = t - r.t;
  r.z += r.vz * h - 0.5 * m.gravity * h * h;
  r.vz -= m.gravity * h;
  r.theta -= r.omega * h;
  r.t = t;
  return r;
}

// Surface gap of sphere k to the base (side 1) or the lid (side -1).
double gap(const Model& m, const PlanarRod& r, std::size_t k, double side) {
  const double z = r.z + m.rod.offset[k] * std::sin(r.theta), radius = m.rod.radius[k];
  const double base = m.base_height(r.t);
  return side > 0 ? z - radius - base : base + m.gap - z - radius;
}

// The earliest contact in (r.t, r.t + horizon]: scanned in steps of 20 ns (far below the
// ~1 ms between impacts), then bisected to 1e-16 s. Returns the rod at the contact (t = +inf
// when none), with `sphere` and `side` set.
PlanarRod next_contact(const Model& m, const PlanarRod& r, double horizon, std::size_t& sphere,
                       double& side) {
  const double scan = 2e-8;
  PlanarRod before = r;
  for (double t = r.t + scan; t <= r.t + horizon; t += scan) {
    const PlanarRod after = fly(m, r, t);
    for (std::size_t k = 0; k < m.rod.radius.size(); ++k)
      for (const double s : {1.0, -1.0}) {
        if (gap(m, after, k, s) >= 0 || gap(m, before, k, s) < 0)
          continue;
        double lo = before.t, hi = after.t;
        while (hi - lo > 1e-16) {
          const double mid = 0.5 * (lo + hi);
          (gap(m, fly(m, r, mid), k, s) >= 0 ? lo : hi) = mid;
        }
        sphere = k;
        side = s;
        return fly(m, r, lo);
      }
    before = after;
  }
  PlanarRod none = r;
  none.t = INFINITY;
  return none;
}

// Newton's restitution on a frictionless eccentric impact: the normal impulse j = -(1 + e) u_n /
// (1/M + x^2 / I_perp), x = s_k cos theta the lever arm along the plate, u_n the contact point's
// normal velocity relative to the plate.
void impact(const Model& m, PlanarRod& r, std::size_t k, double side) {
  const double x = m.rod.offset[k] * std::cos(r.theta);
  const double un = side * (r.vz - r.omega * x - m.base_velocity(r.t));
  const double j =
      -(1 + m.rod_plate.e) * un / (1 / m.rod.mass + x * x * m.rod.inverse_inertia_perp);
  r.vz += side * j / m.rod.mass;
  r.omega -= x * side * j * m.rod.inverse_inertia_perp;
}

// The reference's impacts: on the base and the lid, by the tail half (sphere offset < 0) and the
// head half of the rod.
struct ImpactCount {
  int base_tail = 0, base_head = 0, lid_tail = 0, lid_head = 0;
  int total() const { return base_tail + base_head + lid_tail + lid_head; }
};

PlanarRod reference(const Model& m, PlanarRod r, double end, ImpactCount& count) {
  for (;;) {
    std::size_t k;
    double side;
    const PlanarRod at = next_contact(m, r, end - r.t, k, side);
    if (!(at.t <= end))
      return fly(m, r, end);
    r = at;
    impact(m, r, k, side);
    const bool tail = m.rod.offset[k] < 0;
    ++(side > 0 ? (tail ? count.base_tail : count.base_head)
                : (tail ? count.lid_tail : count.lid_head));
  }
}

Model bouncing_rod_model(double dt, const char* late_impacts) {
  return model_with({{"rods", {{"count", 1}}},
                     {"materials", {{"rod_plate", {{"mu", 0.0}, {"e", 0.5}}}}},
                     {"noise", {{"eps", 0.0}}},
                     {"solver", {{"late_impacts", late_impacts}, {"restitution_threshold", 0.01}}},
                     {"time", {{"dt", dt}, {"duration", 0.02}, {"output_interval", 0.02}}}});
}

const PlanarRod kStart{0.68, 20, 0.01, 15, 0};

State start_state(const Model& m) {
  State s = rodbead::testing::empty_state(m);
  s.rods.position[0] = Vec3(10, 10, kStart.z);
  s.rods.axis[0] = Vec3(std::cos(kStart.theta), 0, std::sin(kStart.theta));
  s.rods.velocity[0] = Vec3(0, 0, kStart.vz);
  s.rods.angular_velocity[0] = Vec3(0, kStart.omega, 0);
  return s;
}

// The engine's rod after `duration`, and its worst difference from the reference there: the
// height (mm), the vertical velocity (mm/s, scaled by 1 ms) and the tilt (rad, scaled by 1 mm).
double engine_error(double dt, const char* late_impacts, double duration, const PlanarRod& ref) {
  const Model m = bouncing_rod_model(dt, late_impacts);
  Simulator sim(m, start_state(m));
  const long steps = std::lround(duration / dt);
  for (long i = 0; i < steps; ++i)
    sim.step();
  const State& s = sim.state();
  const double theta = std::atan2(s.rods.axis[0].z(), s.rods.axis[0].x());
  return std::max({std::abs(s.rods.position[0].z() - ref.z),
                   1e-3 * std::abs(s.rods.velocity[0].z() - ref.vz), std::abs(theta - ref.theta)});
}

} // namespace

TEST(RodImpacts, BouncingRodMatchesAPlanarEventDrivenReference) {
  // A tilted, spinning rod between the vibrating plates (e = 0.5, mu = 0, no noise): 20 ms with
  // 19 impacts in the reference (base: 4 by the tail half, 5 by the head half; lid: 6 and 4).
  // Solved at their own time, the impacts leave the rod where the reference has it, whatever the
  // step: measured worst error 2.1e-12 to 3.3e-12 (mm, mm/s x 1 ms, rad) at dt = 5, 2.5 and
  // 1.25 us, against 1.0e-6 to 5.6e-5 with first_order late impacts (each impact's error feeds
  // the next). The bound, 1e-8, leaves room for the round-off of 19 root findings and its
  // amplification by the bounce sequence, and is 100 times below first_order's smallest error.
  const Model m = bouncing_rod_model(5e-6, "time_of_impact");
  const double duration = 0.02;
  ImpactCount impacts;
  const PlanarRod ref = reference(m, kStart, duration, impacts);
  std::printf("reference: %d impacts in %g s (base: %d tail, %d head; lid: %d tail, %d head)\n",
              impacts.total(), duration, impacts.base_tail, impacts.base_head, impacts.lid_tail,
              impacts.lid_head);
  ASSERT_GE(impacts.total(), 10);
  ASSERT_GT(impacts.base_tail + impacts.base_head, 0);
  ASSERT_GT(impacts.lid_tail + impacts.lid_head, 0);
  for (const double dt : {5e-6, 2.5e-6, 1.25e-6}) {
    const double in_time = engine_error(dt, "time_of_impact", duration, ref);
    const double first_order = engine_error(dt, "first_order", duration, ref);
    std::printf("dt %g s: worst error %.3g in time, %.3g first order\n", dt, in_time, first_order);
    EXPECT_LT(in_time, 1e-8) << "dt " << dt;
    EXPECT_GT(first_order, 100 * in_time) << "dt " << dt; // the stage is what makes the difference
  }
}

TEST(RodImpacts, RodWithoutImpactsIsLeftAsTheDefaultSchemeLeavesIt) {
  // A rod lying on a still base and sliding: its contacts are resting (approach g dt, below the
  // threshold), so the stage finds no impact and must leave the rod exactly as first_order does:
  // the same bits after 2,000 steps (8 ms at 4 us, the default step of time_of_impact; the
  // schemes' default steps differ).
  State end[2];
  int i = 0;
  for (const char* late : {"first_order", "time_of_impact"}) {
    const Model m = model_with({{"rods", {{"count", 1}}},
                                {"plates", {{"amplitude", 0.0}}},
                                {"solver", {{"late_impacts", late}}},
                                {"time", {{"dt", 4e-6}}}});
    State s = rodbead::testing::empty_state(m);
    s.rods.position[0] = Vec3(10, 10, m.rod.radius.front()); // the tail spheres on the base
    s.rods.axis[0] = Vec3(1, 0, 0);
    s.rods.velocity[0] = Vec3(5, 2, 0);
    Simulator sim(m, s);
    for (int step = 0; step < 2000; ++step)
      sim.step();
    end[i++] = sim.state();
    EXPECT_EQ(sim.state().work.rod_impacts_in_time, 0u) << late;
  }
  EXPECT_GT(std::abs(end[0].rods.velocity[0].x() - 5), 0.01); // friction acted
  EXPECT_EQ(end[0].rods.position[0], end[1].rods.position[0]);
  EXPECT_EQ(end[0].rods.velocity[0], end[1].rods.velocity[0]);
  EXPECT_EQ(end[0].rods.axis[0], end[1].rods.axis[0]);
  EXPECT_EQ(end[0].rods.angular_velocity[0], end[1].rods.angular_velocity[0]);
}

TEST(RodImpacts, SpinningRodBetweenStillPlatesNeverGainsEnergy) {
  // Still plates, Table 1's friction and restitution, a tilted rod thrown sideways and up while
  // spinning about all three axes: every impact is solved in time (the stage's root finding,
  // then the solver's lone-contact law), and the mechanical energy KE + m g z may only decrease,
  // up to one step's m g^2 dt^2 of lift by the end-of-step projection of resting contacts.
  const Model m = model_with({{"rods", {{"count", 1}}},
                              {"plates", {{"amplitude", 0.0}}},
                              {"solver", {{"late_impacts", "time_of_impact"}}}});
  State s = rodbead::testing::empty_state(m);
  s.rods.position[0] = Vec3(30, 30, 0.6);
  s.rods.axis[0] = Vec3(1, 0, 0.01).normalized();
  s.rods.velocity[0] = Vec3(40, 25, 30);
  s.rods.angular_velocity[0] = Vec3(30, -20, 60);
  Simulator sim(m, s);
  auto energy = [&] {
    const State& now = sim.state();
    return rodbead::testing::kinetic_energy(m, now) +
           m.rod.mass * m.gravity * now.rods.position[0].z();
  };
  const double slack = m.rod.mass * m.gravity * m.gravity * m.dt * m.dt;
  double last = energy(), worst_overlap = 0;
  const double start = last;
  for (int i = 0; i < 40000; ++i) {
    sim.step();
    const double now = energy();
    ASSERT_LE(now, last + slack) << "step " << i;
    last = now;
    worst_overlap = std::max(worst_overlap, sim.state().diagnostics.max_overlap_over_diameter);
  }
  std::printf("%llu impacts in time; energy %.3g -> %.3g; worst overlap %.3g d\n",
              (unsigned long long)sim.state().work.rod_impacts_in_time, start, last, worst_overlap);
  // Measured: 11 impacts in time, the energy down to 0.55 of the start (sliding friction takes
  // the rest over the 0.1 s), overlaps 1e-16 d.
  EXPECT_GE(sim.state().work.rod_impacts_in_time, 5u);
  EXPECT_LT(last, 0.8 * start);
  EXPECT_LT(worst_overlap, 1e-3);
}

namespace {

// A rod released from rest, tilted by theta0 with its tail end (sphere 0) on a still base, mu = 0:
// it pivots down on that sphere in sustained contact, which does no work (the contact point moves
// horizontally, the force is vertical), so the mechanical energy is conserved exactly until
// another sphere touches. A step that solves the sustained contact by impulses and projections at
// its end changes it, to first order in the step. Returns the relative energy change by the time
// the axis has come down to 0.02 rad (all other spheres still clear of the base).
double pivot_energy_change(double dt, int substeps) {
  const Model m = model_with(
      {{"rods", {{"count", 1}}},
       {"plates", {{"amplitude", 0.0}, {"lid", false}}},
       {"materials", {{"rod_plate", {{"mu", 0.0}}}}},
       {"noise", {{"eps", 0.0}}},
       {"solver", {{"late_impacts", "time_of_impact"}, {"rod_plate_substeps", substeps}}},
       {"time", {{"dt", dt}}}});
  const double theta0 = 0.25;
  State s = rodbead::testing::empty_state(m);
  s.rods.axis[0] = Vec3(std::cos(theta0), 0, std::sin(theta0));
  s.rods.position[0] = Vec3(10, 10, m.rod.radius[0] - m.rod.offset[0] * std::sin(theta0));
  auto energy = [&](const State& now) {
    return rodbead::testing::rod_energy(m, now) + m.rod.mass * m.gravity * now.rods.position[0].z();
  };
  Simulator sim(m, s);
  const double start = energy(sim.state());
  while (sim.state().rods.axis[0].z() > std::sin(0.02))
    sim.step();
  return (energy(sim.state()) - start) / start;
}

} // namespace

TEST(RodImpacts, SubStepsSolveSustainedContactAsASmallerStepWould) {
  // The rod pivoting on its tail end (pivot_energy_change): the energy it gains by the time it
  // has come down (zero in exact dynamics; the end-of-step projections lift it by m g dt^2-sized
  // amounts, which the inelastic impulses do not quite take back) is first order in the step:
  // measured 1.18e-6 of the start at 5 us and 1.47e-7 at 0.625 us (8.0 times less); with 8
  // sub-steps at 5 us 1.47e-7, as at 0.625 us to three digits. So the sub-steps make the
  // sustained contact what a step of dt / 8 makes it.
  const double coarse = pivot_energy_change(5e-6, 1), fine = pivot_energy_change(6.25e-7, 1);
  const double sub = pivot_energy_change(5e-6, 8);
  std::printf("energy change: %.3g at 5 us, %.3g at 0.625 us, %.3g at 5 us with 8 sub-steps\n",
              coarse, fine, sub);
  EXPECT_LT(std::abs(coarse), 1e-5);
  EXPECT_GT(std::abs(coarse / fine), 4); // first order: 8 expected
  EXPECT_NEAR(sub / fine, 1, 0.1);
}
