// Error against run time (docs/ACCURACY.md): one measurement per invocation, one JSON line out.
//
//   accuracy_study impacts --dt DT
//       bouncing bead on the vibrating base: the first three impact times of the engine (sub-step
//       crossing of its ballistic flight, as tests/core/test_plates.cpp) against the exact
//       event-driven reference (root finding).
//   accuracy_study rod --dt DT --seeds A:B --seconds T [--transient T0] [--set k=v]...
//       one rod in an 18 mm periodic box per seed: time mean of v_xy . n_xy / |n_xy| per start
//       (positive: head first), the mean over starts and its standard error.
//   accuracy_study bed --dt DT --seconds T --transient T0 [--kick V] [--sample S]
//       the L = 14 bead bed (beads only, Phi_b = 0.60): mean over beads and samples of |v_xy|
//       after the transient, block-averaged error. The lattice start has no horizontal motion at
//       all, so every bead gets a horizontal velocity of size V (random direction) at t = 0.
//   accuracy_study flock --seconds T --transient T0 [--set solver.k=v]...
//       the flock scene (L = 14, Phi_r = 0.11, Phi_b = 0.60): the state after T0 s with the
//       default solver is the common start of every setting; then T s with the given settings:
//       mean |v_xy| of beads and rods, rod speed along the axis, the fraction of rods moving tail
//       first (speed along the axis negative, per sample), diagnostics.
//   accuracy_study flock --independent --seeds A:B --seconds T --transient T0 [--set k=v]...
//       independent realisations: per seed S, the whole run (random start, T0 s of transient,
//       T s measured) under the scene seed S (initial condition and plate noise) and the given
//       settings; one line per seed, then (for two or more seeds) a summary line with the mean and
//       the standard error over the seeds. With --block B (s) the rods' speed along the axis and
//       their share tail first are also given per block of B s of the measured window
//       (rod_along_blocks, rod_reversed_blocks), and the polar order of their heads and of their
//       senses of motion (polar_order_blocks, motion_order_blocks): how they evolve in time.
//       With --transient-set k=v
//       (repeatable) the transient runs with these overrides too (e.g. time.dt=3.125e-7 and
//       noise.eps=0.1 to bring a lone rod into its tail-first cycle), the measurement from its end.
//   accuracy_study kick --dt DT --seeds A:B --kick-type T --kick D [--kicks K] [--transient T0]
//       the single rod of `rod` (18 mm box) knocked off its bouncing cycle: after T0 s, K times
//       per seed, a kick of size D of type T (along: D mm/s off its speed along the axis; vz: D
//       mm/s up; tilt: D rad/s about the horizontal perpendicular to the axis; roll: D rad/s about
//       the axis; yaw: D rad/s about z; side: D mm/s along the horizontal perpendicular to the
//       axis; all but along and vz alternate in sign), then 30 plate periods recorded and 0.37 ms
//       more (so that the next kick falls at another phase); per period after the kick the mean
//       along-axis speed, the distance lost per kick against the speed over the 30 periods
//       before the first kick, and the fraction of kicks after which the rod moves tail first
//       (mean along-axis speed over periods 10-30 negative); means and standard errors over seeds;
//       and the transitions: of the kicks that found the rod head first (over periods 10-30 after
//       the kick before, or the 30 periods before the first), how many left it tail first, and
//       the reverse. --kick-shift S lengthens seed i's transient by (i - first) S: without noise
//       every seed is the same rod, and the shift puts their kicks at other phases of the plates.
//   accuracy_study tau --eps E --seeds A:B --seconds T [--dt DT] [--sample S] [--transient T0]
//       single-rod heading: C(t) = <cos(theta(t0 + t) - theta(t0))> over origins and starts, fitted
//       by exp(-t / tau) (ln C through the origin, t up to where C falls to 0.3 or the window),
//       tau's error by jackknife over starts; also tau_msd = 1 / D from <dtheta^2> = 2 D t.
//
// Times: `cpu_per_sim_s` is the thread CPU time of the stepping alone per simulated second
// (robust to the load of a shared machine), `wall_per_sim_s` its wall time.
#include <time.h>

#include "bouncing_bead.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rodbead/scene.hpp"
#include "rodbead/simulator.hpp"
#include "rodbead/trajectory_writer.hpp"

using namespace rodbead;
using nlohmann::json;

