// The mechanism of the paper must emerge, not be imposed: a lone rod on the vibrating plates
// moves, on average, towards its narrow end (Kumar et al. 2014 measured 3.6 +- 2.5 mm/s); a rod
// of equal spheres does not move at all (no polarity, no drive); a lone bead does not drift.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "rodbead/simulator.hpp"
#include "scene_builders.hpp"

using namespace rodbead;
using rodbead::testing::model_with;

namespace {

struct RodRun {
  double speed_along_axis; // mm/s, time average of v_xy . n_xy (positive: head first)
  double net_speed;        // mm/s, |net displacement| / time
};

// A tilted start: the rod at rest flat on the base is tilted by up to 0.01 rad, lifted 0.05 mm
// and given a spin of up to 1 rad/s about each axis, all drawn from the seed.
void tilt(State& s, std::uint64_t seed) {
  std::mt19937_64 draws(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Vec3 axis = s.rods.axis[0];
  axis.z() = 0.01 * u(draws);
  s.rods.axis[0] = axis.normalized();
  s.rods.position[0].z() += 0.05;
  s.rods.angular_velocity[0] = Vec3(u(draws), u(draws), u(draws));
}

RodRun run_rod(const nlohmann::json& patch, double seconds, std::uint64_t seed,
               bool tilted = false) {
  nlohmann::json scene = {{"rods", {{"count", 1}}}, {"box", {{"L", 4}}}, {"seed", seed}};
  if (!patch.is_null())
    scene.merge_patch(patch);
  const Model m = model_with(scene);
  Simulator sim(m);
  if (tilted)
    tilt(sim.mutable_state(), seed);
  const Vec3 start = sim.state().rods.position[0];
  const std::int64_t steps = std::int64_t(seconds / m.dt);
  double along = 0;
  for (std::int64_t i = 0; i < steps; ++i) {
    sim.step();
    const Vec3& v = sim.state().rods.velocity[0];
    const Vec3& a = sim.state().rods.axis[0];
    along += (v.x() * a.x() + v.y() * a.y()) / std::hypot(a.x(), a.y());
  }
  sim.check_health();
  const Vec3 d = sim.state().rods.position[0] - start;
  return {along / double(steps), std::hypot(d.x(), d.y()) / seconds};
}

struct MeanError {
  double mean, error; // error: standard error of the mean
};

MeanError mean_and_error(const std::vector<double>& values) {
  double mean = 0, var = 0;
  for (double v : values)
    mean += v / double(values.size());
  for (double v : values)
    var += (v - mean) * (v - mean) / double(values.size() - 1);
  return {mean, std::sqrt(var / double(values.size()))};
}

// The rod of 13 equal spheres, 8 starts of 1 s (flat at rest, or tilted): its mean speed along the
// axis must vanish within 3 s.e. + 0.002 mm/s, and each start must stay below bound_per_start.
void expect_no_direction(const nlohmann::json& patch, bool tilted, double bound_per_start,
                         const std::string& label) {
  nlohmann::json scene = {{"rod", {{"sphere_counts", {13}}, {"sphere_diameters", {1.1}}}}};
  scene.merge_patch(patch);
  std::vector<double> speeds;
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
    speeds.push_back(run_rod(scene, 1.0, seed, tilted).speed_along_axis);
  const auto [mean, error] = mean_and_error(speeds);
  std::printf("%s: mean along-axis speed %.3g +- %.2g mm/s\n", label.c_str(), mean, error);
  EXPECT_LT(std::abs(mean), 3 * error + 0.002) << label;
  for (double v : speeds)
    EXPECT_LT(std::abs(v), bound_per_start) << label;
}

} // namespace

TEST(SingleParticle, RodMovesTowardsItsHead) {
  // Sixteen independent rods (seeds 1-16: random headings), 2 s each, at the defaults. A minority
  // of starts falls into a tail-first rocking state at e = 0.1 (with time_of_impact at 4 us seed
  // 6 runs tail first at -7 mm/s; at 2.5 us seed 1 at -10), so the test asks for the mean over
  // starts, not for every start; eight starts left it at 2.95 standard errors. Measured at 4 us:
  // 11.12 +- 1.21 mm/s (docs/physics.md).
  std::vector<double> speeds;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    speeds.push_back(run_rod({}, 2.0, seed).speed_along_axis);
    std::printf("seed %llu: mean speed along the axis %.3f mm/s\n", (unsigned long long)seed,
                speeds.back());
  }
  const auto [mean, error] = mean_and_error(speeds);
  std::printf("mean %.3f +- %.3f mm/s\n", mean, error);
  EXPECT_GT(mean, 3 * error); // head first, at three standard errors
  EXPECT_GT(mean, 0.5);       // and a real speed, not a creep (mm/s)
}

