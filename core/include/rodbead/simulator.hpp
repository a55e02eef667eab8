#pragma once
// The engine's entry point: a constant Model, a mutable State, and the step that advances the
// state by one time step (MuJoCo's mj_step(const mjModel*, mjData*)). The step is written in
// step.cpp as a named list of stages, each timed.
#include <memory>
#include <stdexcept>

#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

// The run cannot go on physically (NaN, a time step too large, particles leaving the gap):
// the message says what happened, where, and what to change.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Seconds spent in each stage of the step since construction, estimated: a stage is timed in one
// step of kSampleEvery and counted kSampleEvery times (the clock costs about 30 ns a reading, a
// few per cent of a bead bed's step if read around every stage of every step), except the
// neighbour list's refresh, timed at every step since its rebuilds are rare and costly.
struct StageTimes {
  // Odd, so that the sampled steps fall evenly on the timing wheels' coarse slots (multiples of
  // 8 steps, where the long waits are filed).
  static constexpr std::int64_t kSampleEvery = 15;
  double free_flight = 0, spheres = 0, neighbours = 0, narrow_phase = 0, solve = 0, noise = 0,
         projection = 0;
  double total() const {
    return free_flight + spheres + neighbours + narrow_phase + solve + noise + projection;
  }
};

struct Workspace; // scratch arrays of the step (step.cpp), sized once

// The initial state the model's `initial` and `seed` ask for (initial_conditions.cpp). Throws
// std::runtime_error when the particles cannot be placed without overlap.
State make_initial_state(const Model& model);

class Simulator {
public:
  explicit Simulator(Model model);     // from the model's initial condition
  Simulator(Model model, State state); // from a given state (restart, tests)
  ~Simulator();
  Simulator(Simulator&&) noexcept;

  const Model& model() const { return model_; }
  // The state at the current step. Beads fly in closed form between contacts (core/src/
  // spheres.hpp); this brings them to the current step in a copy when they are not there, so
  // looking at a run never changes it. The reference is valid until the next step.
  const State& state() const;
  // For changing the state from outside (tests, set-up): the broad phase's bounds no longer
  // hold, so the next step rebuilds the neighbour list and tests every pair and wall.
  State& mutable_state();
  // Brings every bead's stored position and velocity to the current step, and has every rod's
  // next flight start from its angular momentum as the State gives it. The run loop calls it at
  // every frame, so that a run resumed from a checkpoint (written at a frame) continues bitwise
  // as the uninterrupted run; it changes the rounding of what follows, not the physics.
  void synchronise();
  void reset_diagnostics();
  const StageTimes& times() const { return times_; }

  void step();
  // Checks the state for NaN, runaway speeds and particles outside the gap; throws NumericalError.
  void check_health() const;

private:
  Model model_;
  State state_;
  std::unique_ptr<Workspace> ws_;
  StageTimes times_;
  std::int64_t synchronised_step_ = 0; // every bead anchored at this step
  mutable State view_;                 // state() when beads are not synchronised
  mutable std::int64_t view_step_ = -1;
};

} // namespace rodbead
