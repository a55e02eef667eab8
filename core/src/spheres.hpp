#pragma once
// The constituent spheres of every body, as the broad and narrow phases see them: rods' spheres
// first (rod r owns spheres r*K .. r*K+K-1, K spheres per rod), then one sphere per bead.
// A rod's sphere centre is evaluated from the rod's pose when a test needs it (c + s_k a: the
// tests touch a few of the rods' spheres per step, so no step writes all of them); a bead's
// sphere is the bead itself, read from the State.
// Positions are unwrapped (periodic images are handled by the neighbour list's shifts), so a
// sphere's coordinates are continuous in time.
//
// Ballistic beads: no step moves every bead. A bead between contacts flies on a parabola, so the
// State keeps each bead's position x0 and velocity v0 at its anchor step (the start, its last
// contact, or the last frame), and its centre and velocity at step `now` are evaluated when a
// test needs them:
//     x = x0 + v0 tau - (g tau^2 / 2) e_z,   v = v0 - g tau e_z,   tau = (now - anchor) dt.
// A bead that takes part in a contact is brought forward (its State set to these values, its
// anchor to now) before the solver sees it; Simulator::synchronise brings all of them forward.
// In exact arithmetic this is the stepped free flight; in floating point it rounds once per
// flight instead of once per step. A bead's angular velocity does not change in flight.
//
// Besides positions, the schedules of the narrow phase need a bound on how fast each sphere can
// move while its body flies freely: the body's velocity plus, for a rod's sphere, its `swing`
// |omega| |s_k| (s_k its offset along the axis). |omega| is constant in torque-free flight of a
// symmetric top, so the bound holds until the body's next contact. The beads' plate schedules
// also use a bead's signed vertical velocity; the rods' spheres are tested against the plates at
// every step (contacts.cpp).
#include <cstdint>
#include <vector>

#include "rodbead/model.hpp"
#include "rodbead/state.hpp"

namespace rodbead {

// A sphere's centre now (mm), as the tests read it: c[0], c[1], c[2].
struct Centre {
  double c[3];
  double operator[](int k) const { return c[k]; }
};

// The plate penetration up to which the narrow phase's bounds on a sphere's height hold (mm): a
// deeper one forces a rebuild of the neighbour list (contacts.cpp).
inline constexpr double kTiltTolerance = 0.02;

struct Spheres {
  std::size_t rod_spheres = 0;        // Nr * K
  std::size_t per_rod = 0;            // K
  std::size_t count = 0;              // Nr * K + Nb
  std::size_t rod_count = 0;          // Nr
  const Vec3* rod_position = nullptr; // the State's rod poses (set by update_spheres)
  const Vec3* rod_axis = nullptr;
  std::vector<double> rod_spin;          // |omega| of each rod in this flight (free_flight_rods)
  std::vector<double> rod_radius;        // radius of each rod sphere (mm)
  std::vector<double> rod_offset;        // |s_k| of each of the K spheres (mm)
  std::vector<double> rod_signed_offset; // s_k of each of the K spheres (mm)
  // The spheres of a rod that can be its lowest or highest: for each radius r among its spheres,
  // the least and the greatest offset s_k of the spheres of that radius (the height z + s_k a_z
  // of a sphere's bottom or top is monotonic in s_k, also as rounded: for a_z >= 0 the least
  // offset gives the lowest bottom and the greatest the highest top, for a_z < 0 the reverse).
  // Side by side: the plate test reads them for every rod at every step.
  struct RodExtremes {
    std::vector<double> least_offset, greatest_offset, radius;
  } rod_extremes;
  double rod_reach = 0;                  // the largest |s_k| (mm)
  const Vec3* bead_position = nullptr;   // the State's bead positions at their anchors
  const Vec3* bead_velocity = nullptr;   // and velocities (set by update_spheres)
  std::vector<std::int64_t> bead_anchor; // the step of each bead's stored position and velocity
  std::int64_t now = 0;                  // the current step
  double dt = 0, gravity = 0;            // s, mm/s^2
  const Vec3* rod_velocity = nullptr;
  const Vec3* rod_angular_velocity = nullptr;
  double bead_radius = 0;