namespace {

struct Args {
  std::string command;
  double dt = 5e-6, seconds = 1, transient = 0, kick = 10, sample = 1e-3, eps = 0.015;
  double max_lag = 0; // tau: cap on the fitted lags (s); 0 = a quarter of the run
  double block = 0;   // flock: length of the blocks of the time series (s); 0 = none
  std::uint64_t seed_first = 1, seed_last = 8;
  std::string kick_type = "tilt"; // kick
  int kicks = 30;                 // kick: per seed
  double kick_shift = 0;    // kick: seed i's transient is longer by (i - first) times this (s)
  bool independent = false; // flock: a fresh start and transient per seed
  std::vector<std::string> sets;
  std::vector<std::string> transient_sets; // flock --independent: overrides for the transient only
  std::vector<std::string> variants;       // flock: comma-separated key=value lists, one run each
};

Args parse(int argc, char** argv) {
  if (argc < 2)
    throw std::runtime_error("usage: accuracy_study impacts|rod|kick|bed|flock|tau [options]");
  Args a;
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--independent") {
      a.independent = true;
      continue;
    }
    if (i + 1 >= argc)
      throw std::runtime_error("missing value after " + k);
    const std::string v = argv[++i];
    if (k == "--dt")
      a.dt = std::stod(v);
    else if (k == "--seconds")
      a.seconds = std::stod(v);
    else if (k == "--transient")
      a.transient = std::stod(v);
    else if (k == "--kick")
      a.kick = std::stod(v);
    else if (k == "--sample")
      a.sample = std::stod(v);
    else if (k == "--kick-type")
      a.kick_type = v;
    else if (k == "--kicks")
      a.kicks = std::stoi(v);
    else if (k == "--kick-shift")
      a.kick_shift = std::stod(v);
    else if (k == "--eps")
      a.eps = std::stod(v);
    else if (k == "--max-lag")
      a.max_lag = std::stod(v);
    else if (k == "--block")
      a.block = std::stod(v);
    else if (k == "--set")
      a.sets.push_back(v);
    else if (k == "--transient-set")
      a.transient_sets.push_back(v);
    else if (k == "--variant")
      a.variants.push_back(v);
    else if (k == "--seeds") {
      const auto colon = v.find(':');
      a.seed_first = std::stoull(v.substr(0, colon));
      a.seed_last = colon == std::string::npos ? a.seed_first : std::stoull(v.substr(colon + 1));
    } else
      throw std::runtime_error("unknown option " + k);
  }
  return a;
}

double thread_cpu() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Times the stepping only.
struct Clock {
  double cpu = 0, wall = 0;
  double c0 = 0;
  std::chrono::steady_clock::time_point w0;
  void start() { c0 = thread_cpu(), w0 = std::chrono::steady_clock::now(); }
  void stop() {
    cpu += thread_cpu() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  }
};

// The frame time of a model must be a multiple of dt: the study steps by hand, so the output
// interval only has to satisfy the validator.
json base_scene(double dt) {
  return {{"time", {{"dt", dt}, {"duration", dt * 1000}, {"output_interval", dt * 1000}}}};
}

Model make_model(json scene, const std::vector<std::string>& sets, const std::string& what) {
  apply_overrides(scene, sets);
  return build_model(scene, what);
}

std::int64_t steps_for(double seconds, double dt) {
  return std::llround(seconds / dt);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x;
  return v.empty() ? NAN : s / double(v.size());
}

double standard_error(const std::vector<double>& v) {
  if (v.size() < 2)
    return NAN;
  const double m = mean(v);
  double s = 0;
  for (double x : v)
    s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1) / double(v.size()));
}

double sd(const std::vector<double>& v) {
  return standard_error(v) * std::sqrt(double(v.size()));
}

// Error of the mean of a correlated series: blocks of doubling length until the estimate stops
// growing (Flyvbjerg and Petersen 1989); returns the largest estimate with at least 8 blocks.
double block_error(std::vector<double> x) {
  double best = standard_error(x);
  while (x.size() >= 16) {
    std::vector<double> y(x.size() / 2);
    for (std::size_t i = 0; i < y.size(); ++i)
      y[i] = 0.5 * (x[2 * i] + x[2 * i + 1]);
    x.swap(y);
    if (x.size() >= 8)
      best = std::max(best, standard_error(x));
  }
  return best;
}

// ---------------------------------------------------------------------------------- impacts

// The engine's first `count` impact times for a release height h0 (bouncing_bead.hpp).
std::vector<double> engine_impacts(const Model& m, double h0, int count, Clock* clock) {
  Simulator sim = rodbead::testing::released_bead(m, h0);
  const std::vector<double> impacts = rodbead::testing::engine_impacts(sim, count);
  if (clock) { // cost: the same bead, stepped on for 0.2 s of bouncing
    clock->start();
    for (std::int64_t i = 0, n = steps_for(0.2, m.dt); i < n; ++i)
      sim.step();
    clock->stop();
  }
  return impacts;
}

