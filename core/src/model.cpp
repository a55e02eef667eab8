// Derived quantities of the constant model: plate motion and the dimensionless acceleration.
#include "rodbead/model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rodbead {

double Model::omega() const {
  return 2 * std::numbers::pi * frequency;
}
double Model::gamma() const {
  return amplitude * omega() * omega() / gravity;
}
double Model::base_height(double t) const {
  return amplitude * std::cos(omega() * t) + amplitude;
}
double Model::base_velocity(double t) const {
  return -amplitude * omega() * std::sin(omega() * t);
}

Model::PlateMotion Model::base_motion(double t) const {
  double sine, cosine;
  ::sincos(omega() * t, &sine, &cosine);
  return {amplitude * cosine + amplitude, -amplitude * omega() * sine};
}

double Model::max_sphere_radius() const {
  double r = bead_count ? bead_radius : 0;
  if (rod_count)
    r = std::max(r, *std::max_element(rod.radius.begin(), rod.radius.end()));
  return r;
}

} // namespace rodbead
