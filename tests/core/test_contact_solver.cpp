// The contact solver against analytic impact mechanics: restitution, momentum conservation, the
// Coulomb stick/slip threshold of a sphere pair (Walton's closed form), and "no collision ever
// raises the kinetic energy" over random eccentric rod impacts with friction.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "contact_solver.hpp"
#include "contacts.hpp"
#include "neighbour_list.hpp"
#include "scene_builders.hpp"
#include "spheres.hpp"

using namespace rodbead;
using rodbead::testing::kinetic_energy;
using rodbead::testing::model_with;

namespace {

// The contacts of `s` as the narrow phase finds them at a first step, the base at base_z and the
// lid far away.
struct FoundContacts {
  std::vector<Contact> contacts, lone_plate;
  ContactOrder order;
};

FoundContacts find_once(const Model& m, const State& s, double base_z) {
  Spheres spheres;
  NeighbourList list;
  init_spheres(m, spheres, s.step);
  init_neighbour_list(m, list);
  update_spheres(m, s, spheres);
  refresh_neighbour_list(m, s, spheres, list, 0);
  FoundContacts found;
  std::vector<RestingContact> resting;
  ContactScratch scratch;
  ContactCounts counts;
  find_contacts(m, spheres, list, base_z, 1e3, 0, found.contacts, found.lone_plate, resting,
                found.order, scratch, counts);
  return found;
}

// Finds and resolves the contacts of `s` once, with plates far away unless asked for.
std::size_t resolve(const Model& m, State& s, double base_z = -1e3, double wall_v = 0) {
  FoundContacts found = find_once(m, s, base_z);
  SolverWorkspace ws;
  solve_contacts(m, s, found.contacts, found.order, {s.time, wall_v}, ws);
  SolveReport report;
  for (Contact& c : found.lone_plate)
    solve_isolated_contact(m, s, c, {s.time, wall_v}, report);
  return found.contacts.size() + found.lone_plate.size();
}

Model two_beads(double mu, double e) {
  return model_with({{"beads", {{"count", 2}}},
                     {"plates", {{"lid", false}}},
                     {"gravity", 0},
                     {"materials", {{"particle_particle", {{"mu", mu}, {"e", e}}}}}});
}

// Bead 0 at x = 30 moving with v, bead 1 touching it along +x (tiny overlap), at rest.
State bead_pair(const Model& m, const Vec3& v) {
  State s = rodbead::testing::empty_state(m);
  s.beads.position[0] = Vec3(30, 30, 5);
  s.beads.position[1] = Vec3(30 + 2 * m.bead_radius - 1e-9, 30, 5);
  s.beads.velocity[0] = v;
  return s;
}

Vec3 contact_velocity(const Model& m, const State& s) { // of bead 1 relative to bead 0, at contact
  const Vec3 n(1, 0, 0), r0 = m.bead_radius * n, r1 = -m.bead_radius * n;
  return (s.beads.velocity[1] + s.beads.angular_velocity[1].cross(r1)) -
         (s.beads.velocity[0] + s.beads.angular_velocity[0].cross(r0));
}

Vec3 momentum(const Model& m, const State& s) {
  return m.bead_mass * (s.beads.velocity[0] + s.beads.velocity[1]);
}

Vec3 angular_momentum(const Model& m, const State& s) {
  Vec3 l = Vec3::Zero();
  for (int i = 0; i < 2; ++i)
    l += m.bead_mass * s.beads.position[i].cross(s.beads.velocity[i]) +
         m.bead_inertia * s.beads.angular_velocity[i];
  return l;
}

} // namespace

TEST(ContactSolver, HeadOnRestitutionAndMomentum) {
  for (double e : {0.0, 0.3, 1.0}) {
    const Model m = two_beads(0.05, e);
    State s = bead_pair(m, Vec3(40, 0, 0));
    const Vec3 p0 = momentum(m, s), l0 = angular_momentum(m, s);
    const double approach = -contact_velocity(m, s).x();
    ASSERT_EQ(resolve(m, s), 1u);
    EXPECT_NEAR(contact_velocity(m, s).x(), e * approach, 1e-9 * approach) << "e = " << e;
    EXPECT_NEAR((momentum(m, s) - p0).norm(), 0, 1e-12 * p0.norm());
    EXPECT_NEAR((angular_momentum(m, s) - l0).norm(), 0, 1e-12 * (l0.norm() + 1));
    // Head-on: dE = -(1/2) m* (1 - e^2) v_n^2 with m* = m/2.
    const double de = kinetic_energy(m, s) - 0.5 * m.bead_mass * 1600;
    EXPECT_NEAR(de, -0.25 * m.bead_mass * (1 - e * e) * 1600, 1e-9 * m.bead_mass * 1600);
  }
}

