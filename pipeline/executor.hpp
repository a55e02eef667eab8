#pragma once
// Executes the stages of a plan that must run, -j N at a time (a stage asking for several cores
// holds that many of the N slots), each after the stages it reads. A stage runs under an flock on
// its key's lock file, so a second runner on the same results/ waits for it and then takes the
// stored output as a cache hit instead of computing it again. The output goes to results/tmp/,
// is checked to be a readable HDF5 file, hashed, renamed into the store and only then indexed.
#include <atomic>
#include <cstdint>
#include <functional>

#include "index.hpp"
#include "plan.hpp"

namespace rodbead::pipeline {

struct Progress {
  std::atomic<int> done{0};   // executed and stored
  std::atomic<int> cached{0}; // output already stored
  std::atomic<int> running{0};
  std::atomic<int> failed{0};
  std::atomic<int> skipped{0}; // not run because an input failed
  int total = 0;
};

struct ExecutorOptions {
  int jobs = 1;
  std::function<void(const Progress&)> on_progress;   // called on every change
  std::function<void(const std::string&)> on_failure; // one report per failed stage
};

// Appends the planned and cache_hit events, runs what must run, and returns true when no stage
// failed.
bool execute_plan(const Plan& plan, Index& index, std::int64_t run_id,
                  const ExecutorOptions& options, Progress& progress);

// The command line a stage runs with, writing its output to output_path.
std::vector<std::string> stage_command(const Plan& plan, const PlannedStage& stage, Index& index,
                                       const std::string& output_path);

} // namespace rodbead::pipeline
