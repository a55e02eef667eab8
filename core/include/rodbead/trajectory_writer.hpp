#pragma once
// Writes a run as an H5MD 1.1 trajectory (docs/h5md.md): one frame at a time, chunked and
// compressed, no modification times. Reopening for a resumed run truncates every series to the
// checkpoint's frame count, so a resumed file is bitwise the file of an uninterrupted run.
#include <memory>
#include <string>

#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

class TrajectoryWriter {
public:
  // Creates (truncates) `path` and writes the static parts: ids, species, masses, parameters.
  TrajectoryWriter(const std::string& path, const Model& model);
  // Reopens `path`, keeping its first `frames` frames.
  TrajectoryWriter(const std::string& path, const Model& model, std::int64_t frames);
  ~TrajectoryWriter();

  // Appends the state as a frame, with the diagnostics accumulated since the last frame.
  void append(const State& state);
  std::int64_t frames() const;
  void flush();

  struct Impl; // the open file and its series (trajectory_writer.cpp)

private:
  std::unique_ptr<Impl> impl_;
};

// In-plane polar order P = |<n_i>| with n_i the unit in-plane projection of rod i's axis.
double polar_order(const RodState& rods, double* mean_x = nullptr, double* mean_y = nullptr);

} // namespace rodbead
