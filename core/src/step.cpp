// The step, as a named list of stages (Box2D's solver stages):
//   1. free flight      rods: ballistic motion and torque-free rotation over dt (beads fly in
//                       closed form from their anchors, spheres.hpp: no per-bead work)
//   2. plates           base and lid move to t + dt
//   3. spheres          the tests' views of the rod poses and bead anchors (a sphere's centre
//                       is computed when a test needs it, spheres.hpp)
//   4. neighbours       when the drift bound passes half the skin, the spheres' moves are
//                       measured and the Verlet list rebuilt if they pass 0.8 of it
//   5. narrow phase     the pairs and walls whose schedules say they could touch are tested
//   6. solve            impulses: compression, restitution, energy guard (contact_solver.cpp);
//                       the lone plate contacts (contacts.hpp) solved and moved first, one
//                       bead at a time; with solver.late_impacts = "time_of_impact" the steps
//                       of rods touching only the plates are redone first, each with its own
//                       solves, noise and projections (rod_impacts.hpp); with
//                       solver.rod_plate_contact = "soft" they are redone in sub-steps of a
//                       spring-dashpot contact instead (soft_plate_contacts.hpp)
//   7. noise            rotational kicks at rod-plate impacts (plate_noise.cpp)
//   8. projection       residual overlap removed without touching velocities
//   9. reschedule       the schedules of the bodies that took part in a contact take the change
// A stage that the scene does not need costs nothing: no beads, no bead loops; no lid, no lid
// pass; eps = 0, no random numbers; no lateral wall, no wall pass.
#include <chrono>
#include <cmath>
#include <sstream>

#include "bodies.hpp"
#include "contact_solver.hpp"
#include "contacts.hpp"
#include "free_flight.hpp"
#include "neighbour_list.hpp"
#include "plate_noise.hpp"
#include "rod_impacts.hpp"
#include "rodbead/simulator.hpp"
#include "soft_plate_contacts.hpp"
#include "spheres.hpp"

