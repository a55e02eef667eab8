// Union mass, inertia and projected area of a rod of spheres on one axis: the derivation is in
// rod_geometry.hpp. The integrand r(x) is smooth except where the largest sphere changes, so
// Simpson's rule on a fine uniform grid converges as h^2 at the kinks; 2^14 panels put the
// relative error below 1e-9 (checked against a Monte Carlo estimate in the tests).
#include "rodbead/rod_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rodbead {
namespace {

// Radius of the union's cross-section at abscissa x (measured from the tail end).
double section_radius(const std::vector<double>& centre, const std::vector<double>& radius,
                      double x) {
  double r2 = 0;
  for (std::size_t k = 0; k < centre.size(); ++k) {
    const double d = x - centre[k];
    r2 = std::max(r2, radius[k] * radius[k] - d * d);
  }
  return std::sqrt(r2);
}

template <class F> double simpson(F f, double a, double b, int panels) {
  const double h = (b - a) / panels;
  double sum = f(a) + f(b);
  for (int i = 1; i < panels; ++i)
    sum += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return sum * h / 3.0;
}

} // namespace

RodGeometry make_rod_geometry(const RodSpheres& spheres, double density) {
  const auto& radius = spheres.radius;
  const std::size_t n = radius.size();
  if (n < 2)
    throw std::invalid_argument("a rod needs at least two spheres");
  const double span = spheres.length - radius.front() - radius.back();
  if (span <= 0)
    throw std::invalid_argument("rod shorter than its end spheres");
  std::vector<double> centre(n);
  for (std::size_t k = 0; k < n; ++k)
    centre[k] = radius.front() + span * k / double(n - 1);

  constexpr int kPanels = 1 << 14;
  const double pi = std::numbers::pi;
  auto r = [&](double x) { return section_radius(centre, radius, x); };
  const double a = 0, b = spheres.length;
  RodGeometry g;
  g.length = spheres.length;
  g.radius = radius;
  g.volume = simpson([&](double x) { return pi * std::pow(r(x), 2); }, a, b, kPanels);
  g.tail_to_com =
      simpson([&](double x) { return x * pi * std::pow(r(x), 2); }, a, b, kPanels) / g.volume;
  g.mass = density * g.volume;
  g.inertia_axis =
      density * simpson([&](double x) { return pi / 2 * std::pow(r(x), 4); }, a, b, kPanels);
  g.inertia_perp = density * simpson(
                                 [&](double x) {
                                   const double s = r(x), d = x - g.tail_to_com;
                                   return pi / 4 * std::pow(s, 4) + pi * s * s * d * d;
                                 },
                                 a, b, kPanels);
  g.inverse_inertia_axis = 1 / g.inertia_axis;
  g.inverse_inertia_perp = 1 / g.inertia_perp;
  g.projected_area = simpson([&](double x) { return 2 * r(x); }, a, b, kPanels);
  g.offset.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    g.offset[k] = centre[k] - g.tail_to_com;
  return g;
}

} // namespace rodbead
