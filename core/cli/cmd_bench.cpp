// rodbead bench: fixed reference scenes, a fixed number of steps, one JSON line each with
// sphere-steps per second per core and wall seconds per simulated second (docs/BENCHMARKS.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "build_info_json.hpp"
#include "commands.hpp"
#include "rodbead/scene.hpp"
#include "rodbead/simulator.hpp"

namespace rodbead::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: rodbead bench [--scene NAME] [--steps N] [--warmup N] [--set key=value]...

Runs the reference scenes single-threaded and prints one JSON line per scene (rates per core
use the process's CPU time; wall_s_per_sim_s is also given):
  flock_L14       the paper's homogeneous flock state at L = 14 (Phi_r = 0.11, Phi_b = 0.60)
  beads_only_L14  beads only at Phi_b = 0.60, L = 14
  flock_L28       as flock_L14 at L = 28
Beads get a 10 mm/s horizontal kick in a random direction (else the lattice start never
collides); each scene is stepped --warmup steps, then timed for --steps steps (both by default
0.1 s of simulated time at the scene's time step: 25000 steps at the default 4 us of the rod
scenes, 20000 at the beads' 5 us). --set overrides a scene key for every scene (e.g.
time.dt=1e-5).
)";

struct BenchScene {
  const char* name;
  nlohmann::json scene;
};

std::vector<BenchScene> reference_scenes() {
  using nlohmann::json;
  return {
      {"flock_L14", json{{"box", {{"L", 14}}},
                         {"rods", {{"area_fraction", 0.11}}},
                         {"beads", {{"area_fraction", 0.60}}}}},
      {"beads_only_L14",
       json{{"box", {{"L", 14}}}, {"rods", {{"count", 0}}}, {"beads", {{"area_fraction", 0.60}}}}},
      {"flock_L28", json{{"box", {{"L", 28}}},
                         {"rods", {{"area_fraction", 0.11}}},
                         {"beads", {{"area_fraction", 0.60}}}}},
  };
}

// Beads start at rest on a lattice wider than their diameter and, vibrated, would only bounce
// vertically without ever touching: every bead gets a 10 mm/s horizontal kick in a random
// direction (fixed seed), so that the bench times a bed that collides, as in a real run.
void stir_beads(State& s) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> angle(0, 2 * 3.141592653589793);
  for (Vec3& v : s.beads.velocity) {
    const double a = angle(rng);
    v = Vec3(10 * std::cos(a), 10 * std::sin(a), 0);
  }
}

nlohmann::json stage_fractions(const StageTimes& t) {
  const double total = t.total();
  return {{"free_flight", t.free_flight / total},
          {"spheres", t.spheres / total},
          {"neighbours", t.neighbours / total},
          {"narrow_phase", t.narrow_phase / total},
          {"solve", t.solve / total},
          {"noise", t.noise / total},
          {"projection", t.projection / total}};
}

// Steps in the default warm-up and timed windows: 0.1 s of simulated time.
long default_steps(const Model& m) {
  return std::lround(0.1 / m.dt);
}

nlohmann::json run_one(const BenchScene& bench, const std::vector<std::string>& overrides,
                       std::optional<long> warmup_steps, std::optional<long> timed_steps) {
  nlohmann::json scene = bench.scene;
  apply_overrides(scene, overrides);
  Simulator sim(build_model(scene, std::string("bench scene ") + bench.name));
  const long warmup = warmup_steps.value_or(default_steps(sim.model()));
  const long steps = timed_steps.value_or(default_steps(sim.model()));
  stir_beads(sim.mutable_state());
  for (long i = 0; i < warmup; ++i)
    sim.step();
  const WorkCounters before = sim.state().work;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  for (long i = 0; i < steps; ++i)
    sim.step();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // CPU time of this (single-threaded) process: the per-core rate, robust to a loaded machine.
  const double cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  sim.check_health();
  const Model& m = sim.model();
  const double spheres = double(m.rod_count * m.rod.radius.size() + m.bead_count);
  const WorkCounters& after = sim.state().work;
  return {
      {"scene", bench.name},
      {"rods", m.rod_count},
      {"beads", m.bead_count},
      {"spheres", spheres},
      {"dt", m.dt},
      {"steps", steps},
      {"wall_s", wall},
      {"cpu_s", cpu},
      {"sphere_steps_per_s_per_core", spheres * steps / cpu},
      {"wall_s_per_sim_s", wall / (steps * m.dt)},
      {"cpu_s_per_sim_s", cpu / (steps * m.dt)},
      {"pairs_per_step", double(after.pair_checks - before.pair_checks) / steps},
      {"neighbour_rebuilds", after.neighbour_rebuilds - before.neighbour_rebuilds},
      {"drift_measurements", after.drift_measurements - before.drift_measurements},
      {"coulomb_fallbacks", after.coulomb_fallbacks - before.coulomb_fallbacks},
      {"rod_impacts_in_time_per_step",
       double(after.rod_impacts_in_time - before.rod_impacts_in_time) / steps},
      {"rod_impact_caps", after.rod_impact_caps - before.rod_impact_caps},
      {"soft_plate_rods_per_step", double(after.soft_plate_rods - before.soft_plate_rods) / steps},
      {"soft_plate_fallbacks", after.soft_plate_fallbacks - before.soft_plate_fallbacks},
      {"rod_touches_per_step", double(after.rod_touches - before.rod_touches) / steps},
      {"rod_pair_carries_per_step",
       double(after.rod_pair_carries - before.rod_pair_carries) / steps},
      {"stage_fraction", stage_fractions(sim.times())},
      {"build", nlohmann::json::parse(build_info_json("rodbead bench", {"core"}))["identity"]}};
}

} // namespace

int bench_main(int argc, char** argv) {
  std::string only;
  std::optional<long> steps, warmup; // unset: 0.1 s of simulated time each
  std::vector<std::string> overrides;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "-h" || arg == "--help")
      return std::fputs(kHelp, stdout), 0;
    if (arg == "--build-info")
      return std::puts(build_info_json("rodbead bench", {"core"}).c_str()), 0;
    if (arg == "--scene" && has_value)
      only = argv[++i];
    else if (arg == "--steps" && has_value)
      steps = std::atol(argv[++i]);
    else if (arg == "--warmup" && has_value)
      warmup = std::atol(argv[++i]);
    else if (arg == "--set" && has_value)
      overrides.push_back(argv[++i]);
    else {
      std::fprintf(stderr, "rodbead bench: bad argument '%s'\n\n%s", arg.c_str(), kHelp);
      return 2;
    }
  }
  if ((steps && *steps <= 0) || (warmup && *warmup < 0))
    return std::fputs("rodbead bench: --steps must be > 0 and --warmup >= 0\n", stderr), 2;
  bool ran = false;
  try {
    for (const auto& bench : reference_scenes()) {
      if (!only.empty() && only != bench.name)
        continue;
      std::puts(run_one(bench, overrides, warmup, steps).dump().c_str());
      std::fflush(stdout);
      ran = true;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rodbead bench: %s\n", e.what());
    return 1;
  }
  if (!ran)
    return std::fprintf(stderr, "rodbead bench: no scene named '%s'\n", only.c_str()), 2;
  return 0;
}

} // namespace rodbead::cli
