// Band direction, speed and co-moving profiles; definitions in band_profile.hpp.
#include "band_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "spectral.hpp"

namespace rodbead::analyses::band {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTwoPi = 2 * std::numbers::pi;
double dot(const Vec2& a, const Vec2& b) {
  return a[0] * b[0] + a[1] * b[1];
}
} // namespace

std::array<Complex, 2> first_density_modes(std::span<const Vec3> positions, double box_length) {
  std::array<Complex, 2> f{0.0, 0.0};
  for (const Vec3& r : positions) {
    f[0] += std::polar(1.0, -kTwoPi * r[0] / box_length);
    f[1] += std::polar(1.0, -kTwoPi * r[1] / box_length);
  }
  return f;
}

Vec2 BandAxis::motion() const {
  return axis == 0 ? Vec2{double(sign), 0.0} : Vec2{0.0, double(sign)};
}
Vec2 BandAxis::transverse() const {
  const Vec2 e = motion();
  return {-e[1], e[0]};
}

BandAxis choose_axis(double power_x, double power_y, const Vec2& summed_heading) {
  BandAxis a;
  a.axis = power_y > power_x ? 1 : 0;
  a.sign = summed_heading[a.axis] < 0 ? -1 : 1;
  return a;
}

std::vector<double> band_positions(const std::vector<std::array<Complex, 2>>& modes,
                                   const BandAxis& axis, double box_length) {
  std::vector<double> phase;
  for (const auto& f : modes) {
    const Complex fu = axis.sign > 0 ? f[axis.axis] : std::conj(f[axis.axis]); // u = s r_a
    phase.push_back(-std::arg(fu));
  }
  std::vector<double> x = unwrap_phase(phase);
  for (double& v : x)
    v *= box_length / kTwoPi;
  return x;
}

ProfileAccumulator::ProfileAccumulator(double box_length, double cell, const BandAxis& axis)
    : grid_(box_length, cell), axis_(axis) {
  const auto M = static_cast<std::size_t>(grid_.per_side());
  sigma_sum_.assign(M, 0.0);
  rho_sum_.assign(M, 0.0);
  p_cells_.assign(M, 0.0);
  v_cells_.assign(M, 0.0);
  p_sum_.assign(M, Vec2{0, 0});
  v_sum_.assign(M, Vec2{0, 0});
}

std::vector<Vec3> ProfileAccumulator::to_band_frame(double band_position,
                                                    std::span<const Vec3> positions) const {
  const Vec2 e = axis_.motion(), t = axis_.transverse();
  const double L = grid_.box_length();
  std::vector<Vec3> out;
  out.reserve(positions.size());
  for (const Vec3& r : positions) {
    const Vec2 xy{r[0], r[1]};
    out.push_back({dot(xy, e) - band_position + 0.5 * L, dot(xy, t), r[2]});
  }
  return out;
}

std::vector<Vec2> ProfileAccumulator::rotate(std::span<const Vec2> vectors) const {
  const Vec2 e = axis_.motion(), t = axis_.transverse();
  std::vector<Vec2> out;
  out.reserve(vectors.size());
  for (const Vec2& v : vectors)
    out.push_back({dot(v, e), dot(v, t)});
  return out;
}

void ProfileAccumulator::add_column_means(const CoarseField& f, std::vector<Vec2>& sum,
                                          std::vector<double>& cells) const {
  const int M = grid_.per_side();
  for (std::size_t c = 0; c < f.count.size(); ++c) {
    if (f.count[c] == 0)
      continue;
    const std::size_t column = c % M;
    sum[column][0] += f.mean[c][0];
    sum[column][1] += f.mean[c][1];
    cells[column] += 1;
  }
}

void ProfileAccumulator::add(double band_position, std::span<const Vec3> rod_positions,
                             std::span<const Vec2> rod_headings,
                             std::span<const Vec3> rod_velocities,
                             std::span<const Vec3> bead_positions,
                             std::span<const Vec2> bead_velocities) {
  const auto rods = to_band_frame(band_position, rod_positions);
  const auto beads = to_band_frame(band_position, bead_positions);
  const CoarseField fr = coarse_grain(grid_, rods, rotate(rod_headings));
  const CoarseField fb = coarse_grain(grid_, beads, rotate(bead_velocities));
  const int M = grid_.per_side();
  for (std::size_t c = 0; c < fr.count.size(); ++c) {
    sigma_sum_[c % M] += fr.density[c] / M;
    rho_sum_[c % M] += fb.density[c] / M;
  }
  add_column_means(fr, p_sum_, p_cells_);
  add_column_means(fb, v_sum_, v_cells_);
  ++frames_;
  if (rod_velocities.empty())
    return;
  std::vector<double> speed(M, 0.0), count(M, 0.0);
  const Vec2 e = axis_.motion();
  for (std::size_t i = 0; i < rods.size(); ++i) {
    const int column = grid_.index_of(rods[i][0]);
    speed[column] += dot({rod_velocities[i][0], rod_velocities[i][1]}, e);
    count[column] += 1;
  }
  speed_sums_.push_back(speed);
  count_sums_.push_back(count);
}

std::vector<double> ProfileAccumulator::sigma() const {
  std::vector<double> out(sigma_sum_);
  for (double& x : out)
    x /= static_cast<double>(frames_);
  return out;
}
std::vector<double> ProfileAccumulator::rho() const {
  std::vector<double> out(rho_sum_);
  for (double& x : out)
    x /= static_cast<double>(frames_);
  return out;
}

namespace {
std::vector<Vec2> divide(const std::vector<Vec2>& sum, const std::vector<double>& cells) {
  std::vector<Vec2> out(sum.size(), Vec2{kNaN, kNaN});
  for (std::size_t x = 0; x < sum.size(); ++x)
    if (cells[x] > 0)
      out[x] = {sum[x][0] / cells[x], sum[x][1] / cells[x]};
  return out;
}
} // namespace

std::vector<Vec2> ProfileAccumulator::p() const {
  return divide(p_sum_, p_cells_);
}
std::vector<Vec2> ProfileAccumulator::v() const {
  return divide(v_sum_, v_cells_);
}

Inside inside_band(const std::vector<double>& phi, double cell_side) {
  if (phi.empty())
    throw std::invalid_argument("inside_band: empty profile");
  const auto [lo, hi] = std::minmax_element(phi.begin(), phi.end());
  const double threshold = *lo + 0.5 * (*hi - *lo);
  Inside in;
  for (double f : phi) {
    in.column.push_back(*hi > *lo && f >= threshold);
    if (in.column.back())
      in.width += cell_side;
  }
  return in;
}

std::vector<double> inside_rod_speeds(const ProfileAccumulator& acc, const Inside& inside) {
  std::vector<double> out;
  for (std::size_t t = 0; t < acc.rod_speed_sums().size(); ++t) {
    double speed = 0, count = 0;
    for (std::size_t x = 0; x < inside.column.size(); ++x)
      if (inside.column[x]) {
        speed += acc.rod_speed_sums()[t][x];
        count += acc.rod_counts()[t][x];
      }
    out.push_back(count > 0 ? speed / count : kNaN);
  }
  return out;
}

} // namespace rodbead::analyses::band
