#pragma once
// A whole run: step, write a frame every output interval, checkpoint, show progress.
// While running, frames go to OUT.h5.partial and the state to OUT.h5.ckpt (replaced atomically);
// OUT.h5 appears only when the run is complete, so a killed run never leaves a file that looks
// finished. A run resumed from its checkpoint writes bitwise the same datasets as one that was
// never interrupted.
#include <cstdint>
#include <string>

#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

struct RunOptions {
  std::string output;                 // OUT.h5
  bool resume = false;                // continue from OUT.h5.partial + OUT.h5.ckpt
  std::int64_t checkpoint_every = 10; // frames between checkpoints
  std::int64_t stop_after = -1;       // stop (resumably) after this many frames; -1: run to the end
  bool progress = false;              // live progress line on stderr
};

struct RunSummary {
  std::int64_t frames = 0, steps = 0;
  double wall_seconds = 0;
  bool complete = false;
};

RunSummary run_simulation(const Model& model, const RunOptions& options);

// Checkpoints: the full state at a frame boundary, plus the frame count already written.
void write_checkpoint(const std::string& path, const Model& model, const State& state,
                      std::int64_t frames);
State read_checkpoint(const std::string& path, const Model& model, std::int64_t& frames);

} // namespace rodbead