// Impacts 1-3 for h0 = 0.2 mm (the test's case) and, because which step an impact falls in makes
// single halvings noisy, the mean |error| over 40 release heights h0 = 0.05 ... 0.35 mm.
json run_impacts(const Args& a) {
  json scene = base_scene(a.dt);
  scene["rods"] = {{"count", 0}};
  scene["beads"] = {{"count", 1}};
  scene["plates"] = {{"lid", false}};
  const Model m = make_model(scene, a.sets, "impacts");
  const int count = 3, heights = 40;
  Clock clock;
  const auto reference = rodbead::testing::reference_impacts(m, 0.2, count);
  const auto engine = engine_impacts(m, 0.2, count, &clock);
  json errors = json::array();
  for (std::size_t i = 0; i < engine.size(); ++i)
    errors.push_back(engine[i] - reference[i]);
  std::vector<double> mean_abs(count, 0);
  double worst = 0;
  int found = 0, outliers = 0; // outliers: a height with an impact off by more than 0.2 ms
  for (int k = 0; k < heights; ++k) {
    const double h0 = 0.05 + 0.3 * k / (heights - 1);
    const auto ref = rodbead::testing::reference_impacts(m, h0, count),
               eng = engine_impacts(m, h0, count, nullptr);
    if (int(eng.size()) != count)
      continue;
    ++found;
    double height_worst = 0;
    for (int i = 0; i < count; ++i) {
      const double e = std::abs(eng[i] - ref[i]);
      mean_abs[i] += e;
      height_worst = std::max(height_worst, e);
    }
    worst = std::max(worst, height_worst);
    outliers += height_worst > 2e-4;
  }
  for (double& e : mean_abs)
    e /= found;
  std::vector<double> median(count);
  for (int i = 0; i < count; ++i) {
    std::vector<double> v;
    for (int k = 0; k < heights; ++k) {
      const double h0 = 0.05 + 0.3 * k / (heights - 1);
      const auto ref = rodbead::testing::reference_impacts(m, h0, count),
                 eng = engine_impacts(m, h0, count, nullptr);
      if (int(eng.size()) == count)
        v.push_back(std::abs(eng[i] - ref[i]));
    }
    std::sort(v.begin(), v.end());
    median[i] = v.empty() ? NAN : 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
  }
  return {{"dt", a.dt},
          {"h0_0.2", {{"impacts", engine}, {"reference", reference}, {"errors_s", errors}}},
          {"heights", found},
          {"mean_abs_error_s", mean_abs},
          {"median_abs_error_s", median},
          {"worst_error_s", worst},
          {"heights_off_by_over_0.2ms", outliers},
          {"cpu_per_sim_s", clock.cpu / 0.2},
          {"wall_per_sim_s", clock.wall / 0.2}};
}

// -------------------------------------------------------------------------------------- rod

double heading(const Vec3& axis) {
  return std::atan2(axis.y(), axis.x());
}

double along_axis_speed(const State& s, std::size_t r) {
  const Vec3& v = s.rods.velocity[r];
  const Vec3& n = s.rods.axis[r];
  return (v.x() * n.x() + v.y() * n.y()) / std::hypot(n.x(), n.y());
}

// One rod, one start: time mean of the along-axis speed after the transient, the net speed and
// (when `theta` is given) the unwrapped heading every `sample` s after the transient.
struct RodResult {
  double speed = 0, net_speed = 0, cpu = 0, wall = 0, simulated = 0;
  double kicks_per_s = 0; // noise draws (rod-plate impacts above the threshold) per second
  std::vector<double> block_speeds; // 0.5 s block means
};

// One rod in an 18 mm periodic box (L = 4 rod lengths), no beads, under the scene seed `seed`.
json single_rod_scene(double dt, std::uint64_t seed) {
  json scene = base_scene(dt);
  scene["rods"] = {{"count", 1}};
  scene["beads"] = {{"count", 0}};
  scene["box"] = {{"L", 4}};
  scene["seed"] = seed;
  return scene;
}

RodResult run_one_rod(const Args& a, std::uint64_t seed, std::vector<double>* theta) {
  json scene = single_rod_scene(a.dt, seed);
  if (a.command == "tau")
    scene["noise"] = {{"eps", a.eps}};
  const Model m = make_model(scene, a.sets, "single rod");
  Simulator sim(m);
  Clock clock;
  const std::int64_t transient = steps_for(a.transient, a.dt),
                     total = transient + steps_for(a.seconds, a.dt);
  const std::int64_t every = std::max<std::int64_t>(1, steps_for(a.sample, a.dt));
  const std::int64_t block = steps_for(0.5, a.dt);
  double along = 0, block_sum = 0, last = 0, unwrapped = 0;
  std::int64_t block_n = 0;
  Vec3 start = sim.state().rods.position[0];
  last = heading(sim.state().rods.axis[0]);
  RodResult out;
  std::uint64_t draws0 = 0;
  clock.start();
  for (std::int64_t i = 0; i < total; ++i) {
    sim.step();
    if (i + 1 <= transient) {
      if (i + 1 == transient)
        start = sim.state().rods.position[0], last = heading(sim.state().rods.axis[0]),
        draws0 = sim.state().work.noise_draws;
      continue;
    }
    const double u = along_axis_speed(sim.state(), 0);
    along += u;
    block_sum += u;
    if (++block_n == block)
      out.block_speeds.push_back(block_sum / double(block)), block_sum = 0, block_n = 0;
    if (theta && (i + 1 - transient) % every == 0) {
      const double h = heading(sim.state().rods.axis[0]);
      unwrapped += std::remainder(h - last, 2 * std::numbers::pi);
      last = h;
      theta->push_back(unwrapped);
    }
  }
  clock.stop();
  sim.check_health();
  const Vec3 d = sim.state().rods.position[0] - start;
  out.speed = along / double(total - transient);
  out.kicks_per_s = double(sim.state().work.noise_draws - draws0) / a.seconds;
  out.net_speed = std::hypot(d.x(), d.y()) / a.seconds;
  out.cpu = clock.cpu;
  out.wall = clock.wall;
  out.simulated = double(total) * a.dt;
  return out;
}

