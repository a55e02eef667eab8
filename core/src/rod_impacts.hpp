#pragma once
// Rod-plate impacts solved at their own time (solver.late_impacts = "time_of_impact").
//
// A time-driven step finds an impact at the end of the step in which it happened, up to dt late.
// "first_order" (wall_impact, contact_solver.hpp) corrects the plate's velocity for that lateness
// to first order in it, but the rods' long-time choice between their head-first and tail-first
// bouncing cycles still depends on dt and on how the lateness is treated (docs/ACCURACY.md
// (iv f)). This stage removes the lateness where that is cheap: for a rod that touches nothing
// but the plates in the step (most of the flock's rod contacts; every contact of a rod alone).
// Such a rod's step is redone from its start as an event-driven segment:
//   1. the rod is flown back to the start of the step (free flight is exact, free_flight.hpp);
//   2. for each of its sphere-plate pairs that is clear at the start of the segment and overlaps
//      at its end, the time the gap g(t) reaches zero is found: g is smooth (ballistic centre,
//      torque-free rotation, the plate's cosine), and safeguarded Newton on a sign bracket finds
//      its root to 1e-14 mm; the earliest root is the next impact;
//   3. that impact is solved at that pose, against the plate's velocity then, by the solver's
//      own law for a contact alone (contact_solver.cpp: exact Coulomb, restitution, energy
//      guard), together with any other sphere landing at the same time to within round-off
//      (kSimultaneousGap), and gets its noise kick (plate_noise.hpp); the search goes on from that
//      time, up to kMaxImpactsPerStep impacts per step (WorkCounters::rod_impact_caps counts the
//      steps that reach it);
//   4. a segment in which a sphere is in resting (sustained) contact, already on its plate at
//      the start or reaching it slower than the restitution threshold, is not searched further:
//      the rod flies to its end, where all its contacts are solved together as the end-of-step
//      solver solves a step's (rest_on_plates; next_impact says why). With
//      solver.rod_plate_substeps = n > 1 the step is n such segments, the last one's end left to
//      the end-of-step solver: sustained contact, first order in the step, is then solved as a
//      step of dt / n would solve it (tests/core/test_rod_impacts.cpp).
// A rod whose step saw an impact in time, or a sub-step's solve, gets, in the step's contact list,
// the contacts of its new pose in place of those it was found with; any other rod is left
// exactly as it was. A rod that also touches a bead, a rod or a side wall keeps the first-order
// treatment, as do beads: an island of several bodies would need all of them rewound together.
#include <cstdint>
#include <vector>

#include "contact_solver.hpp"
#include "contacts.hpp"
#include "plate_noise.hpp"

namespace rodbead {

inline constexpr int kMaxImpactsPerStep = 8;
// Sphere-plate gaps (mm) within this of closing at an impact's time take part in that impact:
// impacts simultaneous to within round-off (a sphere's height is known to ~1e-16 mm; the root to
// 1e-14 mm), as a flat rod's spheres of one radius land, are one simultaneous impact, as the
// rigid model has it, not an order picked by the sphere index (which drove a rod of equal spheres
// started flat along its axis at 0.05 mm/s at 5 us, docs/ACCURACY.md (iv m)). Far below any
// physical tilt: neighbouring spheres of a rod tilted by 1e-9 rad differ by 3e-10 mm. A wider
// window is a model change (10 nm stops a lone rod started flat from ever propelling, (iv m)).
inline constexpr double kSimultaneousGap = 1e-12;

struct RodImpactScratch {
  // Per rod, what its contacts this step are: none; plate contacts, all approaching too slowly
  // for an impact to have happened within the step (resting); at least one that could be an
  // impact; a contact with something other than a plate. Then: redone, with an impact in time.
  enum class Mark : std::uint8_t { none, resting, impact, other, redone };
  std::vector<Mark> mark;  // none between steps
  std::vector<int> marked; // the rods marked this step
  std::vector<Contact> kept, one;
  ContactOrder one_order;
};

// Redoes the step of every rod whose contacts in `contacts` are all plate contacts, as above:
// with one sub-step only the rods with a contact approaching fast enough that it could have been
// an impact within the step (no other rod could change), with sub-steps every such rod. Replaces
// the redone rods' contacts and refreshes `order`; the solver reports are added to `report`,
// their work to state.work.
void solve_rod_impacts_in_time(const Model& model, State& state, std::vector<Contact>& contacts,
                               ContactOrder& order, ContactScratch& contact_scratch,
                               SolverWorkspace& solver, NoiseScratch& noise,
                               ProjectionWorkspace& projection, RodImpactScratch& scratch,
                               SolveReport& report);

} // namespace rodbead
