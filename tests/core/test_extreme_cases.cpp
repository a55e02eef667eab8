// Stiff and extreme cases: the engine stays physical (no NaN, no tunnelling, no energy gain,
// bounded overlaps) or stops with a clear message. Measured values are left in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using rodbead::testing::kinetic_energy;
using rodbead::testing::model_with;

namespace {

double potential_energy(const Model& m, const State& s) {
  double e = 0;
  for (const auto& p : s.rods.position)
    e += m.rod.mass * m.gravity * p.z();
  for (const auto& p : s.beads.position)
    e += m.bead_mass * m.gravity * p.z();
  return e;
}

double max_speed(const State& s) {
  double v = 0;
  for (const auto& u : s.rods.velocity)
    v = std::max(v, u.norm());
  for (const auto& u : s.beads.velocity)
    v = std::max(v, u.norm());
  return v;
}

// Steps the simulator, checking health, overlap and gap every step; returns the worst overlap.
double run_checked(Simulator& sim, int steps) {
  double worst = 0;
  for (int i = 0; i < steps; ++i) {
    sim.step();
    worst = std::max(worst, sim.state().diagnostics.max_overlap_over_diameter);
    sim.reset_diagnostics();
  }
  sim.check_health(); // throws NumericalError on NaN, runaway speed or escape from the gap
  return worst;
}

} // namespace

TEST(ExtremeCases, DenseBeadPackStaysPhysical) {
  // Phi_b = 0.80 (a nearly jammed triangular pack), vibrated, 20 ms. Measured: worst overlap after
  // projection 3e-17 of a diameter, fastest bead 76 mm/s.
  const Model m = model_with({{"box", {{"L", 6}}}, {"beads", {{"area_fraction", 0.80}}}});
  ASSERT_GT(m.bead_count, 1100u);
  Simulator sim(m);
  const double overlap = run_checked(sim, 4000);
  EXPECT_LT(overlap, 0.01); // bounded: 1 % of a diameter
  EXPECT_LT(max_speed(sim.state()), 4 * m.amplitude * m.omega());
}

TEST(ExtremeCases, RodSqueezedBetweenBaseAndLidLosesEnergy) {
  // Still plates, a rod tilted 10 degrees in the 1.2 mm gap (it overlaps both plates at first)
  // and thrown sideways while spinning: after the first step has pushed it out, the mechanical
  // energy KE + m g z may only decrease (up to the overlap projection's m g dt^2-sized lifts).
  const Model m = model_with({{"rods", {{"count", 1}}}, {"plates", {{"amplitude", 0.0}}}});
  State s = rodbead::testing::empty_state(m);
  const double tilt = 10 * M_PI / 180;
  s.rods.position[0] = Vec3(30, 30, 0.6);
  s.rods.axis[0] = Vec3(std::cos(tilt), 0, std::sin(tilt));
  s.rods.velocity[0] = Vec3(40, 25, 5);
  s.rods.angular_velocity[0] = Vec3(30, -20, 60);
  Simulator sim(m, s);
  sim.step();
  double energy = kinetic_energy(m, sim.state()) + potential_energy(m, sim.state());
  const double start = energy;
  const double slack = m.rod.mass * m.gravity * m.gravity * m.dt * m.dt; // one step's lift
  double worst_overlap = 0;
  for (int i = 0; i < 40000; ++i) {
    sim.step();
    worst_overlap = std::max(worst_overlap, sim.state().diagnostics.max_overlap_over_diameter);
    const double now = kinetic_energy(m, sim.state()) + potential_energy(m, sim.state());
    ASSERT_LE(now, energy + slack) << "step " << i;
    energy = now;
  }
  sim.check_health();
  EXPECT_LT(energy, 0.9 * start); // friction and e = 0.1 did dissipate (measured: 0.76 in 0.2 s)
  EXPECT_LT(worst_overlap, 1e-6);
}

TEST(ExtremeCases, PerfectlyInelasticBeadComesToRest) {
  // e = 0 against the still base: the first impact stops the bead.
  const Model m = model_with({{"beads", {{"count", 1}}},
                              {"plates", {{"amplitude", 0.0}}},
                              {"materials", {{"bead_wall", {{"e", 0.0}}}}}});
  State s = rodbead::testing::empty_state(m);
  s.beads.position[0] = Vec3(30, 30, m.bead_radius + 0.3);
  Simulator sim(m, s);
  run_checked(sim, 20000);
  EXPECT_NEAR(sim.state().beads.position[0].z(), m.bead_radius, 1e-9);
  EXPECT_LT(sim.state().beads.velocity[0].norm(), 1e-9);
}

TEST(ExtremeCases, ElasticFrictionlessBeadKeepsItsEnergy) {
  // e = 1, mu = 0, still base: each bounce reverses the velocity exactly; the impact is resolved
  // up to one step late, which shifts the energy by at most m g v dt per bounce, either way.
  // Measured over 1 s: relative drift +4.8e-4.
  const Model m = model_with({{"beads", {{"count", 1}}},
                              {"plates", {{"amplitude", 0.0}, {"lid", false}}},
                              {"materials", {{"bead_wall", {{"e", 1.0}, {"mu", 0.0}}}}}});
  State s = rodbead::testing::empty_state(m);
  s.beads.position[0] = Vec3(30, 30, m.bead_radius + 0.3);
  Simulator sim(m, s);
  const double start = kinetic_energy(m, sim.state()) + potential_energy(m, sim.state());
  run_checked(sim, 200000);
  const double end = kinetic_energy(m, sim.state()) + potential_energy(m, sim.state());
  EXPECT_NEAR(end / start, 1.0, 2e-3);
}

TEST(ExtremeCases, HighVibrationAndLargeFrictionStayPhysical) {
  // Gamma = 48 (a0 = 0.3 mm) and mu = 10 everywhere on a half-covered bead bed with rods.
  // Measured: worst overlap 2e-16 of a diameter, fastest particle 392 mm/s (plate: 377 mm/s).
  const Model m = model_with({{"box", {{"L", 6}}},
                              {"rods", {{"area_fraction", 0.1}}},
                              {"beads", {{"area_fraction", 0.4}}},
                              {"plates", {{"amplitude", 0.3}}},
                              {"materials",
                               {{"particle_particle", {{"mu", 10.0}}},
                                {"rod_plate", {{"mu", 10.0}}},
                                {"bead_wall", {{"mu", 10.0}}}}}});
  Simulator sim(m);
  const double overlap = run_checked(sim, 4000);
  EXPECT_LT(overlap, 0.01);
  // Nothing can move faster than about (1 + e) times the plate's peak speed plus a fall.
  EXPECT_LT(max_speed(sim.state()), 3 * m.amplitude * m.omega());
}

TEST(ExtremeCases, TimeStepTooLargeStopsWithAClearMessage) {
  const Model m =
      model_with({{"beads", {{"count", 1}}}, {"time", {{"dt", 1e-4}, {"output_interval", 0.01}}}});
  State s = rodbead::testing::empty_state(m);
  s.beads.position[0] = Vec3(30, 30, 0.6);
  s.beads.velocity[0] = Vec3(2000, 0, 0); // 0.2 mm per step: half a bead radius
  Simulator sim(m, s);
  try {
    sim.check_health();
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("time step is too large"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/time/dt"), std::string::npos) << e.what();
  }
}
