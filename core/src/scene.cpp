// Scene validation: a table of every key (path, type, default, range, unit, meaning) drives the
// check of the user's JSON and the filling-in of defaults, so that the schema, the defaults and
// the documentation (scene_schema_markdown) are one list.
#include "rodbead/scene.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

namespace rodbead {
namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Kind { number, integer, boolean, text, numbers, integers };

struct Key {
  const char* path; // JSON pointer
  Kind kind;
  json fallback;                    // default; null = no default (optional key)
  double min, max;                  // allowed range for numbers and array elements
  bool min_open;                    // true: min itself is not allowed
  std::vector<std::string> choices; // allowed strings
  const char* unit;
  const char* meaning;
};

const std::vector<Key>& schema() {
  static const std::vector<Key> keys = {
      {"/box/L",
       Kind::number,
       14.0,
       2,
       1000,
       false,
       {},
       "rod lengths",
       "side of the square box, periodic in x and y"},
      {"/rods/count",
       Kind::integer,
       nullptr,
       0,
       1e7,
       false,
       {},
       "1",
       "number of rods (give count or area_fraction)"},
      {"/rods/area_fraction",
       Kind::number,
       0.11,
       0,
       0.9,
       false,
       {},
       "1",
       "Phi_r = N_r A_rod / area, A_rod the rod's projected area"},
      {"/beads/count",
       Kind::integer,
       nullptr,
       0,
       1e8,
       false,
       {},
       "1",
       "number of beads (give count or area_fraction)"},
      {"/beads/area_fraction",
       Kind::number,
       0.60,
       0,
       0.85,
       false,
       {},
       "1",
       "Phi_b = N_b pi r_b^2 / area"},
      {"/rod/length", Kind::number, 4.5, 0.1, 100, false, {}, "mm", "tail end to head end"},
      {"/rod/sphere_counts",
       Kind::integers,
       json::array({7, 3, 3}),
       1,
       1000,
       false,
       {},
       "1",
       "spheres per section, tail first"},
      {"/rod/sphere_diameters",
       Kind::numbers,
       json::array({1.1, 0.88, 0.72}),
       0,
       100,
       true,
       {},
       "mm",
       "sphere diameter of each section, tail first"},
      {"/rod/density", Kind::number, 8.7, 0, 100, true, {}, "g/cm^3", "brass"},
      {"/bead/diameter", Kind::number, 0.8, 0, 100, true, {}, "mm", "bead diameter"},
      {"/bead/density", Kind::number, 2.7, 0, 100, true, {}, "g/cm^3", "aluminium"},
      {"/plates/gap",
       Kind::number,
       1.2,
       0,
       1000,
       true,
       {},
       "mm",
       "w: lid height above the base; must exceed every sphere diameter"},
      {"/plates/frequency", Kind::number, 200.0, 0, 1e5, true, {}, "Hz", "f"},
      {"/plates/amplitude",
       Kind::number,
       0.04,
       0,
       10,
       false,
       {},
       "mm",
       "a0: base at a0 cos(2 pi f t) + a0"},
      {"/plates/lid", Kind::boolean, true, 0, 0, false, {}, "", "lid present"},
      {"/gravity", Kind::number, 9810.0, 0, 1e7, false, {}, "mm/s^2", "g, along -z"},
      {"/materials/particle_particle/mu", Kind::number, 0.05, 0, 100, false, {}, "1", "Table 1"},
      {"/materials/particle_particle/e", Kind::number, 0.3, 0, 1, false, {}, "1", "Table 1"},
      {"/materials/rod_plate/mu", Kind::number, 0.03, 0, 100, false, {}, "1", "rod-base/lid"},
      {"/materials/rod_plate/e", Kind::number, 0.1, 0, 1, false, {}, "1", "rod-base/lid"},
      {"/materials/rod_boundary/mu", Kind::number, 0.01, 0, 100, false, {}, "1", "rod-side wall"},
      {"/materials/rod_boundary/e", Kind::number, 0.3, 0, 1, false, {}, "1", "rod-side wall"},
      {"/materials/bead_wall/mu",
       Kind::number,
       0.01,
       0,
       100,
       false,
       {},
       "1",
       "bead-base, lid or side wall"},
      {"/materials/bead_wall/e",
       Kind::number,
       0.3,
       0,
       1,
       false,
       {},
       "1",
       "bead-base, lid or side wall"},
      {"/noise/eps",
       Kind::number,
       0.015,
       0,
       1e3,
       false,
       {},
       "1/mm",
       "omega_z = eps v_rel eta at each rod-plate impact"},
      {"/noise/mode",
       Kind::text,
       "set",
       0,
       0,
       false,
       {"set", "add"},
       "",
       "the kick sets omega_z or is added to it"},
      {"/boundary/type",
       Kind::text,
       "none",
       0,
       0,
       false,
       {"none", "circle", "annulus"},
       "",
       "lateral boundary; none = periodic box"},
      {"/boundary/outer_diameter",
       Kind::number,
       nullptr,
       0,
       1e5,
       true,
       {},
       "mm",
       "circle/annulus outer wall (default: the box side)"},
      {"/boundary/inner_diameter",
       Kind::number,
       50.0,
       0,
       1e5,
       true,
       {},
       "mm",
       "annulus inner disk (the experiment's 5 cm)"},
      {"/initial/type",
       Kind::text,
       "random",
       0,
       0,
       false,
       {"random", "aligned"},
       "",
       "random isotropic non-overlapping, or every rod along +x; all at rest"},
      {"/time/dt",
       Kind::number,
       nullptr,
       0,
       1e-4,
       true,
       {},
       "s",
       "time step (default with rods: 4e-6 with late_impacts = time_of_impact, else 2.5e-6; 5e-6 "
       "without rods; docs/ACCURACY.md)"},
      {"/time/duration", Kind::number, 1.0, 0, 1e7, true, {}, "s", "simulated time"},
      {"/time/output_interval",
       Kind::number,
       0.01,
       0,
       1e7,
       true,
       {},
       "s",
       "time between frames; a multiple of dt"},
      {"/solver/max_sweeps",
       Kind::integer,
       200,
       1,
       1e5,
       false,
       {},
       "1",
       "cap on Gauss-Seidel sweeps per island per phase per step (docs/ACCURACY.md (iv l))"},
      {"/solver/position_sweeps",
       Kind::integer,
       20,
       0,
       1000,
       false,
       {},
       "1",
       "cap on overlap-projection sweeps per step"},
      {"/solver/velocity_tolerance",
       Kind::number,
       1e-6,
       0,
       10,
       true,
       {},
       "mm/s",
       "a contact approaching slower than this counts as resolved"},
      {"/solver/restitution_threshold",
       Kind::number,
       nullptr,
       0,
       50,
       false,
       {},
       "mm/s",
       "impacts slower than this are perfectly inelastic (default: 2 (1+Gamma) g max(dt, 5 us))"},
      {"/solver/neighbour_skin", Kind::number, 0.2, 0, 10, true, {}, "mm", "Verlet-list skin"},
      {"/solver/late_impacts",
       Kind::text,
       nullptr,
       0,
       0,
       false,
       {"end_of_step", "first_order", "time_of_impact"},
       "",
       "a plate impact found at the end of its step is solved then, as it happened to first "
       "order, or (a rod touching only the plates) at its root-found time (default: "
       "time_of_impact; first_order with rod_plate_contact = soft; docs/physics.md)"},
      {"/solver/rod_plate_substeps",
       Kind::integer,
       1,
       1,
       64,
       false,
       {},
       "1",
       "with late_impacts = time_of_impact: the resting contacts of a rod touching only the plates "
       "solved at this many sub-steps of each step (docs/physics.md)"},
      {"/solver/rod_plate_window",
       Kind::number,
       0.0,
       0,
       1e-3,
       false,
       {},
       "s",
       "a plate that a rod sphere penetrates also takes the rod's spheres that would reach it "
       "within this time, as touching now (docs/physics.md)"},
      {"/solver/rod_plate_contact",
       Kind::text,
       "impulse",
       0,
       0,
       false,
       {"impulse", "soft"},
       "",
       "rod-plate contacts as instantaneous impulses, or as a spring-dashpot of duration "
       "/solver/rod_plate_contact_time with the rod-plate e and mu (docs/physics.md)"},
      {"/solver/rod_plate_contact_time",
       Kind::number,
       2e-5,
       1e-7,
       1e-3,
       false,
       {},
       "s",
       "with rod_plate_contact = soft: how long a rod-plate contact lasts"},
      {"/solver/rod_plate_contact_substeps",
       Kind::integer,
       50,
       4,
       10000,
       false,
       {},
       "1",
       "with rod_plate_contact = soft: sub-steps per contact time, at least"},
      {"/solver/rod_plate_contact_passes",
       Kind::integer,
       1,
       0,
       10,
       false,
       {},
       "1",
       "with rod_plate_contact = soft: Newton passes predicting the velocities of the "
       "velocity-dependent forces at each sub-step (docs/physics.md)"},
      {"/seed", Kind::integer, 1, 0, 9.2e18, false, {}, "1", "random seed"},
  };
  return keys;
}

const Key* find_key(const std::string& path) {
  for (const auto& key : schema())
    if (path == key.path)
      return &key;
  return nullptr;
}

bool has_prefix(const std::string& path) {
  for (const auto& key : schema())
    if (std::string(key.path).rfind(path + "/", 0) == 0)
      return true;
  return false;
}

std::string range_text(const Key& key) {
  std::ostringstream out;
  if (!key.choices.empty()) {
    out << "one of";
    for (const auto& c : key.choices)
      out << " \"" << c << "\"";
    return out.str();
  }
  if (key.kind == Kind::boolean)
    return "true or false";
  out << (key.min_open ? "(" : "[") << key.min << ", " << key.max << "]";
  if (*key.unit)
    out << " " << key.unit;
  return out.str();
}

[[noreturn]] void fail(const std::string& source, const std::string& path,
                       const std::string& what) {
  throw SceneError(source + ": " + path + ": " + what);
}

void check_number(const std::string& source, const std::string& path, const Key& key, const json& v,
                  bool integer) {
  if (!v.is_number() || (integer && !v.is_number_integer()))
    fail(source, path,
         std::string("expected ") + (integer ? "an integer" : "a number") + ", got " + v.dump() +
             "; allowed " + range_text(key));
  const double x = v.get<double>();
  const bool low = key.min_open ? x <= key.min : x < key.min;
  if (!std::isfinite(x) || low || x > key.max)
    fail(source, path, v.dump() + " is out of range; allowed " + range_text(key));
}

void check_value(const std::string& source, const std::string& path, const Key& key,
                 const json& v) {
  switch (key.kind) {
  case Kind::number:
    return check_number(source, path, key, v, false);
  case Kind::integer:
    return check_number(source, path, key, v, true);
  case Kind::boolean:
    if (!v.is_boolean())
      fail(source, path, "expected true or false, got " + v.dump());
    return;
  case Kind::text:
    if (!v.is_string())
      fail(source, path, "expected a string, got " + v.dump());
    for (const auto& c : key.choices)
      if (v.get<std::string>() == c)
        return;
    fail(source, path, v.dump() + " is not allowed; allowed " + range_text(key));
  case Kind::numbers:
  case Kind::integers:
    if (!v.is_array() || v.empty())
      fail(source, path, "expected a non-empty array, got " + v.dump());
    for (std::size_t i = 0; i < v.size(); ++i)
      check_number(source, path + "/" + std::to_string(i), key, v[i], key.kind == Kind::integers);
  }
}

// Walks the user's JSON: every leaf must be a schema key of the right type and range.
void check_tree(const std::string& source, const json& node, const std::string& path) {
  if (!node.is_object())
    fail(source, path.empty() ? "/" : path, "expected an object");
  for (const auto& [name, value] : node.items()) {
    const std::string child = path + "/" + name;
    if (const Key* key = find_key(child)) {
      check_value(source, child, *key, value);
    } else if (has_prefix(child)) {
      check_tree(source, value, child);
    } else {
      fail(source, child, "unknown key (see docs/scene.md for the allowed keys)");
    }
  }
}

json with_defaults(const json& user) {
  json full = user;
  for (const auto& key : schema()) {
    const json::json_pointer ptr(key.path);
    if (!full.contains(ptr) && !key.fallback.is_null())
      full[ptr] = key.fallback;
  }
  // count and area_fraction are alternatives: an explicit count wins over the default fraction.
  for (const char* species : {"/rods", "/beads"}) {
    const json::json_pointer count(std::string(species) + "/count");
    const json::json_pointer fraction(std::string(species) + "/area_fraction");
    if (user.contains(count))
      full[json::json_pointer(species)].erase("area_fraction");
    (void)fraction;
  }
  return full;
}

double num(const json& scene, const char* path) {
  return scene.at(json::json_pointer(path)).get<double>();
}

Material material(const json& scene, const std::string& name) {
  return {num(scene, ("/materials/" + name + "/mu").c_str()),
          num(scene, ("/materials/" + name + "/e").c_str())};
}

RodSpheres rod_spheres(const json& scene, const std::string& source) {
  const auto counts = scene.at("rod").at("sphere_counts").get<std::vector<int>>();
  const auto diameters = scene.at("rod").at("sphere_diameters").get<std::vector<double>>();
  if (counts.size() != diameters.size())
    fail(source, "/rod/sphere_counts",
         "has " + std::to_string(counts.size()) + " sections but /rod/sphere_diameters has " +
             std::to_string(diameters.size()));
  RodSpheres spheres{num(scene, "/rod/length"), {}};
  for (std::size_t s = 0; s < counts.size(); ++s)
    spheres.radius.insert(spheres.radius.end(), counts[s], diameters[s] / 2);
  if (spheres.radius.size() < 2)
    fail(source, "/rod/sphere_counts", "a rod needs at least two spheres");
  if (spheres.radius.front() + spheres.radius.back() >= spheres.length)
    fail(source, "/rod/length", "shorter than its two end spheres");
  return spheres;
}

// Area available to particles: the box, or the region inside the lateral boundary.
double domain_area(const Model& m) {
  const double pi = std::numbers::pi;
  switch (m.boundary) {
  case LateralBoundary::none:
    return m.box_length * m.box_length;
  case LateralBoundary::circle:
    return pi * m.boundary_outer_radius * m.boundary_outer_radius;
  case LateralBoundary::annulus:
    return pi * (m.boundary_outer_radius * m.boundary_outer_radius -
                 m.boundary_inner_radius * m.boundary_inner_radius);
  }
  return 0;
}

std::size_t species_count(const json& scene, const char* species, double area_each, double domain) {
  const json& node = scene.at(species);
  if (node.contains("count"))
    return node.at("count").get<std::size_t>();
  return std::size_t(std::llround(node.at("area_fraction").get<double>() * domain / area_each));
}

void set_geometry(Model& m, const json& scene, const std::string& source) {
  m.rod = make_rod_geometry(rod_spheres(scene, source), num(scene, "/rod/density"));
  m.box_length = num(scene, "/box/L") * m.rod.length;
  m.gap = num(scene, "/plates/gap");
  m.frequency = num(scene, "/plates/frequency");
  m.amplitude = num(scene, "/plates/amplitude");
  m.lid = scene.at("plates").at("lid").get<bool>();
  m.gravity = num(scene, "/gravity");
  m.bead_radius = num(scene, "/bead/diameter") / 2;
  m.bead_mass =
      num(scene, "/bead/density") * 4.0 / 3.0 * std::numbers::pi * std::pow(m.bead_radius, 3);
  m.bead_inertia = 0.4 * m.bead_mass * m.bead_radius * m.bead_radius;
  m.bead_inverse_mass = 1 / m.bead_mass;
  m.bead_inverse_inertia = 1 / m.bead_inertia;
}

void set_boundary(Model& m, const json& scene, const std::string& source) {
  const auto type = scene.at("boundary").at("type").get<std::string>();
  m.boundary = type == "circle"    ? LateralBoundary::circle
               : type == "annulus" ? LateralBoundary::annulus
                                   : LateralBoundary::none;
  const json& b = scene.at("boundary");
  m.boundary_outer_radius =
      (b.contains("outer_diameter") ? b.at("outer_diameter").get<double>() : m.box_length) / 2;
  m.boundary_inner_radius =
      m.boundary == LateralBoundary::annulus ? b.at("inner_diameter").get<double>() / 2 : 0;
  if (m.boundary != LateralBoundary::none && 2 * m.boundary_outer_radius > m.box_length)
    fail(source, "/boundary/outer_diameter",
         "exceeds the box side " + std::to_string(m.box_length) + " mm");
  if (m.boundary == LateralBoundary::annulus &&
      m.boundary_inner_radius + 2 * m.rod.length >= m.boundary_outer_radius)
    fail(source, "/boundary/inner_diameter", "leaves no room inside the outer wall");
}

void set_species(Model& m, const json& scene, const std::string& source) {
  const double domain = domain_area(m);
  m.rod_count = species_count(scene, "rods", m.rod.projected_area, domain);
  const double bead_area = std::numbers::pi * m.bead_radius * m.bead_radius;
  m.bead_count = species_count(scene, "beads", bead_area, domain);
  const double covered = m.rod_count * m.rod.projected_area + m.bead_count * bead_area;
  if (covered > 0.85 * domain) {
    // Name the species that covers more: that is the key to lower.
    const bool beads = m.bead_count * bead_area > m.rod_count * m.rod.projected_area;
    const char* species = beads ? "beads" : "rods";
    const bool by_count = scene.at(species).contains("count");
    fail(source, std::string("/") + species + (by_count ? "/count" : "/area_fraction"),
         "rods and beads cover " + std::to_string(covered / domain) +
             " of the area; at most 0.85 fit between the plates");
  }
  const double largest = 2 * m.max_sphere_radius();
  if (m.gap <= largest)
    fail(source, "/plates/gap",
         std::to_string(m.gap) + " mm is not larger than the largest sphere diameter " +
             std::to_string(largest) + " mm");
  if (m.periodic() && m.box_length < 3 * (m.rod.length + 1))
    fail(source, "/box/L",
         "box too small for the periodic neighbour search; allowed >= " +
             std::to_string(3 * (m.rod.length + 1) / m.rod.length));
}

// The default time step is the largest that docs/ACCURACY.md's criterion (every observable within
// two standard errors of its converged value) justifies for what the scene contains: with the
// rods' plate impacts solved at their own time (late_impacts = time_of_impact, the default) the
// rods pass at 4 us ((iv n); at 5 us their <|v_xy|> is 0.22 % low, 2.7 s.e., (iv m)), with the
// soft rod-plate contact at 2.5 us ((iv l)), with first_order only at 0.625 us ((iv l); its
// default stays 2.5 us, a cost choice that the caveat below names). Beads alone pass from 20 us
// down, and keep 5 us, the largest step at which the restitution threshold below is the model's
// and not the step's.
constexpr double kInTimeRodStep = 4e-6;             // s
constexpr double kRodStep = 2.5e-6;                 // s: soft, first_order, end_of_step
constexpr double kBeadStep = 5e-6;                  // s
constexpr double kFirstOrderRodValidated = 6.25e-7; // s
// s: the sub-step (time.dt / solver.rod_plate_substeps) at and below which one rod alone, its
// impacts in time, has the long-time state of every finer step ((iv g))
constexpr double kLoneRodSubstepResolved = 6.25e-7;
constexpr double kThresholdStep = 5e-6; // s

void set_stepping(Model& m, const json& scene, const std::string& source) {
  const bool soft = scene.at("solver").at("rod_plate_contact") == "soft";
  const json::json_pointer dt("/time/dt"), late("/solver/late_impacts");
  const std::string late_impacts = scene.contains(late) ? scene.at(late).get<std::string>()
                                   : soft               ? "first_order"
                                                        : "time_of_impact";
  m.scene[late] = late_impacts;
  m.late_impacts = late_impacts == "end_of_step"   ? LateImpacts::end_of_step
                   : late_impacts == "first_order" ? LateImpacts::first_order
                                                   : LateImpacts::time_of_impact;
  const double rod_step = m.late_impacts == LateImpacts::time_of_impact ? kInTimeRodStep : kRodStep;
  m.dt = scene.contains(dt) ? scene.at(dt).get<double>() : m.rod_count ? rod_step : kBeadStep;
  m.scene[dt] = m.dt;
  m.duration = num(scene, "/time/duration");
  m.output_interval = num(scene, "/time/output_interval");
  const double ratio = m.output_interval / m.dt;
  m.steps_per_frame = std::llround(ratio);
  if (m.steps_per_frame < 1 || std::abs(ratio - m.steps_per_frame) > 1e-6 * ratio)
    fail(source, "/time/output_interval", "must be a positive multiple of /time/dt");
  const double frames = m.duration / m.output_interval;
  m.total_frames = std::llround(frames);
  if (m.total_frames < 1 || std::abs(frames - m.total_frames) > 1e-6 * frames)
    fail(source, "/time/duration", "must be a positive multiple of /time/output_interval");
  m.max_sweeps = scene.at("solver").at("max_sweeps").get<int>();
  m.position_sweeps = scene.at("solver").at("position_sweeps").get<int>();
  m.velocity_tolerance = num(scene, "/solver/velocity_tolerance");
  m.neighbour_skin = num(scene, "/solver/neighbour_skin");
  m.rod_plate_substeps = scene.at("solver").at("rod_plate_substeps").get<int>();
  m.rod_plate_window = num(scene, "/solver/rod_plate_window");
  m.rod_plate_contact = soft ? RodPlateContact::soft : RodPlateContact::impulse;
  m.rod_plate_contact_time = num(scene, "/solver/rod_plate_contact_time");
  m.rod_plate_contact_substeps = scene.at("solver").at("rod_plate_contact_substeps").get<int>();
  m.rod_plate_contact_passes = scene.at("solver").at("rod_plate_contact_passes").get<int>();
  // A soft contact shorter than a step could begin and end between the steps' ends, where the
  // narrow phase looks; an eccentric contact lasts about sqrt(m_k / M) T, down to 0.65 T for the
  // paper's rod, so T must be at least 2 dt.
  if (m.rod_plate_contact == RodPlateContact::soft &&
      m.rod_plate_contact_time < 2 * m.dt * (1 - 1e-9))
    fail(source, "/solver/rod_plate_contact_time",
         "must be at least 2 /time/dt (" + std::to_string(2 * m.dt) +
             " s) with /solver/rod_plate_contact = \"soft\"");
  if (m.rod_plate_contact == RodPlateContact::soft &&
      (m.late_impacts == LateImpacts::time_of_impact || m.rod_plate_window > 0))
    fail(source, "/solver/rod_plate_contact",
         "\"soft\" resolves rod-plate contacts in time itself; allowed with /solver/late_impacts "
         "other than \"time_of_impact\" and /solver/rod_plate_window = 0 only");
  if (m.rod_plate_window > 0 && m.late_impacts == LateImpacts::time_of_impact)
    fail(source, "/solver/rod_plate_window",
         "a landing window needs /solver/late_impacts other than \"time_of_impact\", which "
         "redoes a rod's landings in time without it; allowed 0 with \"time_of_impact\"");
  if (m.rod_plate_substeps > 1 && m.late_impacts != LateImpacts::time_of_impact)
    fail(source, "/solver/rod_plate_substeps",
         "sub-steps need /solver/late_impacts = \"time_of_impact\"; allowed 1 otherwise");
  // A resting contact builds up at most (g + peak plate acceleration) dt of approach speed per
  // step; twice that separates resting contact from real impacts (tens of mm/s). Below
  // kThresholdStep the threshold stays that of kThresholdStep: it is part of the model (which
  // impacts restitute and which give the rods their noise kicks, docs/scene.md), and a threshold
  // shrinking with dt changed the model with the step (docs/ACCURACY.md).
  const json& solver = scene.at("solver");
  m.restitution_threshold =
      solver.contains("restitution_threshold")
          ? solver.at("restitution_threshold").get<double>()
          : 2 * (m.gravity + m.amplitude * m.omega() * m.omega()) * std::max(m.dt, kThresholdStep);
}

} // namespace

