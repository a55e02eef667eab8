#pragma once
// rb-orientation-autocorr: the single-rod orientation autocorrelation (paper Fig. 1c-d)
//   C(t) = < n_i(t0 + t) . n_i(t0) >,
// the mean over rods i and time origins t0 of the dot product of a rod's in-plane heading with
// itself a lag t later, fitted by A exp(-t/tau). For in-plane rotational diffusion with constant
// D_r the heading angle's increment over t is Gaussian with variance 2 D_r t, so
// C(t) = <cos dtheta> = exp(-D_r t): tau = 1/D_r. The paper finds tau ~ eps^-2 in the noise
// amplitude eps; over several runs tau(eps) is fitted by a power law.
//
// Errors: the frames are cut into B contiguous blocks; C and tau are computed per block and the
// error of tau is the spread of the block values over sqrt(B) (origins never straddle blocks).
// Memory: all headings of the analysed frames are held, 16 bytes per rod-frame.
#include <span>
#include <string>
#include <vector>

#include "geometry.hpp"

namespace rodbead::analyses::orientation_autocorr {

extern const char* const kHelp;
std::string build_info();

using Headings = std::vector<std::vector<reader::Vec2>>; // [frame][rod]

// C(k dt) for k = 0..max_lag, over frames [begin, end) of `headings`: origins t0 with t0 + k < end.
// Throws std::invalid_argument when end - begin <= max_lag.
std::vector<double> autocorrelation(const Headings& headings, std::size_t begin, std::size_t end,
                                    std::size_t max_lag);

struct Relaxation {
  std::vector<double> lag, correlation;         // s, 1 (the mean over blocks)
  double tau = 0, tau_error = 0, amplitude = 0; // fit of A exp(-t/tau) to the mean C
  std::vector<double> block_tau;
  double reduced_chi2 = 0; // of the fit to the mean C, unweighted
};

// C(t) over B blocks of frames and its exponential fit on lags <= fit_lag frames.
Relaxation relaxation(const Headings& headings, double dt, std::size_t max_lag, std::size_t fit_lag,
                      std::size_t blocks);

// The command: rb-orientation-autocorr --in TRAJ.h5 [--in ...] --out RESULT.h5 [options].
void run_command(int argc, const char* const* argv);

} // namespace rodbead::analyses::orientation_autocorr