json run_rods(const Args& a) {
  std::vector<double> speeds, net;
  json per_seed = json::array();
  double cpu = 0, wall = 0, simulated = 0;
  for (std::uint64_t seed = a.seed_first; seed <= a.seed_last; ++seed) {
    const RodResult r = run_one_rod(a, seed, nullptr);
    speeds.push_back(r.speed);
    net.push_back(r.net_speed);
    cpu += r.cpu, wall += r.wall, simulated += r.simulated;
    per_seed.push_back({{"seed", seed},
                        {"speed", r.speed},
                        {"net_speed", r.net_speed},
                        {"block_sd", sd(r.block_speeds)},
                        {"kicks_per_s", r.kicks_per_s}});
  }
  std::vector<double> head_first;
  for (double v : speeds)
    if (v > 0)
      head_first.push_back(v);
  return {{"dt", a.dt},
          {"sets", a.sets},
          {"seconds", a.seconds},
          {"transient", a.transient},
          {"starts", speeds.size()},
          {"mean_speed", mean(speeds)},
          {"speed_error", standard_error(speeds)},
          {"speed_sd", sd(speeds)},
          {"head_first_starts", head_first.size()},
          {"head_first_mean", mean(head_first)},
          {"head_first_error", standard_error(head_first)},
          {"mean_net_speed", mean(net)},
          {"net_speed_error", standard_error(net)},
          {"per_seed", per_seed},
          {"cpu_per_sim_s", cpu / simulated},
          {"wall_per_sim_s", wall / simulated}};
}

// ------------------------------------------------------------------------------------ kick

// Knocks rod 0 off its cycle: `size` of `type` (see the header), `sign` for the angular kicks.
void kick_rod(State& s, const std::string& type, double size, double sign) {
  const Vec3 a = s.rods.axis[0];
  const double h = std::hypot(a.x(), a.y());
  const Vec3 along(a.x() / h, a.y() / h, 0), across(-a.y() / h, a.x() / h, 0);
  if (type == "along")
    s.rods.velocity[0] -= size * along;
  else if (type == "vz")
    s.rods.velocity[0].z() += size;
  else if (type == "tilt")
    s.rods.angular_velocity[0] += sign * size * across;
  else if (type == "roll")
    s.rods.angular_velocity[0] += sign * size * a;
  else if (type == "yaw")
    s.rods.angular_velocity[0].z() += sign * size;
  else if (type == "side")
    s.rods.velocity[0] += sign * size * across;
  else
    throw std::runtime_error("unknown --kick-type " + type + " (along, vz, tilt, roll, yaw, side)");
}

// The mean along-axis speed over `periods` plate periods of `per` steps each, appended to `out`.
void record_periods(Simulator& sim, int periods, std::int64_t per, std::vector<double>& out) {
  for (int p = 0; p < periods; ++p) {
    double u = 0;
    for (std::int64_t j = 0; j < per; ++j) {
      sim.step();
      u += along_axis_speed(sim.state(), 0);
    }
    out.push_back(u / double(per));
  }
}

json run_kick(const Args& a) {
  constexpr int kPeriods = 30;
  const std::int64_t offset = steps_for(0.37e-3, a.dt);
  std::vector<double> curve(kPeriods, 0.0), lost, reference, reversed;
  int from_head = 0, from_tail = 0, head_to_tail = 0, tail_to_head = 0;
  Clock clock;
  for (std::uint64_t seed = a.seed_first; seed <= a.seed_last; ++seed) {
    const Model m = make_model(single_rod_scene(a.dt, seed), a.sets, "kicked rod");
    const double period = 1 / m.frequency;
    const std::int64_t per = steps_for(period, a.dt);
    if (std::abs(double(per) * a.dt - period) > 1e-3 * a.dt)
      throw std::runtime_error("kick: the plate period must be a whole number of steps");
    Simulator sim(m);
    clock.start();
    const double transient = a.transient + double(seed - a.seed_first) * a.kick_shift;
    for (std::int64_t i = 0, n = steps_for(transient, a.dt); i < n; ++i)
      sim.step();
    std::vector<double> before;
    record_periods(sim, kPeriods, per, before);
    const double u0 = mean(before);
    double seed_lost = 0, seed_reversed = 0;
    bool tail_first = std::accumulate(before.begin() + 10, before.end(), 0.0) < 0;
    for (int k = 0; k < a.kicks; ++k) {
      kick_rod(sim.mutable_state(), a.kick_type, a.kick, k % 2 ? 1.0 : -1.0);
      std::vector<double> after;
      record_periods(sim, kPeriods, per, after);
      for (std::int64_t i = 0; i < offset; ++i)
        sim.step();
      double late = 0;
      for (int p = 0; p < kPeriods; ++p) {
        curve[p] += after[p];
        seed_lost += (u0 - after[p]) * period / a.kicks;
        late += p >= 10 ? after[p] : 0.0;
      }
      seed_reversed += late < 0 ? 1.0 / a.kicks : 0.0;
      (tail_first ? from_tail : from_head) += 1;
      (tail_first ? tail_to_head : head_to_tail) += (late < 0) != tail_first;
      tail_first = late < 0;
    }
    clock.stop();
    lost.push_back(seed_lost);
    reversed.push_back(seed_reversed);
    reference.push_back(u0);
  }
  const double kicks = double(lost.size()) * a.kicks;
  for (double& u : curve)
    u /= kicks;
  return {{"dt", a.dt},
          {"kick_type", a.kick_type},
          {"kick", a.kick},
          {"kicks_per_seed", a.kicks},
          {"seeds", lost.size()},
          {"transient", a.transient},
          {"sets", a.sets},
          {"speed_before", mean(reference)},
          {"speed_before_error", standard_error(reference)},
          {"lost_mm", mean(lost)},
          {"lost_mm_error", standard_error(lost)},
          {"reversed_fraction", mean(reversed)},
          {"reversed_fraction_error", standard_error(reversed)},
          {"kick_shift", a.kick_shift},
          {"kicks_from_head_first", from_head},
          {"head_to_tail", head_to_tail},
          {"kicks_from_tail_first", from_tail},
          {"tail_to_head", tail_to_head},
          {"speed_per_period_after", curve},
          {"cpu_s", clock.cpu}};
}