TEST(ContactSolver, CoulombStickSlipThresholdOfASpherePair) {
  // Walton: equal solid spheres, m_t = (2/7) m*; stick iff |g_t| <= (7/2) mu (1 + e) |g_n|.
  const double mu = 0.05, e = 0.3, gn = 40;
  const double threshold = 3.5 * mu * (1 + e) * gn; // 9.1 mm/s
  for (double factor : {0.5, 0.99, 1.01, 2.0, 5.0}) {
    const Model m = two_beads(mu, e);
    const double gt = factor * threshold;
    State s = bead_pair(m, Vec3(gn, gt, 0));
    const Vec3 p0 = momentum(m, s), l0 = angular_momentum(m, s);
    const double e0 = kinetic_energy(m, s);
    resolve(m, s);
    const Vec3 u = contact_velocity(m, s);
    // u is bead 1 relative to bead 0, so its tangential part is -g_t' (g_t = bead 0 rel. bead 1).
    const double expected_gt = factor <= 1 ? 0.0 : gt - threshold;
    EXPECT_NEAR(-u.y(), expected_gt, 1e-9 * gn) << "factor " << factor;
    EXPECT_NEAR(u.x(), e * gn, 1e-9 * gn);
    EXPECT_NEAR(u.z(), 0, 1e-12 * gn);
    EXPECT_NEAR((momentum(m, s) - p0).norm(), 0, 1e-12 * p0.norm());
    EXPECT_NEAR((angular_momentum(m, s) - l0).norm(), 0, 1e-11 * l0.norm());
    const double m_star = 0.5 * m.bead_mass, m_t = 2.0 / 7 * m_star;
    const double loss =
        0.5 * m_star * (1 - e * e) * gn * gn + 0.5 * m_t * (gt * gt - expected_gt * expected_gt);
    EXPECT_NEAR(e0 - kinetic_energy(m, s), loss, 1e-9 * e0);
  }
}

TEST(ContactSolver, GeneralPathGivesWaltonsThresholdToo) {
  // A lone bead pair is solved in closed form. Here a third bead rests on bead 1 (touching along
  // z, at rest), so the pair's beads have two contacts and go through the general Gauss-Seidel
  // path. The spectator contact has no approach, hence no normal and no friction impulse, so the
  // pair's outcome must still be Walton's closed form.
  const double mu = 0.05, e = 0.3, gn = 40;
  const double threshold = 3.5 * mu * (1 + e) * gn;
  for (double factor : {0.5, 2.0}) {
    const Model m = model_with({{"beads", {{"count", 3}}},
                                {"plates", {{"lid", false}}},
                                {"gravity", 0},
                                {"materials", {{"particle_particle", {{"mu", mu}, {"e", e}}}}}});
    const double gt = factor * threshold;
    State s = rodbead::testing::empty_state(m);
    s.beads.position[0] = Vec3(30, 30, 5);
    s.beads.position[1] = Vec3(30 + 2 * m.bead_radius - 1e-9, 30, 5);
    s.beads.position[2] = s.beads.position[1] + Vec3(0, 0, 2 * m.bead_radius - 1e-9);
    s.beads.velocity[0] = Vec3(gn, gt, 0);
    ASSERT_EQ(resolve(m, s), 2u);
    const Vec3 u = contact_velocity(m, s);
    EXPECT_NEAR(-u.y(), factor <= 1 ? 0.0 : gt - threshold, 1e-9 * gn) << "factor " << factor;
    EXPECT_NEAR(u.x(), e * gn, 1e-9 * gn);
    EXPECT_NEAR(s.beads.velocity[2].norm(), 0, 1e-12 * gn);
  }
}