TEST(SingleParticle, RodOfEqualSpheresHasNoDirection) {
  // Thirteen equal spheres: fore-aft symmetric, so no mean drive along the axis. Round-off and
  // the noise break the symmetry of a horizontal start, and such a rod can rock and creep either
  // way; over eight starts the mean along-axis speed must vanish within its error (3 s.e. + 0.002
  // mm/s), and every start must be slow next to the polar rod (12 mm/s).
  // - first_order: a flat rod's 13 plate contacts form one Gauss-Seidel island, and the rod
  //   bounces flat: 1.2e-6 and 0.9e-6 mm/s at 2.5 and 1.25 us, every start below 1e-5 mm/s, so
  //   each start must stay below 0.01 mm/s. Stopped at a cap it did not reach convergence in
  //   (solver.max_sweeps 50, the default until 2026-12-24), the sweep left an asymmetric iterate
  //   and the rod drifted at 0.0086 and 0.053 mm/s (docs/ACCURACY.md (iv k); fails here).
  // - time_of_impact (the default): each landing is taken in time, one sphere after another, and
  //   the rod rocks: single starts creep at up to 0.06 mm/s either way, so each start must stay
  //   below 0.1 mm/s (120 times below the polar rod). With every rod island swept forwards first
  //   (before 2026-12-24, docs/ACCURACY.md (iv m)) the mean was 0.134 +- 0.010 mm/s at 5 us and
  //   every start drifted the same way (fails here).
  struct Case {
    const char* late_impacts;
    double dt, bound_per_start; // s, mm/s
  };
  for (const Case c : {Case{"time_of_impact", 5e-6, 0.1}, Case{"time_of_impact", 4e-6, 0.1},
                       Case{"time_of_impact", 2.5e-6, 0.1}, Case{"time_of_impact", 1.25e-6, 0.1},
                       Case{"first_order", 2.5e-6, 0.01}, Case{"first_order", 1.25e-6, 0.01}}) {
    char label[96];
    std::snprintf(label, sizeof label, "symmetric rod, %s at dt = %g s", c.late_impacts, c.dt);
    expect_no_direction({{"time", {{"dt", c.dt}}}, {"solver", {{"late_impacts", c.late_impacts}}}},
                        false, c.bound_per_start, label);
  }
}

TEST(SingleParticle, TiltedRodOfEqualSpheresHasNoDirection) {
  // The rod of equal spheres from a tilted, spinning start (no exact ties at the first landing),
  // at 5 us, both schemes, Table 1's rod-plate e and e = 0. Before 2026-12-24 (docs/ACCURACY.md
  // (iv m)) the Gauss-Seidel sweeps of a rod's island always started at sphere 0, and
  // time_of_impact took landings that tie exactly (a rod left lying flat) in sphere order: the
  // rod drifted towards one end at 0.099 +- 0.012 mm/s (time_of_impact, e = 0.1), and at 0.60 +-
  // 0.04 with the sweeps' start drawn but the ties in order (e = 0). Measured since: 0.009 +-
  // 0.006 and -0.0005 +- 0.0015 (time_of_impact), -0.003 +- 0.005 and -0.0015 +- 0.0006
  // (first_order). Bounds as in the test above: the mean within 3 s.e. + 0.002 mm/s, each start
  // below 0.1 mm/s.
  for (const char* late_impacts : {"time_of_impact", "first_order"})
    for (const double e : {0.1, 0.0}) {
      char label[96];
      std::snprintf(label, sizeof label, "tilted symmetric rod, %s, e = %g", late_impacts, e);
      expect_no_direction({{"materials", {{"rod_plate", {{"e", e}}}}},
                           {"time", {{"dt", 5e-6}}},
                           {"solver", {{"late_impacts", late_impacts}}}},
                          true, 0.1, label);
    }
}