// ------------------------------------------------------------------------------------- bed

double mean_horizontal_speed(const std::vector<Vec3>& v) {
  double s = 0;
  for (const Vec3& x : v)
    s += std::hypot(x.x(), x.y());
  return v.empty() ? 0 : s / double(v.size());
}

json run_bed(const Args& a) {
  json scene = base_scene(a.dt);
  scene["box"] = {{"L", 14}};
  scene["rods"] = {{"count", 0}};
  scene["beads"] = {{"area_fraction", 0.6}};
  const Model m = make_model(scene, a.sets, "bead bed");
  State s = make_initial_state(m);
  std::mt19937_64 rng(m.seed);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi);
  for (Vec3& v : s.beads.velocity) {
    const double phi = angle(rng);
    v.x() = a.kick * std::cos(phi), v.y() = a.kick * std::sin(phi);
  }
  Simulator sim(m, s);
  const std::int64_t transient = steps_for(a.transient, a.dt),
                     total = transient + steps_for(a.seconds, a.dt);
  const std::int64_t every = std::max<std::int64_t>(1, steps_for(a.sample, a.dt));
  std::vector<double> series, transient_series;
  std::uint64_t unresolved = 0, steps = 0, contacts = 0;
  double overlap = 0;
  Clock clock;
  for (std::int64_t i = 0; i < total; ++i) {
    clock.start();
    sim.step();
    clock.stop();
    if ((i + 1) % every)
      continue;
    const double v = mean_horizontal_speed(sim.state().beads.velocity);
    (i + 1 <= transient ? transient_series : series).push_back(v);
    const Diagnostics& d = sim.state().diagnostics;
    if (i + 1 > transient) {
      unresolved += d.unresolved_contacts, steps += d.steps, contacts += d.contact_steps;
      overlap = std::max(overlap, d.max_overlap_over_diameter);
    }
    sim.reset_diagnostics();
  }
  sim.check_health();
  // transient profile: mean of each tenth of the transient
  json profile = json::array();
  const std::size_t tenth = std::max<std::size_t>(1, transient_series.size() / 10);
  for (std::size_t i = 0; i + tenth <= transient_series.size(); i += tenth) {
    double sum = 0;
    for (std::size_t j = i; j < i + tenth; ++j)
      sum += transient_series[j];
    profile.push_back(sum / double(tenth));
  }
  const double simulated = double(total) * a.dt;
  return {
      {"dt", a.dt},
      {"sets", a.sets},
      {"beads", m.bead_count},
      {"kick", a.kick},
      {"transient", a.transient},
      {"seconds", a.seconds},
      {"mean_vxy", mean(series)},
      {"vxy_error", block_error(series)},
      {"first_half", mean(std::vector<double>(series.begin(), series.begin() + series.size() / 2))},
      {"second_half", mean(std::vector<double>(series.begin() + series.size() / 2, series.end()))},
      {"transient_profile", profile},
      {"unresolved_per_step", double(unresolved) / double(steps)},
      {"contacts_per_step", double(contacts) / double(steps)},
      {"max_overlap_over_diameter", overlap},
      {"cpu_per_sim_s", clock.cpu / simulated},
      {"wall_per_sim_s", clock.wall / simulated}};
}

// ----------------------------------------------------------------------------------- flock