TEST(ContactSolver, RestingContactBelowThresholdIsInelastic) {
  const Model m = two_beads(0.05, 0.3);
  const double slow = 0.5 * m.restitution_threshold;
  State s = bead_pair(m, Vec3(slow, 0, 0));
  resolve(m, s);
  EXPECT_NEAR(contact_velocity(m, s).x(), 0, 1e-12);
}

namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}

// A rod with a random pose and velocities, and a bead, a second rod or the base touching one of
// its spheres; returns the wall-frame energy change of one resolution relative to the start.
// The tests give the base its velocity themselves: the model's plate does not vibrate and there
// is no gravity, so an impact is solved at its own instant (no late-impact correction,
// wall_impact).
Model impact_model(double mu, double e, int partner) {
  return model_with(
      {{"rods", {{"count", partner == 1 ? 2 : 1}}},
       {"beads", {{"count", partner == 0 ? 1 : 0}}},
       {"plates", {{"lid", false}, {"amplitude", 0.0}}},
       {"gravity", 0},
       {"materials",
        {{"particle_particle", {{"mu", mu}, {"e", e}}}, {"rod_plate", {{"mu", mu}, {"e", e}}}}}});
}

// The state of random_impact, with the base's height and velocity.
struct RandomContact {
  State state;
  double base_z = -1e3, wall_v = 0;
};

RandomContact random_contact(std::mt19937_64& rng, const Model& m, int partner) {
  State s = rodbead::testing::empty_state(m);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> pick(0, 12);
  s.rods.position[0] = Vec3(30, 30, 5);
  s.rods.axis[0] = random_unit(rng);
  s.rods.velocity[0] = 50 * Vec3(u(rng), u(rng), u(rng));
  s.rods.angular_velocity[0] = 100 * Vec3(u(rng), u(rng), u(rng));
  const int k = pick(rng);
  const Vec3 centre = s.rods.position[0] + m.rod.offset[k] * s.rods.axis[0];
  double base_z = -1e3, wall_v = 0;
  if (partner == 0) {
    const Vec3 d = random_unit(rng);
    s.beads.position[0] = centre + d * (m.rod.radius[k] + m.bead_radius - 1e-7);
    s.beads.velocity[0] = 50 * Vec3(u(rng), u(rng), u(rng));
    s.beads.angular_velocity[0] = 100 * Vec3(u(rng), u(rng), u(rng));
  } else if (partner == 1) {
    const int j = pick(rng);
    s.rods.axis[1] = random_unit(rng);
    const Vec3 d = random_unit(rng);
    s.rods.position[1] =
        centre + d * (m.rod.radius[k] + m.rod.radius[j] - 1e-7) - m.rod.offset[j] * s.rods.axis[1];
    s.rods.velocity[1] = 50 * Vec3(u(rng), u(rng), u(rng));
    s.rods.angular_velocity[1] = 100 * Vec3(u(rng), u(rng), u(rng));
  } else {
    // Lowest sphere just below a base moving at a random speed.
    double lowest = 1e9;
    for (int q = 0; q < 13; ++q)
      lowest = std::min(lowest, (s.rods.position[0] + m.rod.offset[q] * s.rods.axis[0]).z() -
                                    m.rod.radius[q]);
    base_z = lowest + 1e-7;
    wall_v = 50 * u(rng);
  }
  return {s, base_z, wall_v};
}

double random_impact(std::mt19937_64& rng, const Model& m, int partner) {
  RandomContact c = random_contact(rng, m, partner);
  const double before = kinetic_energy(m, c.state, c.wall_v);
  resolve(m, c.state, c.base_z, c.wall_v);
  return (kinetic_energy(m, c.state, c.wall_v) - before) / before;
}

} // namespace

TEST(ContactSolver, NoImpactRaisesKineticEnergy) {
  // 6,120 random eccentric impacts (rod-bead, rod-rod, rod-base) for e in {0, 0.3, 1} and
  // mu in {0, 0.05, 0.5, 10}. Measured: largest relative change +2e-16 (round-off).
  std::mt19937_64 rng(7);
  double worst = -1;
  for (double e : {0.0, 0.3, 1.0})
    for (double mu : {0.0, 0.05, 0.5, 10.0})
      for (int partner = 0; partner < 3; ++partner) {
        const Model m = impact_model(mu, e, partner);
        for (int i = 0; i < 170; ++i) {
          const double change = random_impact(rng, m, partner);
          if (change > 1e-12)
            ADD_FAILURE() << "e " << e << " mu " << mu << " partner " << partner << " change "
                          << change;
          worst = std::max(worst, change);
        }
      }
  EXPECT_LE(worst, 1e-12);
}

