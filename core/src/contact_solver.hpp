#pragma once
// Impulse-based resolution of the contacts of one step: the general ones simultaneously, by
// nonsmooth Gauss-Seidel in two phases (compression, then restitution) with an energy guard, a
// contact alone in its island exactly, and the isolated ones on their own (closed forms for sphere
// pairs and resting bead-plate contacts, which step.cpp solves first). The derivation and the
// reasons for each choice are at the top of contact_solver.cpp.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "bodies.hpp"
#include "contacts.hpp"

namespace rodbead {

// Hot per-body data copied in for the bodies that have contacts this step (Box2D's b2BodyState).
struct SolverBody {
  int body; // global id
  double inverse_mass, mass;
  Mat3 inverse_inertia;    // world frame
  Vec3 v, w;               // lab-frame velocity and angular velocity
  Vec3 v_before, w_before; // at the start of the solve
  Vec3 v_compressed, w_compressed;
  int island;
};

// One contact as the solver sees it (Box2D's b2ContactConstraint).
struct ContactConstraint {
  int a, b;             // solver-body indices; b = -1 for a wall
  std::int32_t contact; // index in the contact list
  Vec3 n, t1, t2, ra, rb;
  Mat3 k;                       // relative-velocity change per unit impulse
  Vec3 kn;                      // K n
  double normal_mass_inv;       // k_n = n^T K n
  Eigen::Matrix2d tangent_mass; // (T^T K T)^-1, for Gauss-Seidel only (prepare_for_sweeps)
  bool tangent_mass_known = false;
  double mu, approach_speed, restitution_target;
  double wall_velocity = 0; // the walls' vertical velocity this contact sees (wall_impact)
  double impact_tau = 0;    // s, how long ago a late-found wall impact happened (wall_impact)
  double pn_compression = 0, pn_restitution = 0;
  Eigen::Vector2d pt = Eigen::Vector2d::Zero();
};

struct SolverWorkspace {
  // Per contact, in contact order: the normal approach speed before the solve (read by the plate
  // noise).
  std::vector<double> approach_speed;
  std::vector<SolverBody> bodies;
  std::vector<ContactConstraint> constraints; // the contacts of the general path
  std::vector<int> local_index;               // global body id -> solver body, -1 when absent
  std::vector<int> island_parent;
  std::vector<int> island_order; // constraint indices grouped by island
  std::vector<int> island_start; // scratch of the grouping: each island's first slot
  std::vector<double> island_energy_before, island_a, island_b, island_energy_compressed;
  std::uint64_t lone_fallbacks = 0; // phases of lone contacts left to Gauss-Seidel, this solve
};

struct SolveReport {
  int sweeps = 0;               // compression + restitution sweeps
  std::uint64_t unresolved = 0; // contacts still approaching faster than the tolerance
  std::uint64_t energy_clamps = 0;
  std::uint64_t coulomb_fallbacks = 0; // lone contacts' phases without an exact Coulomb solution
  // The deepest overlap over the smaller diameter that a projection within the solve left
  // (rod_impacts.hpp's sub-steps; the step's own projection reports its own).
  double overlap = 0;
};

// The walls as a solve sees them: the time of the contacts (s; the end of the step, or a rod's
// impact time, rod_impacts.hpp) and the walls' vertical velocity then (mm/s; base, lid and side
// walls move together along z).
struct WallMotion {
  double time, velocity;
};

// Whether a rod takes part in the contact.
inline bool involves_rod(const Model& model, const Contact& c) {
  return is_rod(model, c.body_a) || (c.body_b >= 0 && is_rod(model, c.body_b));
}

// Resolves velocities for `contacts` against the walls' motion, visiting them in `order`
// (contacts.hpp): the isolated sphere contacts in closed form, the isolated rod contacts without a
// restitution phase exactly, the others by Gauss-Seidel (a contact alone in its island exactly).
// Writes the new velocities into `state`.
SolveReport solve_contacts(const Model& model, State& state, std::vector<Contact>& contacts,
                           const ContactOrder& order, const WallMotion& walls, SolverWorkspace& ws);

// Whether a contact that approaches at `approach` (mm/s) has a restitution phase: slower impacts
// are perfectly inelastic (solver.restitution_threshold), and so are all with e = 0.
inline bool restitutes(const Model& model, const Material& material, double approach) {
  return approach > model.restitution_threshold && material.e > 0;
}

// Resolves one isolated sphere contact (contacts.hpp) in closed form, as solve_contacts does;
// returns its approach speed and counts it in `report` if it is left approaching.
double solve_isolated_contact(const Model& model, State& state, Contact& contact,
                              const WallMotion& walls, SolveReport& report);

// A late-found impact on the base or the lid. A time-driven step finds an impact at the end of
// the step in which it happened, the contact already -gap deep and approaching at `approach`: to
// first order it happened tau = min(-gap / approach, dt) before `now`, when the plate moved at
// V(now - tau) and the body moved faster by g tau along z (gravity has acted on it since). The
// impact is solved against the wall velocity
//   V_impact = V(now - tau) - g tau,
// which gives the body the velocity that the impact at its time, followed by tau of free flight,
// would have given it (to first order in tau); and the projection leaves the body u_n' tau off
// the plate (Contact::rebound), u_n' its relative normal velocity after the impact, where the
// rebound has carried it. Solving against V(now) and projecting onto the surface instead errs by
// (1 + e)(A + g) tau in the normal velocity (A the plate's acceleration, up to 6.4 g: up to
// 0.4 mm/s at dt = 5 us), enough to move the rods' choice between their head-first and
// tail-first bouncing cycles (docs/ACCURACY.md (iv d)). Only impacts with a restitution phase
// are treated so: a perfectly inelastic or resting contact leaves the body on the plate, moving
// with it now. Other walls, and contacts that do not overlap, get wall_v and tau = 0, and so does
// every contact where the scene sets solver.late_impacts = "end_of_step" (the engine before
// f80f600: every impact solved against V(now) and projected onto the surface); the default is
// "first_order".
struct WallImpact {
  double velocity; // mm/s, the walls' vertical velocity to solve against
  double tau;      // s, how long ago the impact happened
};
WallImpact wall_impact(const Model& model, double now, const Contact& contact, double approach,
                       double wall_v);

// The speed at which a bead with vertical velocity v_z approaches the base (side 1) or the lid
// (side -1) moving at wall_velocity; 0 when it separates.
inline double plate_approach(double side, double wall_velocity, double v_z) {
  return std::max(0.0, side * (wall_velocity - v_z));
}

// Resolves one resting contact of a bead (brought to the current step) with the base (side 1)
// or the lid (side -1) at surface gap `gap` < 0: what solve_isolated_contact and
// project_isolated_contact do for a plate contact without a restitution phase, with the
// sphere-on-plane K written out. Wherever riders are allowed (NeighbourList::riders_allowed),
// every lone resting bead-plate contact (contacts.hpp: in a periodic box) is solved by it,
// whether the bead rides or not, so that the result depends on the state alone (a run resumed
// from a checkpoint starts with no riders).
void solve_resting_contact(const Model& model, State& state, std::size_t bead, double side,
                           double gap, double wall_velocity);
// The same for the riders' resting contacts (contacts.hpp), each bead brought forward first.
void solve_resting_contacts(const Model& model, State& state, Spheres& spheres,
                            const std::vector<RestingContact>& resting, double wall_velocity);

// Scratch of the overlap projection: per-body corrections of one Jacobi sweep.
struct ProjectionWorkspace {
  struct Correction {
    Vec3 translation = Vec3::Zero(), rotation = Vec3::Zero();
    int contacts = 0;
  };
  std::vector<int> local_index; // global body id -> slot, -1 when absent
  std::vector<int> bodies;
  std::vector<Correction> correction;
  // Islands of the general contacts: each one's contacts (indices into the contact list, in
  // contact order) and bodies (slots), as ranges of island_contacts and island_bodies.
  struct Island {
    std::size_t first_contact, contact_count, first_body, body_count;
  };
  std::vector<Island> islands;
  std::vector<std::int32_t> island_contacts;
  std::vector<int> island_bodies, parent;
  std::vector<std::size_t> contact_start, body_start;
};

// Removes residual overlap by moving bodies along contact normals (Jacobi, then Gauss-Seidel
// sweeps: overlap_projection.cpp). Velocities are untouched, so no kinetic energy is added.
// Contacts are visited in `order` (contacts.hpp); an isolated contact shares no body with another:
// a sphere pair's is removed exactly in one move, a rod's by the sweeps of an island of one
// without the islands' bookkeeping. Returns the largest remaining overlap divided by the smaller
// diameter of the pair.
double project_overlaps(const Model& model, State& state, const std::vector<Contact>& contacts,
                        const ContactOrder& order, double base_z, double lid_z, int sweeps,
                        ProjectionWorkspace& ws);
// The same for one isolated sphere contact: its overlap removed in one move; returns what is left
// of it divided by the smaller diameter.
double project_isolated_contact(const Model& model, State& state, const Contact& contact,
                                double base_z, double lid_z);

} // namespace rodbead