// T s of the flock from the simulator's present state: mean |v_xy| of beads and rods, rod speed
// along the axis, diagnostics.
json measure_flock(const Args& a, Simulator& sim, const Model& m,
                   const std::vector<std::string>& sets) {
  const std::int64_t total = steps_for(a.seconds, a.dt);
  const std::int64_t every = std::max<std::int64_t>(1, steps_for(a.sample, a.dt));
  std::vector<double> beads, rods, along, reversed, polar, motion;
  // Per block of the time series: the samples' sums of along, reversed, polar and motion, and
  // their count.
  const std::int64_t per_block = a.block > 0 ? steps_for(a.block, a.dt) : total;
  const std::size_t blocks = std::size_t((total + per_block - 1) / per_block);
  std::vector<double> along_sum(blocks, 0.0), reversed_sum(blocks, 0.0), polar_sum(blocks, 0.0),
      motion_sum(blocks, 0.0), samples(blocks, 0.0);
  std::uint64_t unresolved = 0, steps = 0, clamps = 0, contacts = 0;
  double overlap = 0;
  const std::uint64_t sweeps0 = sim.state().work.solver_sweeps;
  const StageTimes times0 = sim.times();
  int max_sweeps = 0;
  Clock clock;
  for (std::int64_t i = 0; i < total; ++i) {
    clock.start();
    sim.step();
    clock.stop();
    if ((i + 1) % every)
      continue;
    const State& s = sim.state();
    beads.push_back(mean_horizontal_speed(s.beads.velocity));
    rods.push_back(mean_horizontal_speed(s.rods.velocity));
    double u = 0, tail_first = 0, mx = 0, my = 0; // (mx, my): the sum of the heading of motion
    for (std::size_t r = 0; r < s.rods.size(); ++r) {
      const double speed = along_axis_speed(s, r);
      u += speed / double(s.rods.size());
      tail_first += speed < 0 ? 1.0 / double(s.rods.size()) : 0.0;
      const Vec3& n = s.rods.axis[r];
      const double sense = (speed < 0 ? -1.0 : 1.0) / std::hypot(n.x(), n.y());
      mx += sense * n.x(), my += sense * n.y();
    }
    along.push_back(u);
    reversed.push_back(tail_first);
    // The paper's P = |<n_i>| of the heads, and the same of the rods' senses of motion (n_i, or
    // -n_i for a rod running tail first): they differ by the tail-first rods of a moving flock.
    polar.push_back(polar_order(s.rods));
    motion.push_back(s.rods.size() ? std::hypot(mx, my) / double(s.rods.size()) : 0.0);
    const std::size_t block = std::size_t(i / per_block);
    along_sum[block] += u, reversed_sum[block] += tail_first, samples[block] += 1;
    polar_sum[block] += polar.back(), motion_sum[block] += motion.back();
    const Diagnostics& d = sim.state().diagnostics;
    unresolved += d.unresolved_contacts, steps += d.steps, clamps += d.energy_clamps;
    contacts += d.contact_steps;
    overlap = std::max(overlap, d.max_overlap_over_diameter);
    max_sweeps = std::max(max_sweeps, d.max_solver_sweeps);
    sim.reset_diagnostics();
  }
  sim.check_health();
  const double simulated = double(total) * a.dt;
  const StageTimes& t1 = sim.times();
  const double stage_total = t1.total() - times0.total();
  const json stages = {{"free_flight", (t1.free_flight - times0.free_flight) / stage_total},
                       {"spheres", (t1.spheres - times0.spheres) / stage_total},
                       {"neighbours", (t1.neighbours - times0.neighbours) / stage_total},
                       {"narrow_phase", (t1.narrow_phase - times0.narrow_phase) / stage_total},
                       {"solve", (t1.solve - times0.solve) / stage_total},
                       {"noise", (t1.noise - times0.noise) / stage_total},
                       {"projection", (t1.projection - times0.projection) / stage_total}};
  json out = {
      {"dt", a.dt},
      {"stage_fractions", stages},
      {"sets", sets},
      {"max_sweeps", m.max_sweeps},
      {"velocity_tolerance", m.velocity_tolerance},
      {"position_sweeps", m.position_sweeps},
      {"transient", a.transient},
      {"seconds", a.seconds},
      {"rods", m.rod_count},
      {"beads", m.bead_count},
      {"bead_vxy", mean(beads)},
      {"bead_vxy_error", block_error(beads)},
      {"rod_vxy", mean(rods)},
      {"rod_vxy_error", block_error(rods)},
      {"rod_along", mean(along)},
      {"rod_along_error", block_error(along)},
      {"rod_reversed_fraction", mean(reversed)}, // rods moving tail first, per sample
      {"rod_reversed_fraction_error", block_error(reversed)},
      {"polar_order", mean(polar)},
      {"polar_order_error", block_error(polar)},
      {"motion_order", mean(motion)},
      {"motion_order_error", block_error(motion)},
      {"unresolved_per_step", double(unresolved) / double(steps)},
      {"unresolved_per_contact", double(unresolved) / double(contacts)},
      {"contacts_per_step", double(contacts) / double(steps)},
      {"energy_clamps_per_step", double(clamps) / double(steps)},
      {"mean_sweeps_per_step", double(sim.state().work.solver_sweeps - sweeps0) / double(total)},
      {"max_sweeps_used", max_sweeps},
      {"max_overlap_over_diameter", overlap},
      {"cpu_per_sim_s", clock.cpu / simulated},
      {"wall_per_sim_s", clock.wall / simulated}};
  if (a.block > 0) {
    json block_along = json::array(), block_reversed = json::array(), block_polar = json::array(),
         block_motion = json::array();
    for (std::size_t b = 0; b < blocks; ++b) {
      block_along.push_back(along_sum[b] / samples[b]);
      block_reversed.push_back(reversed_sum[b] / samples[b]);
      block_polar.push_back(polar_sum[b] / samples[b]);
      block_motion.push_back(motion_sum[b] / samples[b]);
    }
    out["block"] = a.block;
    out["rod_along_blocks"] = block_along;
    out["rod_reversed_blocks"] = block_reversed;
    out["polar_order_blocks"] = block_polar;
    out["motion_order_blocks"] = block_motion;
  }
  return out;
}