TEST(ContactSolver, FrictionlessElasticRodPlateImpactConservesEnergy) {
  // A tilted rod touching the base with one sphere, e = 1, mu = 0: Newton's law on a single
  // frictionless contact conserves energy exactly, eccentric or not.
  std::mt19937_64 rng(11);
  const Model m = impact_model(0.0, 1.0, 2);
  for (int i = 0; i < 300; ++i)
    EXPECT_NEAR(random_impact(rng, m, 2), 0, 1e-9);
}

namespace {

// A rod with a random pose and velocities whose lowest sphere just touches a still base
// (approaching it), resolved once. Returns the impulse the base gave and the relative velocity of
// the contact point before and after, from the rod's momentum change and its rigid-body
// velocities (not from the solver's own records), and K, built here from the rod's mass and
// inertia tensor.
struct RodPlateImpact {
  Vec3 impulse, u_before, u_after;
  Mat3 k;
};

RodPlateImpact rod_on_base(std::mt19937_64& rng, const Model& m) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    State s = rodbead::testing::empty_state(m);
    s.rods.position[0] = Vec3(30, 30, 5);
    s.rods.axis[0] = random_unit(rng);
    s.rods.velocity[0] = 50 * Vec3(u(rng), u(rng), u(rng));
    s.rods.angular_velocity[0] = 100 * Vec3(u(rng), u(rng), u(rng));
    int lowest = 0;
    double bottom = 1e9;
    for (int q = 0; q < 13; ++q) {
      const double z =
          (s.rods.position[0] + m.rod.offset[q] * s.rods.axis[0]).z() - m.rod.radius[q];
      if (z < bottom) {
        bottom = z;
        lowest = q;
      }
    }
    const double base_z = bottom + 1e-7;
    const Vec3 centre = s.rods.position[0] + m.rod.offset[lowest] * s.rods.axis[0];
    const Vec3 r = Vec3(centre.x(), centre.y(), base_z) - s.rods.position[0];
    auto point_velocity = [&]() -> Vec3 {
      return s.rods.velocity[0] + s.rods.angular_velocity[0].cross(r);
    };
    const Vec3 before = point_velocity();
    if (before.z() >= 0)
      continue; // separating: nothing to resolve
    const Vec3 v0 = s.rods.velocity[0];
    const Mat3 rx = (Mat3() << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0).finished();
    const Vec3 a = s.rods.axis[0];
    const Mat3 inertia = m.rod.inertia_perp * Mat3::Identity() +
                         (m.rod.inertia_axis - m.rod.inertia_perp) * a * a.transpose();
    const Mat3 k = Mat3::Identity() / m.rod.mass - rx * inertia.inverse() * rx;
    resolve(m, s, base_z, 0);
    return {m.rod.mass * (s.rods.velocity[0] - v0), before, point_velocity(), k};
  }
}

} // namespace

