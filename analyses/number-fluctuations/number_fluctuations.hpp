#pragma once
// rb-number-fluctuations: giant number fluctuations (paper section 3.1.5, Fig. 8a). N is the
// number of particles in a square sub-box of side s centred in the periodic box; over independent
// frames (realisations) <N> and Delta N = sqrt(<N^2> - <N>^2) are measured for a geometric series
// of sides, and Delta N = A <N>^a is fitted on log-log axes. Equilibrium (Poisson) gives
// a = 1/2; ordered active states give a > 1/2 (paper: a ~ 0.6; Toner 2019: 0.8 in 2D).
//
// With a fixed total N_tot the counts are binomial, Delta N^2 = N_tot f (1 - f) for a sub-box of
// area fraction f, so sub-boxes much larger than a quarter of the box are suppressed; the default
// largest side L/2 (f = 1/4) keeps the suppression of the variance under 25%.
// Error of Delta N from M frames: Delta N / sqrt(2 (M - 1)) (Gaussian counts, independent frames),
// used as the fit's sigma; frames must be spaced beyond the density correlation time.
#include <span>
#include <string>
#include <vector>

#include "geometry.hpp"

namespace rodbead::analyses::number_fluctuations {

extern const char* const kHelp;
std::string build_info();

// count sides geometrically spaced from min_side to max_side (count >= 2), mm.
std::vector<double> subbox_sides(double min_side, double max_side, std::size_t count);

// Number of particles in each centred sub-box (x, y wrapped into [0, L); sides ascending).
std::vector<double> count_in_subboxes(std::span<const reader::Vec3> positions, double box_length,
                                      std::span<const double> sides);

// Accumulates counts over frames and turns them into <N>, Delta N and its error.
class Fluctuations {
public:
  explicit Fluctuations(std::size_t sizes) : sum_(sizes, 0.0), sum_sq_(sizes, 0.0) {}
  void add(const std::vector<double>& counts);
  std::size_t frames() const { return frames_; }
  std::vector<double> mean() const;
  std::vector<double> delta() const;       // sample standard deviation (M - 1)
  std::vector<double> delta_error() const; // Delta N / sqrt(2 (M - 1))

private:
  std::vector<double> sum_, sum_sq_;
  std::size_t frames_ = 0;
};

// The command: rb-number-fluctuations --in TRAJ.h5 [--in ...] --out RESULT.h5 [options].
void run_command(int argc, const char* const* argv);

} // namespace rodbead::analyses::number_fluctuations
