// Phase observables and the classification rules; definitions in phase.hpp.
#include "phase.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace rodbead::analyses::phase {

namespace {

double first_mode(std::span<const Vec3> r, int axis, double L) {
  std::complex<double> f = 0;
  for (const Vec3& x : r)
    f += std::polar(1.0, -2 * std::numbers::pi * x[axis] / L);
  return std::abs(f) / static_cast<double>(r.size());
}

double local_order(const CellGrid& grid, std::span<const Vec3> r, std::span<const Vec2> n) {
  std::vector<Vec2> sum(grid.cells(), Vec2{0, 0});
  std::vector<double> count(grid.cells(), 0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const std::size_t c = grid.cell_of(r[i][0], r[i][1]);
    sum[c][0] += n[i][0];
    sum[c][1] += n[i][1];
    count[c] += 1;
  }
  double num = 0, den = 0;
  for (std::size_t c = 0; c < grid.cells(); ++c) {
    num += sum[c][0] * sum[c][0] + sum[c][1] * sum[c][1] - count[c];
    den += count[c] * (count[c] - 1);
  }
  return den > 0 ? std::sqrt(std::max(0.0, num / den)) : 0.0;
}

double mean(const std::vector<std::uint32_t>& k) {
  double s = 0;
  for (auto v : k)
    s += v;
  return s / static_cast<double>(k.size());
}

double dispersion(const std::vector<std::uint32_t>& k) {
  const double m = mean(k);
  double var = 0;
  for (auto v : k)
    var += (v - m) * (v - m);
  return m > 0 ? var / static_cast<double>(k.size()) / m : 0.0;
}

double correlation(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  const double ma = mean(a), mb = mean(b);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t c = 0; c < a.size(); ++c) {
    sab += (a[c] - ma) * (b[c] - mb);
    saa += (a[c] - ma) * (a[c] - ma);
    sbb += (b[c] - mb) * (b[c] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

} // namespace

Observables frame_observables(std::span<const Vec3> rod_positions,
                              std::span<const Vec2> rod_headings,
                              std::span<const Vec3> bead_positions, double box_length,
                              double local_cell, double segregation_cell) {
  if (rod_positions.empty() || rod_positions.size() != rod_headings.size())
    throw std::invalid_argument("phase: need rods with one heading each");
  Observables o;
  Vec2 sum{0, 0};
  for (const Vec2& n : rod_headings) {
    sum[0] += n[0];
    sum[1] += n[1];
  }
  o.polar_order = std::hypot(sum[0], sum[1]) / static_cast<double>(rod_headings.size());
  const int along = std::abs(sum[0]) >= std::abs(sum[1]) ? 0 : 1;
  o.modulation_parallel = first_mode(rod_positions, along, box_length);
  o.modulation_perpendicular = first_mode(rod_positions, 1 - along, box_length);
  o.local_order = local_order(CellGrid(box_length, local_cell), rod_positions, rod_headings);
  const CellGrid seg(box_length, segregation_cell);
  const auto rods = coarse_grain(seg, rod_positions).count;
  o.dispersion = dispersion(rods);
  o.segregation =
      bead_positions.empty() ? 0.0 : correlation(rods, coarse_grain(seg, bead_positions).count);
  return o;
}

std::string classify(const Observables& m, const Thresholds& t) {
  if (m.segregation <= t.segregation_max)
    return "phase_separated";
  if (m.modulation_parallel >= t.band_modulation &&
      m.modulation_parallel >= t.band_anisotropy * m.modulation_perpendicular &&
      m.polar_order >= t.band_order)
    return "banded";
  if (m.dispersion >= t.swarm_dispersion && m.local_order >= t.swarm_local_order &&
      m.polar_order < t.ordered_order)
    return "swarm";
  if (m.polar_order >= t.ordered_order)
    return "homogeneous_ordered";
  return "disordered";
}

} // namespace rodbead::analyses::phase