// With --transient-set: the transient under the measurement's settings plus these (time.dt among
// them: the transient must then last a whole number of both steps), and the measurement's
// simulator started from its end state, its step count taken at the measurement's dt (the plate
// phase is step x dt). Without: the measurement's own simulator, from its random start.
Simulator transient_run(const Args& a, const json& scene, const std::vector<std::string>& sets,
                        const Model& m) {
  std::vector<std::string> transient_sets = sets;
  transient_sets.insert(transient_sets.end(), a.transient_sets.begin(), a.transient_sets.end());
  const Model mt = a.transient_sets.empty() ? m : make_model(scene, transient_sets, "flock");
  Simulator warm(mt);
  for (std::int64_t i = 0, n = steps_for(a.transient, mt.dt); i < n; ++i)
    warm.step();
  if (a.transient_sets.empty())
    return warm;
  State s = warm.state();
  s.step = std::llround(s.time / m.dt);
  if (std::abs(double(s.step) * m.dt - s.time) > 1e-9 * s.time)
    throw std::runtime_error("--transient must be a whole number of both time steps");
  s.time = double(s.step) * m.dt;
  s.diagnostics.reset();
  return Simulator(m, s);
}

// --independent: per seed, the whole run (start, transient, measurement) under the scene seed.
std::vector<json> run_flock_independent(const Args& a) {
  if (!a.variants.empty())
    throw std::runtime_error("flock --independent takes no --variant");
  const json scene = base_scene(a.dt);
  std::vector<json> out;
  const char* keys[] = {"bead_vxy",
                        "rod_vxy",
                        "rod_along",
                        "unresolved_per_step",
                        "energy_clamps_per_step",
                        "max_overlap_over_diameter",
                        "cpu_per_sim_s"};
  std::vector<std::vector<double>> values(std::size(keys));
  for (std::uint64_t seed = a.seed_first; seed <= a.seed_last; ++seed) {
    std::vector<std::string> sets = a.sets;
    sets.push_back("seed=" + std::to_string(seed));
    const Model m = make_model(scene, sets, "flock");
    Clock warm;
    warm.start();
    Simulator sim = transient_run(a, scene, sets, m);
    warm.stop();
    sim.reset_diagnostics();
    json line = measure_flock(a, sim, m, sets);
    line["independent"] = true;
    line["seed"] = seed;
    line["transient_cpu_s"] = warm.cpu;
    if (!a.transient_sets.empty())
      line["transient_sets"] = a.transient_sets;
    for (std::size_t k = 0; k < std::size(keys); ++k)
      values[k].push_back(line.at(keys[k]).get<double>());
    out.push_back(line);
    std::fprintf(stderr, "flock seed %llu done\n", (unsigned long long)seed);
  }
  if (out.size() > 1) {
    json summary = {{"dt", a.dt},          {"sets", a.sets},      {"independent", true},
                    {"summary", true},     {"seeds", out.size()}, {"transient", a.transient},
                    {"seconds", a.seconds}};
    for (std::size_t k = 0; k < std::size(keys); ++k)
      summary[std::string(keys[k])] = {
          {"mean", mean(values[k])}, {"se", standard_error(values[k])}, {"sd", sd(values[k])}};
    out.push_back(summary);
  }
  return out;
}

std::vector<json> run_flock(const Args& a) {
  if (a.independent)
    return run_flock_independent(a);
  // Common start: the default-solver state after the transient (same for every setting).
  const json scene = base_scene(a.dt);
  Model warm_model = make_model(scene, {}, "flock");
  Simulator warm(warm_model);
  for (std::int64_t i = 0, n = steps_for(a.transient, a.dt); i < n; ++i)
    warm.step();
  State start = warm.state();
  start.diagnostics.reset();
  std::vector<json> out;
  std::vector<std::vector<std::string>> variants;
  for (const std::string& v : a.variants) {
    variants.emplace_back(a.sets);
    std::size_t from = 0;
    while (from <= v.size()) {
      const std::size_t comma = std::min(v.find(',', from), v.size());
      if (comma > from)
        variants.back().push_back(v.substr(from, comma - from));
      from = comma + 1;
    }
  }
  if (variants.empty())
    variants.push_back(a.sets);
  for (const auto& sets : variants) {
    const Model m = make_model(scene, sets, "flock");
    Simulator sim(m, start);
    out.push_back(measure_flock(a, sim, m, sets));
    std::fprintf(stderr, "flock variant done\n");
  }
  return out;
}

// ------------------------------------------------------------------------------------- tau

// C(lag) and <dtheta^2>(lag) of one series at the given lags (in samples), over all origins.
void correlations(const std::vector<double>& theta, const std::vector<std::size_t>& lags,
                  std::vector<double>& c, std::vector<double>& msd) {
  c.assign(lags.size(), 0);
  msd.assign(lags.size(), 0);
  for (std::size_t k = 0; k < lags.size(); ++k) {
    double sc = 0, sm = 0;
    const std::size_t n = theta.size() - lags[k];
    for (std::size_t i = 0; i < n; ++i) {
      const double d = theta[i + lags[k]] - theta[i];
      sc += std::cos(d), sm += d * d;
    }
    c[k] = sc / double(n), msd[k] = sm / double(n);
  }
}

struct TauFit {
  double tau = NAN, tau_msd = NAN, window = 0;
};