void apply_overrides(json& scene, const std::vector<std::string>& overrides) {
  for (const auto& item : overrides) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw SceneError("--set " + item + ": expected dotted.key=value");
    std::string path = "/";
    path.append(item, 0, eq);
    for (auto& c : path)
      if (c == '.')
        c = '/';
    const std::string text = item.substr(eq + 1);
    json value = json::parse(text, nullptr, false);
    if (value.is_discarded())
      value = text;
    scene[json::json_pointer(path)] = value;
  }
}

Model build_model(const json& scene, const std::string& source) {
  check_tree(source, scene, "");
  const json full = with_defaults(scene);
  for (const char* species : {"rods", "beads"})
    if (scene.contains(species) && scene[species].contains("count") &&
        scene[species].contains("area_fraction"))
      fail(source, std::string("/") + species, "give count or area_fraction, not both");
  Model m;
  m.scene = full;
  set_geometry(m, full, source);
  set_boundary(m, full, source);
  set_species(m, full, source);
  m.particle_particle = material(full, "particle_particle");
  m.rod_plate = material(full, "rod_plate");
  m.rod_boundary = material(full, "rod_boundary");
  m.bead_wall = material(full, "bead_wall");
  m.noise_eps = num(full, "/noise/eps");
  m.noise_mode = full.at("noise").at("mode") == "add" ? NoiseMode::add : NoiseMode::set;
  m.initial = full.at("initial").at("type") == "aligned" ? InitialCondition::aligned
                                                         : InitialCondition::random;
  set_stepping(m, full, source);
  m.seed = full.at("seed").get<std::uint64_t>();
  return m;
}