namespace rodbead {

struct Workspace {
  Spheres spheres;
  NeighbourList neighbours;
  std::vector<Contact> contacts;
  std::vector<Contact> lone_plate;     // beads touching one plate and nothing else (contacts.hpp)
  std::vector<RestingContact> resting; // the riders' (neighbour_list.hpp)
  ContactOrder contact_order;
  ContactScratch contact_scratch;
  SolverWorkspace solver;
  RodFlights rod_flights;
  ProjectionWorkspace projection;
  NoiseScratch noise;
  RodImpactScratch rod_impacts;
  SoftPlateScratch soft_plates;
  // The bodies of this step's contacts, once each, with their poses before the projection (and
  // a bead's velocity before the solve).
  struct TouchedBody {
    int body;
    Vec3 position, axis, velocity;
  };
  std::vector<TouchedBody> touched;
  std::vector<char> is_touched; // per global body id
};

namespace {

// Adds a stage's seconds, times `weight`, to its sum in StageTimes: kSampleEvery in a sampled
// step, 1 for a stage timed at every step, 0 (the clock not read) otherwise.
class StageTimer {
public:
  StageTimer(double& sink, double weight) : sink_(sink), weight_(weight) {
    if (weight_ > 0)
      start_ = std::chrono::steady_clock::now();
  }
  ~StageTimer() {
    if (weight_ > 0)
      sink_ += weight_ *
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

private:
  double& sink_;
  double weight_;
  std::chrono::steady_clock::time_point start_;
};

void init_workspace(const Model& m, const State& s, Workspace& ws) {
  init_spheres(m, ws.spheres, s.step);
  init_neighbour_list(m, ws.neighbours);
  ws.is_touched.assign(m.rod_count + m.bead_count, 0);
}

// Stage 1: free flight of the rods (beads are ballistic, spheres.hpp).
void fly(const Model& m, State& s, Workspace& ws) {
  if (m.rod_count) {
    free_flight_rods(m, s.rods, m.dt, ws.rod_flights, ws.spheres.rod_spin);
    s.work.rod_flights += m.rod_count;
  }
}

// Stage 5: the narrow phase, with its work counted.
void detect(const Model& m, State& s, Workspace& ws, double base_z, double lid_z) {
  ContactCounts counts;
  find_contacts(m, ws.spheres, ws.neighbours, base_z, lid_z, s.step, ws.contacts, ws.lone_plate,
                ws.resting, ws.contact_order, ws.contact_scratch, counts);
  s.work.pair_checks += counts.pair_checks;
  s.work.plate_checks += counts.plate_checks;
  s.work.lid_checks += counts.lid_checks;
  s.work.boundary_checks += counts.boundary_checks;
  s.work.schedule_misses += counts.schedule_misses;
}

// Adds a body to ws.touched, once, with its pose before any impulse or projection; a bead is
// brought forward to now.
void touch(const Model& m, State& s, Workspace& ws, int body) {
  if (body < 0 || ws.is_touched[body])
    return;
  ws.is_touched[body] = 1;
  const bool rod = std::size_t(body) < m.rod_count;
  if (!rod) {
    bring_bead_forward(ws.spheres, s, std::size_t(body) - m.rod_count);
  }
  ws.touched.push_back({body, body_position(m, s, body),
                        rod ? s.rods.axis[body] : Vec3(Vec3::Zero()), body_velocity(m, s, body)});
}

// The bodies of this step's general contacts, and with soft rod-plate contact the rods whose
// contact goes on from the last step, added to ws.touched.
void collect_touched(const Model& m, State& s, Workspace& ws) {
  for (const Contact& c : ws.contacts) {
    touch(m, s, ws, c.body_a);
    touch(m, s, ws, c.body_b);
  }
  if (m.rod_plate_contact == RodPlateContact::soft)
    for (const int r : ws.soft_plates.going_on)
      touch(m, s, ws, r);
}

// Stage 9: the touched bodies' velocities and poses changed: their pairs' last tests are carried
// forward with the change (neighbour_list.hpp), their wall tests are due at the next step, the
// drift bound takes the projection's horizontal moves, and a touched rod's next flight starts
// from its new angular momentum.
void reschedule(const Model& m, State& s, Workspace& ws) {
  double moved = 0;
  const double reach = ws.spheres.rod_reach;
  for (const Workspace::TouchedBody& t : ws.touched) {
    const bool rod = std::size_t(t.body) < m.rod_count;
    const Vec3 d = body_position(m, s, t.body) - t.position;
    const double turn = rod ? (s.rods.axis[t.body] - t.axis).norm() * reach : 0.0;
    moved = std::max(moved, planar_length(d.x(), d.y()) + turn);
    // A bead's speed change (a rod's budget takes its own from the rod's state).
    const double speed_change = rod ? 0.0 : (body_velocity(m, s, t.body) - t.velocity).norm();
    const bool carried =
        touch_body(s, ws.spheres, ws.neighbours, t.body, speed_change, d.norm() + turn, s.step);
    if (rod) {
      ws.rod_flights.forget(std::size_t(t.body));
      ++s.work.rod_touches;
      s.work.rod_pair_carries += carried;
    }
    ws.is_touched[t.body] = 0;
  }
  ws.neighbours.drift += moved * kBoundMargin;
}

// Stages 6, 8 and 9 for the lone plate contacts, one bead at a time. Where the model allows
// riders (neighbour_list.hpp), a contact without a restitution phase is solved by the resting
// kernel, as the riders' contacts are, and its bead starts to ride: its pairs are carried
// forward with the rider allowance; while it rides, nothing more. (The kernel is chosen from the
// state alone, so a run resumed with no riders continues bitwise.) Any other contact has the
// closed-form impulse and single move of an isolated contact, and its bead joins ws.touched (no
// other contact touches it), with its pose before.
void resolve_lone_plate_contacts(const Model& m, State& s, Workspace& ws, double base_z,
                                 double lid_z, SolveReport& report, double& overlap) {
  const double wall_v = m.base_velocity(s.time);
  NeighbourList& list = ws.neighbours;
  solve_resting_contacts(m, s, ws.spheres, ws.resting, wall_v);
  for (Contact& c : ws.lone_plate) {
    const std::size_t bead = std::size_t(c.body_a) - m.rod_count;
    bring_bead_forward(ws.spheres, s, bead);
    const Vec3 position = s.beads.position[bead], velocity = s.beads.velocity[bead];
    const double side = c.kind == ContactKind::base ? 1 : -1;
    const double approach = plate_approach(side, wall_v, velocity.z());
    if (restitutes(m, c.material, approach) || !list.riders_allowed) {
      solve_isolated_contact(m, s, c, {s.time, wall_v}, report);
      overlap = std::max(overlap, project_isolated_contact(m, s, c, base_z, lid_z));
      ws.touched.push_back({c.body_a, position, Vec3::Zero(), velocity});
      continue;
    }
    solve_resting_contact(m, s, bead, side, c.gap, wall_v);
    const double jump = (s.beads.position[bead] - position).norm();
    touch_body(s, ws.spheres, list, c.body_a,
               (s.beads.velocity[bead] - velocity).norm() + list.rider_allowance_speed, jump,
               s.step);
    start_riding(s, ws.spheres, list, c.body_a, std::int8_t(side));
  }
  if (!ws.lone_plate.empty() || !ws.resting.empty())
    report.sweeps = std::max(report.sweeps, 1);
}

// Stages 6-9: impulses, noise, overlap projection, rescheduling, and their diagnostics.
void resolve(const Model& m, State& s, Workspace& ws, double base_z, double lid_z,
             StageTimes& times, double timed) {
  SolveReport report;
  double overlap = 0;
  ws.touched.clear();
  {
    StageTimer t(times.solve, timed);
    resolve_lone_plate_contacts(m, s, ws, base_z, lid_z, report, overlap);
  }
  collect_touched(m, s, ws);
  {
    StageTimer t(times.solve, timed);
    if (m.rod_plate_contact == RodPlateContact::soft && m.rod_count)
      overlap = std::max(overlap, solve_soft_plate_contacts(m, s, ws.contacts, ws.contact_order,
                                                            ws.contact_scratch, ws.soft_plates));
    if (m.late_impacts == LateImpacts::time_of_impact && m.rod_count)
      solve_rod_impacts_in_time(m, s, ws.contacts, ws.contact_order, ws.contact_scratch, ws.solver,
                                ws.noise, ws.projection, ws.rod_impacts, report);
    const SolveReport general = solve_contacts(m, s, ws.contacts, ws.contact_order,
                                               {s.time, m.base_velocity(s.time)}, ws.solver);
    overlap = std::max(overlap, report.overlap);
    report.sweeps = std::max(report.sweeps, general.sweeps);
    report.unresolved += general.unresolved;
    report.energy_clamps += general.energy_clamps;
    s.work.coulomb_fallbacks += general.coulomb_fallbacks;
  }
  {
    StageTimer t(times.noise, timed);
    s.work.noise_draws += apply_plate_noise(m, s, ws.contacts, ws.solver.approach_speed, ws.noise);
  }
  {
    StageTimer t(times.projection, timed);
    overlap = std::max(overlap, project_overlaps(m, s, ws.contacts, ws.contact_order, base_z, lid_z,
                                                 m.position_sweeps, ws.projection));
  }
  if (m.rod_plate_contact == RodPlateContact::soft && m.rod_count)
    finish_soft_plate_contacts(m, s, ws.soft_plates);
  Diagnostics& d = s.diagnostics;
  d.max_overlap_over_diameter = std::max(d.max_overlap_over_diameter, overlap);
  d.unresolved_contacts += report.unresolved;
  d.max_solver_sweeps = std::max(d.max_solver_sweeps, report.sweeps);
  d.contact_steps += ws.contacts.size() + ws.lone_plate.size() + ws.resting.size();
  d.energy_clamps += report.energy_clamps;
  s.work.solver_sweeps += std::uint64_t(report.sweeps);
  StageTimer t(times.neighbours, timed);
  reschedule(m, s, ws);
}

} // namespace

Simulator::Simulator(Model model) : Simulator(model, make_initial_state(model)) {}

Simulator::Simulator(Model model, State state)
    : model_(std::move(model)), state_(std::move(state)), ws_(std::make_unique<Workspace>()) {
  init_workspace(model_, state_, *ws_);
  synchronised_step_ = state_.step;
}

Simulator::~Simulator() = default;

State& Simulator::mutable_state() {
  synchronise();
  ws_->neighbours.stale = true;
  ws_->soft_plates.stale = true;
  view_step_ = -1;
  return state_;
}

void Simulator::synchronise() {
  ws_->rod_flights.forget_all(); // as a run restarted here would
  if (state_.beads.size() == 0 || synchronised_step_ == state_.step)
    return;
  update_spheres(model_, state_, ws_->spheres);
  bring_beads_forward(ws_->spheres, state_);
  synchronised_step_ = state_.step;
}

// The State with every bead brought to the current step: state_ itself after synchronise(),
// otherwise a copy (made once per step), so that looking at a run does not change its rounding.
const State& Simulator::state() const {
  if (state_.beads.size() == 0 || synchronised_step_ == state_.step)
    return state_;
  if (view_step_ != state_.step) {
    view_ = state_;
    for (std::size_t b = 0; b < view_.beads.size(); ++b) {
      const Centre c = ws_->spheres.centre(ws_->spheres.rod_spheres + b);
      view_.beads.position[b] = Vec3(c[0], c[1], c[2]);
      view_.beads.velocity[b] = ws_->spheres.body_velocity(ws_->spheres.rod_spheres + b);
    }
    view_step_ = state_.step;
  }
  return view_;
}

void Simulator::reset_diagnostics() {
  state_.diagnostics.reset();
  view_step_ = -1;
}
Simulator::Simulator(Simulator&&) noexcept = default;

void Simulator::step() {
  const Model& m = model_;
  State& s = state_;
  Workspace& ws = *ws_;
  const double timed = s.step % StageTimes::kSampleEvery ? 0.0 : double(StageTimes::kSampleEvery);
  // Soft rod-plate contact: which rods start the step overlapping a plate (from the state when
  // it is new; otherwise kept from the last step's solve).
  const bool soft = m.rod_plate_contact == RodPlateContact::soft && m.rod_count;
  const bool soft_going_on = soft && !rods_overlapping_plates(m, s, ws.soft_plates).empty();
  {
    StageTimer t(times_.free_flight, timed);
    fly(m, s, ws);
  }
  s.step += 1;
  s.time = double(s.step) * m.dt; // no accumulated round-off in the plate phase
  const double base_z = m.base_height(s.time), lid_z = base_z + m.gap;
  {
    StageTimer t(times_.spheres, timed);
    update_spheres(m, s, ws.spheres);
  }
  {
    StageTimer t(times_.neighbours, 1.0); // rebuilds are rare: timed at every step
    const ListRefresh refresh = refresh_neighbour_list(m, s, ws.spheres, ws.neighbours, s.step);
    s.work.neighbour_rebuilds += refresh == ListRefresh::rebuilt;
    s.work.drift_measurements += refresh == ListRefresh::measured;
  }
  {
    StageTimer t(times_.narrow_phase, timed);
    detect(m, s, ws, base_z, lid_z);
  }
  if (!ws.contacts.empty() || !ws.lone_plate.empty() || !ws.resting.empty() || soft_going_on)
    resolve(m, s, ws, base_z, lid_z, times_, timed);
  ++s.diagnostics.steps;
}

namespace {

template <class V> bool finite(const V& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

[[noreturn]] void stop(const State& s, const std::string& what) {
  std::ostringstream out;
  out << "at t = " << s.time << " s (step " << s.step << "): " << what;
  throw NumericalError(out.str());
}

} // namespace

void Simulator::check_health() const {
  const Model& m = model_;
  const State& s = state();
  const double base_z = m.base_height(s.time), lid_z = base_z + m.gap;
  const double smallest = m.rod_count ? m.rod.radius.back() : m.bead_radius;
  const double speed_limit = 0.1 * smallest / m.dt; // a tenth of the smallest radius per step
  auto check_body = [&](const char* kind, std::size_t i, const Vec3& x, const Vec3& v, double r) {
    if (!finite(x) || !finite(v))
      stop(s, std::string("non-finite position or velocity of ") + kind + " " + std::to_string(i));
    if (v.norm() > speed_limit)
      stop(s, std::string(kind) + " " + std::to_string(i) + " moves at " +
                  std::to_string(v.norm()) +
                  " mm/s, over a tenth of the smallest radius per "
                  "step: the time step is too large, reduce /time/dt");
    if (x.z() < base_z - r || (m.lid && x.z() > lid_z + r))
      stop(s, std::string(kind) + " " + std::to_string(i) + " left the gap between the plates");
  };
  for (std::size_t r = 0; r < s.rods.size(); ++r)
    check_body("rod", r, s.rods.position[r], s.rods.velocity[r], m.rod.radius.front());
  for (std::size_t b = 0; b < s.beads.size(); ++b)
    check_body("bead", b, s.beads.position[b], s.beads.velocity[b], m.bead_radius);
}

} // namespace rodbead