// ln C = -t / tau through the origin (C(0) = 1 exactly), over the lags up to `max_lag` s or to
// just before C first falls below 0.3, whichever is shorter; tau_msd = 1 / D from
// <dtheta^2> = 2 D t through the origin over the same lags (for 2D rotational diffusion,
// C(t) = exp(-D t), so both estimate the same tau).
TauFit fit_tau(const std::vector<double>& c, const std::vector<double>& msd,
               const std::vector<double>& t, double max_lag) {
  std::size_t last = 1;
  for (std::size_t k = 1; k < c.size() && t[k] <= max_lag * (1 + 1e-9) && c[k] >= 0.3; ++k)
    last = k;
  double stl = 0, stt = 0, stm = 0;
  for (std::size_t k = 1; k <= last; ++k) {
    stl += t[k] * std::log(std::max(c[k], 1e-300));
    stt += t[k] * t[k];
    stm += t[k] * msd[k];
  }
  TauFit f;
  f.tau = -stt / stl;
  f.tau_msd = 2 * stt / stm;
  f.window = t[last];
  return f;
}

json run_tau(const Args& a) {
  std::vector<std::vector<double>> series;
  std::vector<double> speeds, kicks;
  double cpu = 0, wall = 0, simulated = 0;
  for (std::uint64_t seed = a.seed_first; seed <= a.seed_last; ++seed) {
    series.emplace_back();
    const RodResult r = run_one_rod(a, seed, &series.back());
    speeds.push_back(r.speed);
    kicks.push_back(r.kicks_per_s);
    cpu += r.cpu, wall += r.wall, simulated += r.simulated;
  }
  const std::size_t n = series.size();
  const double fit_lag = a.max_lag > 0 ? a.max_lag : a.seconds / 4;
  // 200 lags up to half the run (C(t) for the plot; the fit uses those up to fit_lag).
  const std::size_t half = series.front().size() / 2, stride = std::max<std::size_t>(1, half / 200);
  std::vector<std::size_t> lags;
  std::vector<double> t;
  for (std::size_t k = 0; k <= half; k += stride)
    lags.push_back(k), t.push_back(double(k) * a.sample);
  std::vector<std::vector<double>> c(n), msd(n);
  for (std::size_t i = 0; i < n; ++i)
    correlations(series[i], lags, c[i], msd[i]);
  auto pooled = [&](std::size_t skip, std::vector<double>* curve) {
    std::vector<double> cc(lags.size(), 0), mm(lags.size(), 0);
    const double w = 1.0 / double(skip < n ? n - 1 : n);
    for (std::size_t i = 0; i < n; ++i) {
      if (i == skip)
        continue;
      for (std::size_t k = 0; k < lags.size(); ++k)
        cc[k] += w * c[i][k], mm[k] += w * msd[i][k];
    }
    if (curve)
      *curve = cc;
    return fit_tau(cc, mm, t, fit_lag);
  };
  std::vector<double> cc;
  const TauFit all = pooled(n, &cc);
  std::vector<double> jt, jm; // jackknife over starts
  for (std::size_t i = 0; i < n; ++i) {
    const TauFit f = pooled(i, nullptr);
    jt.push_back(f.tau), jm.push_back(f.tau_msd);
  }
  auto jack = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v)
      s += (x - m) * (x - m);
    return std::sqrt(s * double(n - 1) / double(n));
  };
  json per_seed = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const TauFit f = fit_tau(c[i], msd[i], t, fit_lag);
    per_seed.push_back({{"seed", a.seed_first + i},
                        {"speed", speeds[i]},
                        {"tau", f.tau},
                        {"tau_msd", f.tau_msd},
                        {"kicks_per_s", kicks[i]}});
  }
  json curve = json::array();
  for (std::size_t k = 0; k < lags.size(); ++k)
    curve.push_back({t[k], cc[k]});
  std::size_t end = 0;
  while (end + 1 < t.size() && t[end] < all.window)
    ++end;
  return {{"eps", a.eps},
          {"dt", a.dt},
          {"sets", a.sets},
          {"starts", n},
          {"seconds", a.seconds},
          {"transient", a.transient},
          {"sample", a.sample},
          {"tau", all.tau},
          {"tau_error", jack(jt)},
          {"tau_msd", all.tau_msd},
          {"tau_msd_error", jack(jm)},
          {"fit_window", all.window},
          {"C_at_window_end", cc[end]},
          {"mean_speed", mean(speeds)},
          {"speed_error", standard_error(speeds)},
          {"kicks_per_s", mean(kicks)},
          {"per_seed", per_seed},
          {"curve", curve},
          {"cpu_per_sim_s", cpu / simulated},
          {"wall_per_sim_s", wall / simulated}};
}

} // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    std::vector<json> out;
    if (a.command == "impacts")
      out = {run_impacts(a)};
    else if (a.command == "rod")
      out = {run_rods(a)};
    else if (a.command == "bed")
      out = {run_bed(a)};
    else if (a.command == "flock")
      out = run_flock(a);
    else if (a.command == "kick")
      out = {run_kick(a)};
    else if (a.command == "tau")
      out = {run_tau(a)};
    else
      throw std::runtime_error("unknown command " + a.command);
    for (json& line : out) {
      line["command"] = a.command;
      std::puts(line.dump().c_str());
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "accuracy_study: %s\n", e.what());
    return 1;
  }
}