TEST(ContactSolver, RodsLoneEccentricContactObeysCoulombsLawExactly) {
  // A rod touching the base with one off-centre sphere: its contact is alone in its island and
  // solved exactly (contact_solver.cpp). For e = 0, whatever the pose, the impulse P must act at
  // the contact point (the change of the contact velocity is K P), lie in the Coulomb cone
  // (P_n >= 0, |P_t| <= mu P_n) and leave u_n' = 0; a sticking contact (|P_t| < mu P_n) ends at
  // rest, a sliding one with its friction exactly opposite to its final slip (maximal
  // dissipation). Tolerances are round-off: K P to 1e-9 relative (K is built here independently,
  // with the inverse of the inertia tensor), velocities to 1e-9 of the impact speed, the
  // alignment to 1e-9. (Before the exact solve, Gauss-Seidel with its energy line search could
  // stall: 30 of these 600 impacts ended sliding at up to 3 mm/s while "sticking", one still
  // approaching at 0.29 mm/s, seven separating faster than the cone relaxation's mu |u_t'|.)
  std::mt19937_64 rng(23);
  int sticking = 0, sliding = 0;
  for (double mu : {0.05, 0.5, 10.0}) {
    const Model m = impact_model(mu, 0.0, 2);
    for (int i = 0; i < 200; ++i) {
      const RodPlateImpact impact = rod_on_base(rng, m);
      const Vec3 change = impact.u_after - impact.u_before;
      const double scale = impact.u_before.norm();
      EXPECT_NEAR((change - impact.k * impact.impulse).norm(), 0, 1e-9 * change.norm());
      const double pn = impact.impulse.z();
      const Eigen::Vector2d pt(impact.impulse.x(), impact.impulse.y());
      const Eigen::Vector2d ut(impact.u_after.x(), impact.u_after.y());
      EXPECT_GT(pn, 0);
      EXPECT_NEAR(impact.u_after.z(), 0, 1e-9 * scale) << "mu " << mu;
      EXPECT_LE(pt.norm(), mu * pn * (1 + 1e-9));
      if (pt.norm() < mu * pn * (1 - 1e-9)) {
        ++sticking;
        EXPECT_NEAR(ut.norm(), 0, 1e-9 * scale) << "mu " << mu;
      } else {
        ++sliding;
        EXPECT_NEAR(ut.normalized().dot(pt.normalized()), -1, 1e-9) << "mu " << mu;
      }
    }
  }
  // Both regimes are exercised (measured: 196 sticking, 404 sliding).
  EXPECT_GT(sticking, 100);
  EXPECT_GT(sliding, 100);
}

TEST(ContactSolver, RodsLoneFrictionlessContactFollowsNewtonsLaw) {
  // e = 0.3, mu = 0: a single frictionless contact cannot gain energy, so Newton's law holds
  // exactly however eccentric the contact: u_n' = e u_n^-, and the tangential velocity changes
  // only through K's coupling (the test above checks K P).
  std::mt19937_64 rng(29);
  const Model m = impact_model(0.0, 0.3, 2);
  for (int i = 0; i < 300; ++i) {
    const RodPlateImpact impact = rod_on_base(rng, m);
    const double approach = -impact.u_before.z();
    if (approach <= m.restitution_threshold)
      continue;
    EXPECT_NEAR(impact.u_after.z(), 0.3 * approach, 1e-9 * impact.u_before.norm());
    EXPECT_NEAR(std::hypot(impact.impulse.x(), impact.impulse.y()), 0, 1e-12 * impact.impulse.z());
  }
}

namespace {

// Whether two vectors hold the same bits (EXPECT_EQ would take -0 for +0).
bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// What one resolution of a contact list gives: the state, the report, the approach speeds (read
// by the plate noise), the rebounds, the projection's remaining overlap, and how many contacts
// went to the general path.
struct Resolution {
  State state;
  SolveReport report;
  std::vector<double> approach;
  std::vector<Contact> contacts;
  double overlap;
  std::size_t general;
};

Resolution resolve_in_order(const Model& m, const State& start, const std::vector<Contact>& found,
                            const ContactOrder& order, double base_z, double wall_v) {
  Resolution r{start, {}, {}, found, 0, 0};
  SolverWorkspace ws;
  ProjectionWorkspace projection;
  r.report = solve_contacts(m, r.state, r.contacts, order, {r.state.time, wall_v}, ws);
  r.approach = ws.approach_speed;
  r.general = ws.constraints.size();
  r.overlap =
      project_overlaps(m, r.state, r.contacts, order, base_z, 1e3, m.position_sweeps, projection);
  return r;
}

} // namespace

