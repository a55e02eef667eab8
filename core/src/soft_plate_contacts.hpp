#pragma once
// Soft rod-plate contact (solver.rod_plate_contact = "soft"): a rod's spheres meet the base and
// the lid through a linear spring-dashpot of finite duration instead of instantaneous impulses.
//
// Why. A rod landing nearly flat brings its seven tail spheres to the plate within microseconds
// of one another (a tilt of 1e-4 rad spreads them over 3.6 us at 50 mm/s). The rigid model has no
// unique answer there: one after the other (the time-stepped limit) they leave a frictionless rod
// spinning at 15.4 rad/s whatever the tilt from 1e-6 to 1e-3 rad; taken together they give a flat
// bounce (tests/core/test_contacts.cpp), and which one a step picks decides the rods' propulsion
// (docs/ACCURACY.md (iv j)). A real contact lasts longer than that spread (Hertz for a tail
// sphere at 50 mm/s: about 20 us at brass on aluminium), so its compliance decides. This stage
// gives the contact that duration and resolves it in time.
//
// The law, per sphere k touching a plate with overlap delta = -gap > 0 (mm) and normal approach
// rate delta' (mm/s), lever arm r from the centre of mass to the contact point, n the plate's
// normal into the rod:
//     F_n = k delta + c_k delta'   (its sign kept while delta > 0, as in LAMMPS's hooke),
//     k = M (pi^2 + ln^2 e) / T^2,
//     c_k = 2 zeta sqrt(k m_k),   zeta = -ln e / sqrt(pi^2 + ln^2 e),
//     1 / m_k = 1 / M + (r x n) . I^-1 (r x n)   (the contact's effective mass),
// so that a contact alone restitutes exactly e (rod_plate's) and lasts about T
// (solver.rod_plate_contact_time; T exactly for a contact through the centre of mass); e = 0
// is the critically damped limit (zeta = 1). Friction, Coulomb's regularised over a sub-step h:
//     F_t = -min(mu max(F_n, 0), m_t |v_t| / (N h)) v_t / |v_t|,
// m_t the contact's effective mass along its slip v_t, N the rod's spheres in contact with a
// plate within the kick's window: each stops at most its share of its slip in one sub-step, so
// that together they never reverse it.
//
// Which rods. At every step, each rod whose contacts are all with the plates, or that ended the
// last step overlapping a plate (its contact goes on), has its step redone from its start: flown
// back (free flight is exact), then leapfrog sub-steps (kick h/2, fly h, kick h, ..., kick h/2)
// of at most T / n (solver.rod_plate_contact_substeps n = 50), each kick's force integrated over
// the part of its window in which the sphere's linearly extrapolated overlap is positive, at the
// velocities predicted for the kick by solver.rod_plate_contact_passes = 1 Newton step with the
// damping's Jacobian (kick, predict_velocities and plate_forces in soft_plate_contacts.cpp; with
// these defaults the lone rod's speed is within 3 % of n = 800's, and many rods behave as at n =
// 200, for under half its cost: docs/ACCURACY.md (iv j)). Its plate contacts
// are then taken out of the step's contact list: neither the impulse solver nor the overlap
// projection sees them (the overlap, ~1e-3 of a diameter, is the contact's own). A rod that also
// touches a bead, a rod or a side wall has its plate contacts solved as impulses with the rest of
// its island (counted in WorkCounters::soft_plate_fallbacks), and so does a rod overlapping a plate
// deeper than an impact at kDeepOverlapSpeed would press it (about kDeepOverlapSpeed T / pi: a
// placement, as in a start or a state changed from outside, not a contact; its spring would fire
// the rod off at that speed), whose overlap is then projected away. Noise: a rod's kick
// (plate_noise.hpp) comes when a sphere first touches a plate that no sphere of the rod touched,
// with the approach rate then, if above the restitution threshold.
#include <cstdint>
#include <vector>

#include "contacts.hpp"

namespace rodbead {

inline constexpr double kDeepOverlapSpeed = 1000; // mm/s, 20 times the plate's peak speed

struct SoftPlateScratch {
  std::vector<int> going_on;      // the rods that ended the last step overlapping a plate
  std::vector<std::uint8_t> mark; // per rod this step (soft_plate_contacts.cpp)
  std::vector<int> marked;
  std::vector<Contact> kept;
  // One sphere pressed into a plate at a sub-step's pose: what its force needs that the
  // velocities do not change.
  struct Touch {
    int plate;       // 0 base, 1 lid
    double side;     // the plate's normal into the rod, along z
    double overlap;  // mm
    Vec3 lever;      // from the centre of mass to the contact point (mm)
    Vec3 arm;        // lever x normal: the normal force's torque per unit force (mm)
    double damping;  // c_k (mg/s)
    double diameter; // mm
  };
  std::vector<Touch> touches;
  bool stale = true; // `going_on` to be measured from the state (start, or changed outside)
};

// The rods that ended the last step overlapping a plate (measured afresh when scratch.stale).
const std::vector<int>& rods_overlapping_plates(const Model& model, const State& state,
                                                SoftPlateScratch& scratch);

// After the step's impulses and projection: which of the rods that had contacts this step end it
// overlapping a plate (a function of the state alone, so a run resumed from a checkpoint, which
// measures it afresh, continues bitwise).
void finish_soft_plate_contacts(const Model& model, const State& state, SoftPlateScratch& scratch);

// Redoes the step of every rod whose contacts in `contacts` are all plate contacts, or that ended
// the last step overlapping a plate and has no other contact, as above; takes the redone rods'
// contacts out of `contacts` and refreshes `order`; marks every rod with a contact this step for
// finish_soft_plate_contacts. Returns the deepest overlap of a redone rod
// at the end of the step over its sphere's diameter.
double solve_soft_plate_contacts(const Model& model, State& state, std::vector<Contact>& contacts,
                                 ContactOrder& order, ContactScratch& contact_scratch,
                                 SoftPlateScratch& scratch);

} // namespace rodbead
