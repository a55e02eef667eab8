#pragma once
// rb-order: the rods' polar order parameter (paper section 3.1.2), P(t) = |<n_i(t)>| with n_i the
// unit in-plane heading of rod i and <> the mean over the rods of one frame; its steady-state mean
// over the frames after a stated transient, with the error from block averaging (the frames of a
// run are correlated, so the naive s/sqrt(T) would be too small); and P versus Phi_b over a set of
// runs (Fig. 3a-b). For N independent uniformly random headings E[P^2] = 1/N exactly (|sum n_i|^2
// has mean N), which is the disordered baseline P ~ N^-1/2.
#include <span>
#include <string>
#include <vector>

#include "stats.hpp"
#include "trajectory.hpp"

namespace rodbead::analyses::order {

extern const char* const kHelp;
std::string build_info();

struct PolarVector {
  double x = 0, y = 0; // <n_i>
  double magnitude() const;
};

// <n_i> over one frame's rod axes (in-plane headings, see reader/geometry.hpp).
PolarVector mean_heading(std::span<const reader::Vec3> orientations);

struct OrderSeries {
  std::vector<double> time; // s
  std::vector<PolarVector> polar;
};

// P(t) for every frame of a trajectory, read one frame at a time.
OrderSeries order_series(const reader::Trajectory& trajectory);

struct SteadyState {
  double transient = 0; // s discarded from the start of the run
  std::size_t first_frame = 0;
  stats::BlockAverage order; // mean of P over frames >= first_frame
};

// Throws std::invalid_argument when fewer frames than blocks remain after the transient.
SteadyState steady_state(const OrderSeries& series, double transient, std::size_t blocks);

// The command: rb-order --in TRAJ.h5 [--in ...] --out RESULT.h5 [--transient S] [--blocks B].
void run_command(int argc, const char* const* argv);

} // namespace rodbead::analyses::order
