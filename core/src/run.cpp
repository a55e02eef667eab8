// The run loop; see run.hpp.
#include "rodbead/run.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "rodbead/simulator.hpp"
#include "rodbead/trajectory_writer.hpp"

namespace rodbead {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// One line on the terminal, rewritten in place at most twice a second.
class Progress {
public:
  Progress(bool enabled, const Model& m) : enabled_(enabled), model_(m), start_(Clock::now()) {}
  void update(const State& s, std::int64_t first_step) {
    if (!enabled_ || seconds_since(last_) < 0.5)
      return;
    last_ = Clock::now();
    const double wall = seconds_since(start_);
    const double rate = (s.step - first_step) / std::max(wall, 1e-9);
    const double left = (model_.duration - s.time) / model_.dt / std::max(rate, 1e-9);
    std::fprintf(stderr,
                 "\r  t = %.4f / %.4f s   %.3g steps/s   %.3g wall s per sim s   ETA %.0f s   ",
                 s.time, model_.duration, rate, 1 / (rate * model_.dt), left);
  }
  ~Progress() {
    if (enabled_)
      std::fputc('\n', stderr);
  }

private:
  bool enabled_;
  const Model& model_;
  Clock::time_point start_, last_{};
};

} // namespace

RunSummary run_simulation(const Model& m, const RunOptions& options) {
  const std::string partial = options.output + ".partial", checkpoint = options.output + ".ckpt";
  std::int64_t frames = 0;
  State initial = options.resume ? read_checkpoint(checkpoint, m, frames) : make_initial_state(m);
  Simulator sim(m, std::move(initial));
  std::unique_ptr<TrajectoryWriter> writer =
      options.resume ? std::make_unique<TrajectoryWriter>(partial, m, frames)
                     : std::make_unique<TrajectoryWriter>(partial, m);
  const auto start = Clock::now();
  const std::int64_t first_step = sim.state().step;
  if (!options.resume) { // frame 0: the initial condition
    writer->append(sim.state());
    sim.reset_diagnostics();
    frames = 1;
  }
  RunSummary summary;
  Progress progress(options.progress, m);
  const std::int64_t total = m.total_frames + 1;
  while (frames < total) {
    for (std::int64_t k = 0; k < m.steps_per_frame; ++k)
      sim.step();
    sim.synchronise();
    sim.check_health();
    writer->append(sim.state());
    sim.reset_diagnostics();
    ++frames;
    progress.update(sim.state(), first_step);
    const bool stopping = options.stop_after >= 0 && frames >= options.stop_after;
    if (frames % options.checkpoint_every == 0 || stopping) {
      writer->flush();
      write_checkpoint(checkpoint, m, sim.state(), frames);
    }
    if (stopping && frames < total)
      break;
  }
  summary.frames = frames;
  summary.steps = sim.state().step;
  summary.wall_seconds = seconds_since(start);
  summary.complete = frames == total;
  writer.reset(); // closes the file
  if (summary.complete) {
    std::filesystem::rename(partial, options.output);
    std::filesystem::remove(checkpoint);
  }
  return summary;
}

} // namespace rodbead