  std::size_t size() const { return count; }
  bool is_rod_sphere(std::size_t i) const { return i < rod_spheres; }
  std::vector<std::int32_t> body_of; // global id of each sphere's body: rods 0..Nr-1, then beads
  // Bound on a rod's |a_z| while all its spheres are between the plates (1 without a lid), and
  // the plate penetration up to which that bound holds (kTiltTolerance, mm; a deeper one forces a
  // rebuild).
  double rod_tilt_bound = 1, tilt_tolerance = 0;

  std::int32_t body(std::size_t i) const { return body_of[i]; }
  // Seconds bead b has flown since its anchor.
  double flight_time(std::size_t b) const { return double(now - bead_anchor[b]) * dt; }
  // Index k within its rod of rod sphere i.
  std::size_t in_rod(std::size_t i) const { return i - std::size_t(body_of[i]) * per_rod; }
  // Centre of sphere k of rod `rod` now.
  Centre rod_sphere_centre(std::size_t rod, std::size_t k) const {
    const Vec3 &c = rod_position[rod], &a = rod_axis[rod];
    const double s = rod_signed_offset[k];
    return {{c.x() + s * a.x(), c.y() + s * a.y(), c.z() + s * a.z()}};
  }
  // Centre of sphere i now.
  Centre centre(std::size_t i) const {
    if (is_rod_sphere(i))
      return rod_sphere_centre(std::size_t(body_of[i]), in_rod(i));
    const std::size_t b = i - rod_spheres;
    const double tau = flight_time(b);
    const Vec3 &x = bead_position[b], &v = bead_velocity[b];
    return {{x.x() + v.x() * tau, x.y() + v.y() * tau,
             x.z() + v.z() * tau - 0.5 * gravity * tau * tau}};
  }
  // Starts loading what centre(i) and body_velocity(i) read.
  void prefetch(std::size_t i) const {
    if (is_rod_sphere(i))
      return;
    const std::size_t b = i - rod_spheres;
    __builtin_prefetch(&bead_anchor[b]);
    __builtin_prefetch(&bead_position[b]);
    __builtin_prefetch(&bead_velocity[b]);
  }
  double radius(std::size_t i) const { return is_rod_sphere(i) ? rod_radius[i] : bead_radius; }
  // Velocity of the sphere's body now and the sphere's swing (zero for a bead).
  Vec3 body_velocity(std::size_t i) const {
    if (is_rod_sphere(i))
      return rod_velocity[body_of[i]];
    const std::size_t b = i - rod_spheres;
    const Vec3& v = bead_velocity[b];
    return Vec3(v.x(), v.y(), v.z() - gravity * flight_time(b));
  }
  double swing(std::size_t i) const {
    return is_rod_sphere(i) ? rod_spin[std::size_t(body_of[i])] * rod_offset[in_rod(i)] : 0.0;
  }
  // Vertical velocity of bead sphere i (mm/s).
  double bead_vertical_velocity(std::size_t i) const {
    const std::size_t b = i - rod_spheres;
    return bead_velocity[b].z() - gravity * flight_time(b);
  }
};

// Sizes the arrays once (radii and owners never change); every bead is anchored at step `start`.
void init_spheres(const Model& model, Spheres& spheres, std::int64_t start);
// Points the views at the State's arrays (no allocation, no per-rod, per-bead or per-sphere
// work; the rods' spins are free_flight_rods').
void update_spheres(const Model& model, const State& state, Spheres& spheres);
// Brings bead b's stored position and velocity in `state` to step spheres.now and anchors it
// there (counted in state.work.bead_flights); the same for every bead.
void bring_bead_forward(Spheres& spheres, State& state, std::size_t b);
void bring_beads_forward(Spheres& spheres, State& state);

} // namespace rodbead