TEST(ContactSolver, IsolatedRodContactsTakeTheGeneralPathsResultBitwise) {
  // A contact whose bodies touch nothing else, with a rod and without a restitution phase, is
  // solved and projected on its own (contact_solver.cpp's solve_lone_rod_contact,
  // overlap_projection.cpp's project_lone_rod_contact) rather than as an island of one contact in
  // the general path. The operations are the same, so everything must be bitwise the same: the
  // velocities, positions and axes, the solve's report, the approach speed the noise reads, the
  // rebound and the projection's remaining overlap. Random rod-bead and rod-rod contacts 1e-7 mm
  // deep, rod-base 1e-3 mm, with e = 0 and mu in {0, 0.03, 10} (sliding and sticking); those
  // where the pair's sphere also overlaps a neighbour of the rod's sphere are not isolated and
  // left out. (Checked to fail: the fast path solving its contact twice, 49 differences. Not
  // covered here or below: a late impact whose corrected approach falls below the restitution
  // threshold, the only case with a rebound on this path. Lateral walls and other islands beside
  // it: the next test.)
  std::mt19937_64 rng(31);
  int isolated = 0;
  for (double mu : {0.0, 0.03, 10.0})
    for (int partner = 0; partner < 3; ++partner) {
      const Model m = impact_model(mu, 0.0, partner);
      for (int i = 0; i < 50; ++i) {
        RandomContact start = random_contact(rng, m, partner);
        if (partner == 2)
          start.base_z += 1e-3; // 1 um deep: the projection needs more than one sweep
        const FoundContacts contacts = find_once(m, start.state, start.base_z);
        const std::vector<Contact>& found = contacts.contacts;
        const ContactOrder& order = contacts.order;
        if (found.size() != 1)
          continue; // a sphere of a pair overlapping two of a rod's: no isolated contact
        ASSERT_EQ(order.isolated, 1u);
        ++isolated;
        ContactOrder general = order;
        general.isolated = 0;
        const Resolution a =
            resolve_in_order(m, start.state, found, order, start.base_z, start.wall_v);
        const Resolution b =
            resolve_in_order(m, start.state, found, general, start.base_z, start.wall_v);
        EXPECT_EQ(a.general, 0u); // the fast path took it
        EXPECT_EQ(b.general, 1u);
        const State &x = a.state, &y = b.state;
        for (std::size_t r = 0; r < x.rods.size(); ++r) {
          EXPECT_TRUE(same_bits(x.rods.position[r], y.rods.position[r]));
          EXPECT_TRUE(same_bits(x.rods.axis[r], y.rods.axis[r]));
          EXPECT_TRUE(same_bits(x.rods.velocity[r], y.rods.velocity[r]));
          EXPECT_TRUE(same_bits(x.rods.angular_velocity[r], y.rods.angular_velocity[r]));
        }
        for (std::size_t k = 0; k < x.beads.size(); ++k) {
          EXPECT_TRUE(same_bits(x.beads.position[k], y.beads.position[k]));
          EXPECT_TRUE(same_bits(x.beads.velocity[k], y.beads.velocity[k]));
          EXPECT_TRUE(same_bits(x.beads.angular_velocity[k], y.beads.angular_velocity[k]));
        }
        EXPECT_EQ(a.report.sweeps, b.report.sweeps);
        EXPECT_EQ(a.report.unresolved, b.report.unresolved);
        EXPECT_EQ(a.report.energy_clamps, b.report.energy_clamps);
        EXPECT_EQ(a.report.coulomb_fallbacks, b.report.coulomb_fallbacks);
        EXPECT_TRUE(same_bits(a.approach[0], b.approach[0]));
        EXPECT_TRUE(same_bits(a.contacts[0].rebound, b.contacts[0].rebound));
        EXPECT_TRUE(same_bits(a.overlap, b.overlap));
      }
    }
  EXPECT_GE(isolated, 150) << isolated; // of 450 (measured: 193)
}