Model load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in)
    throw SceneError(path + ": cannot open scene file");
  json scene = json::parse(in, nullptr, false);
  if (scene.is_discarded())
    throw SceneError(path + ": not valid JSON");
  try {
    apply_overrides(scene, overrides);
  } catch (const json::exception& e) {
    throw SceneError(path + ": --set: " + e.what());
  }
  return build_model(scene, path);
}

std::string time_step_caveat(const Model& m) {
  constexpr double kBedValidated = 2e-5; // s: the bead bed's largest measured step
  const bool rods = m.rod_count > 0;
  if (!rods && m.bead_count == 0)
    return "";
  const bool soft = m.rod_plate_contact == RodPlateContact::soft;
  const bool in_time = m.late_impacts == LateImpacts::time_of_impact;
  const double validated = !rods     ? kBedValidated
                           : in_time ? kInTimeRodStep
                           : soft    ? kRodStep
                                     : kFirstOrderRodValidated;
  // s: how long after a random start the rods' step is validated: the flock's first second ((iv
  // e)), a lone rod's first 2 s ((ii)); later the share tail first depends on the step ((iv f))
  const double validated_duration = m.rod_count > 1 ? 1.0 : 2.0;
  const double duration = double(m.total_frames * m.steps_per_frame) * m.dt;
  std::ostringstream out;
  if (m.dt > validated * (1 + 1e-9))
    out << "time.dt = " << m.dt * 1e6 << " us is above the " << validated * 1e6
        << " us validated for "
        << (!rods  ? "beads (docs/ACCURACY.md (iii))"
            : soft ? "rods with the soft rod-plate contact (docs/ACCURACY.md (iv l))"
            : in_time
                ? "rods (docs/ACCURACY.md (iv n)): at 5 us the rods' <|v_xy|> is 0.2 % low "
                  "and their speed along their axis 2-4 % high ((iv m))"
                : "rods with late_impacts other than time_of_impact (docs/ACCURACY.md (iv l)): "
                  "with first_order the rods' speed along their axis is ~5 % high at 2.5 us and "
                  "~9 % at 5 us");
  // One rod alone with its impacts in time and its sustained contact at <= 0.625 us: its long-time
  // state is what every finer step gives ((iv g))
  const bool lone_rod_resolved =
      m.rod_count == 1 && in_time &&
      m.dt / m.rod_plate_substeps <= kLoneRodSubstepResolved * (1 + 1e-9);
  // With the soft rod-plate contact the rods do not turn tail first ((iv j)).
  if (rods && duration > validated_duration * (1 + 1e-9) && !lone_rod_resolved && !soft) {
    out << (out.tellp() > 0 ? "; " : "") << "a run of " << duration
        << " s with rods is longer than the " << validated_duration
        << " s after a random start that the rods' step is validated for: later the share of "
           "rods running tail first settles at a level that depends on the step at which "
           "sustained rod-plate contact is solved (rods alone with first_order: 34 % at 5 us, 54 % "
           "at 2.5 us, 89 % at 0.3125 us; with time_of_impact 55 % at 2.5 us, 50 % at 4 us, 40 % "
           "at 5 us) and no step is validated (docs/ACCURACY.md (iv f), (iv g), (iv m), (iv n)); "
           "with --set "
           "solver.rod_plate_contact=soft they do not turn tail first (docs/ACCURACY.md (iv j))";
    if (m.rod_count > 1)
      out << "; in the flock the rods' heads stay aligned while the order of their motion falls "
             "with that share (docs/ACCURACY.md (iv h))";
    if (m.rod_count == 1)
      out << "; for one rod alone, --set solver.rod_plate_substeps=8 at time.dt = 5e-6 gives "
             "what the finest steps give";
  }
  return out.str();
}

std::string scene_schema_markdown() {
  std::ostringstream out;
  out << "| key | type | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
  const char* kinds[] = {"number", "integer", "boolean", "string", "number[]", "integer[]"};
  for (const auto& key : schema()) {
    std::string path = std::string(key.path).substr(1);
    for (auto& c : path)
      if (c == '/')
        c = '.';
    out << "| `" << path << "` | " << kinds[int(key.kind)] << " | "
        << (key.fallback.is_null() ? "-" : key.fallback.dump()) << " | " << range_text(key) << " | "
        << key.unit << " | " << key.meaning << " |\n";
  }
  return out.str();
}

} // namespace rodbead