TEST(ContactSolver, IsolatedRodContactsBesideAnImpactIslandAndOnAWallAreBitwise) {
  // The same comparison in one scene with two isolated rod contacts, one on the base and one on
  // a circular lateral wall (e = 0 for both, so no restitution phase), beside an island of two
  // beads, one on the base, hit by the other (e = 0.3: a restitution phase, so the energy guard
  // runs over the island's bodies): taking the rods' contacts off the workspace must change
  // nothing, the beads' island included. 20 random sets of velocities. (Checked to fail: the
  // fast path solving its contact twice, 6 differences.)
  const Model m = model_with({{"rods", {{"count", 2}}},
                              {"beads", {{"count", 2}}},
                              {"box", {{"L", 4}}},
                              {"boundary", {{"type", "circle"}}},
                              {"plates", {{"lid", false}, {"amplitude", 0.0}}},
                              {"gravity", 0},
                              {"materials",
                               {{"particle_particle", {{"mu", 0.05}, {"e", 0.3}}},
                                {"rod_plate", {{"mu", 0.03}, {"e", 0.0}}},
                                {"rod_boundary", {{"mu", 0.01}, {"e", 0.0}}},
                                {"bead_wall", {{"mu", 0.01}, {"e", 0.3}}}}}});
  const double centre = 0.5 * m.box_length, base_z = 0;
  const std::size_t head = m.rod.radius.size() - 1;
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 20; ++i) {
    State s = rodbead::testing::empty_state(m);
    // Rod 0 lies on the base, its lowest (tail) sphere 1e-3 mm deep, its head 0.1 mm up.
    const Vec3 axis0 = Vec3(1, 0.2 * u(rng), 0.05).normalized();
    s.rods.axis[0] = axis0;
    const double tail_z = m.rod.radius[0] - 1e-3;
    s.rods.position[0] = Vec3(centre, centre - 3, tail_z) - m.rod.offset[0] * axis0;
    s.rods.velocity[0] = Vec3(5 * u(rng), 5 * u(rng), -1 - u(rng));
    s.rods.angular_velocity[0] = 20 * Vec3(u(rng), u(rng), u(rng));
    // Rod 1 along +x through the centre, higher up, its head sphere 1e-4 mm into the outer wall.
    const Vec3 axis1(1, 0, 0);
    s.rods.axis[1] = axis1;
    const double head_x = centre + m.boundary_outer_radius - m.rod.radius[head] + 1e-4;
    s.rods.position[1] = Vec3(head_x - m.rod.offset[head], centre, 3);
    s.rods.velocity[1] = Vec3(3 + u(rng), u(rng), u(rng));
    s.rods.angular_velocity[1] = 20 * Vec3(u(rng), u(rng), u(rng));
    // Bead 0 on the base, bead 1 hitting it from above and the side.
    const double r = m.bead_radius;
    s.beads.position[0] = Vec3(centre - 4, centre, r - 1e-6);
    const double rise = 0.3, reach = std::sqrt(4 * r * r - rise * rise) - 1e-6;
    s.beads.position[1] = s.beads.position[0] + Vec3(reach, 0, rise);
    s.beads.velocity[0] = Vec3(u(rng), u(rng), -1);
    s.beads.velocity[1] = Vec3(-20 + u(rng), u(rng), -5 + u(rng));
    s.beads.angular_velocity[1] = 50 * Vec3(u(rng), u(rng), u(rng));
    const FoundContacts contacts = find_once(m, s, base_z);
    const std::vector<Contact>& found = contacts.contacts;
    const ContactOrder& order = contacts.order;
    ASSERT_EQ(found.size(), 4u); // rod-base, rod-wall, bead-base, bead-bead
    ASSERT_EQ(order.isolated, 2u);
    ContactOrder general = order;
    general.isolated = 0;
    const Resolution a = resolve_in_order(m, s, found, order, base_z, 0);
    const Resolution b = resolve_in_order(m, s, found, general, base_z, 0);
    EXPECT_EQ(a.general, 2u); // the beads' island
    EXPECT_EQ(b.general, 4u);
    EXPECT_GT(a.report.sweeps, 2); // the beads' island needed sweeps and a restitution phase
    const State &x = a.state, &y = b.state;
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_TRUE(same_bits(x.rods.position[k], y.rods.position[k])) << i;
      EXPECT_TRUE(same_bits(x.rods.axis[k], y.rods.axis[k])) << i;
      EXPECT_TRUE(same_bits(x.rods.velocity[k], y.rods.velocity[k])) << i;
      EXPECT_TRUE(same_bits(x.rods.angular_velocity[k], y.rods.angular_velocity[k])) << i;
      EXPECT_TRUE(same_bits(x.beads.position[k], y.beads.position[k])) << i;
      EXPECT_TRUE(same_bits(x.beads.velocity[k], y.beads.velocity[k])) << i;
      EXPECT_TRUE(same_bits(x.beads.angular_velocity[k], y.beads.angular_velocity[k])) << i;
    }
    EXPECT_EQ(a.report.sweeps, b.report.sweeps);
    EXPECT_EQ(a.report.unresolved, b.report.unresolved);
    EXPECT_EQ(a.report.energy_clamps, b.report.energy_clamps);
    for (std::size_t c = 0; c < found.size(); ++c) {
      EXPECT_TRUE(same_bits(a.approach[c], b.approach[c]));
      EXPECT_TRUE(same_bits(a.contacts[c].rebound, b.contacts[c].rebound));
    }
    EXPECT_TRUE(same_bits(a.overlap, b.overlap));
  }
}
