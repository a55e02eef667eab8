// Scene files: every class of bad scene is rejected with a SceneError naming the source, the JSON
// path and what is allowed; the defaults are the paper's; area fractions become counts; --set
// overrides; docs/scene.md carries the schema table exactly as the code prints it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <string>
#include <unistd.h>

#include "rodbead/model.hpp"
#include "rodbead/scene.hpp"

using namespace rodbead;
using nlohmann::json;

namespace {

const char* kSource = "bad_scene_42.json";

// A small valid scene (fast to build): 3 rods, 20 beads in a box of 4 rod lengths.
json tiny() {
  return json::parse(R"({
    "box": {"L": 4},
    "rods": {"count": 3},
    "beads": {"count": 20},
    "time": {"duration": 0.002, "output_interval": 0.001}
  })");
}

// `patch` merged onto tiny() (null values delete keys, as in RFC 7396).
json tiny_with(const json& patch) {
  json scene = tiny();
  scene.merge_patch(patch);
  return scene;
}

// The message of the SceneError that build_model raises, or a failure when none is raised.
std::string rejection(const json& scene) {
  try {
    build_model(scene, kSource);
  } catch (const SceneError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a SceneError: " << e.what() << "\nscene: " << scene.dump();
    return {};
  }
  ADD_FAILURE() << "accepted: " << scene.dump();
  return {};
}

// Checks that `scene` is rejected and that the message holds the source, `path` and every one
// of `allowed` (fragments of the allowed range or rule).
void expect_rejected(const json& scene, const std::string& path,
                     std::initializer_list<std::string> allowed) {
  SCOPED_TRACE(scene.dump());
  const std::string message = rejection(scene);
  if (message.empty())
    return;
  EXPECT_NE(message.find(kSource), std::string::npos) << "no source file in: " << message;
  // The path must appear as a whole pointer: followed by ':' or ' ' (not a longer key).
  const bool named = message.find(path + ":") != std::string::npos ||
                     message.find(path + " ") != std::string::npos;
  EXPECT_TRUE(named) << "no JSON path " << path << " in: " << message;
  for (const auto& fragment : allowed)
    EXPECT_NE(message.find(fragment), std::string::npos)
        << "no '" << fragment << "' in: " << message;
}

} // namespace

// ---------------------------------------------------------------- the valid baseline

TEST(SceneValidation, TinySceneIsAccepted) {
  // Guards every rejection test below: each changes one thing of a scene that is valid.
  const Model m = build_model(tiny(), kSource);
  EXPECT_EQ(m.rod_count, 3u);
  EXPECT_EQ(m.bead_count, 20u);
  EXPECT_DOUBLE_EQ(m.box_length, 4 * 4.5);
  EXPECT_EQ(m.steps_per_frame, 250); // 1 ms frames at the rods' default 4 us
  EXPECT_EQ(m.total_frames, 2);
}

// ---------------------------------------------------------------- unknown keys

TEST(SceneValidation, UnknownTopLevelKey) {
  expect_rejected(tiny_with({{"colour", "red"}}), "/colour", {"unknown key"});
}

TEST(SceneValidation, UnknownNestedKey) {
  expect_rejected(tiny_with({{"plates", {{"gapp", 1.2}}}}), "/plates/gapp", {"unknown key"});
  expect_rejected(tiny_with({{"materials", {{"rod_plate", {{"restitution", 0.2}}}}}}),
                  "/materials/rod_plate/restitution", {"unknown key"});
  expect_rejected(tiny_with({{"rods", {{"cnt", 3}}}}), "/rods/cnt", {"unknown key"});
}

// ---------------------------------------------------------------- wrong types

TEST(SceneValidation, StringForNumber) {
  expect_rejected(tiny_with({{"plates", {{"gap", "1.2"}}}}), "/plates/gap",
                  {"expected a number", "(0, 1000] mm"});
}

TEST(SceneValidation, FloatForInteger) {
  expect_rejected(tiny_with({{"rods", {{"count", 3.5}}}}), "/rods/count",
                  {"expected an integer", "[0, 1e+07]"});
  expect_rejected(tiny_with({{"seed", 2.0}}), "/seed", {"expected an integer"});
  expect_rejected(tiny_with({{"solver", {{"max_sweeps", 10.5}}}}), "/solver/max_sweeps",
                  {"expected an integer", "[1, 100000]"});
}

TEST(SceneValidation, ArrayWhereObjectExpected) {
  expect_rejected(tiny_with({{"plates", json::array({1.2, 200})}}), "/plates",
                  {"expected an object"});
}

TEST(SceneValidation, ObjectWhereArrayExpected) {
  expect_rejected(tiny_with({{"rod", {{"sphere_counts", {{"tail", 7}}}}}}), "/rod/sphere_counts",
                  {"expected a non-empty array"});
}

TEST(SceneValidation, ObjectWhereNumberExpected) {
  expect_rejected(tiny_with({{"box", {{"L", {{"x", 4}}}}}}), "/box/L", {"expected a number"});
}

TEST(SceneValidation, StringForBoolean) {
  expect_rejected(tiny_with({{"plates", {{"lid", "yes"}}}}), "/plates/lid", {"true or false"});
}

TEST(SceneValidation, SceneNotAnObject) {
  const std::string message = rejection(json::array({1, 2}));
  EXPECT_NE(message.find(kSource), std::string::npos) << message;
  EXPECT_NE(message.find("expected an object"), std::string::npos) << message;
}

// ---------------------------------------------------------------- ranges

TEST(SceneValidation, RestitutionOutsideUnitInterval) {
  for (const char* material : {"particle_particle", "rod_plate", "rod_boundary", "bead_wall"}) {
    const std::string path = std::string("/materials/") + material + "/e";
    expect_rejected(tiny_with({{"materials", {{material, {{"e", 1.5}}}}}}), path, {"[0, 1]"});
    expect_rejected(tiny_with({{"materials", {{material, {{"e", -0.1}}}}}}), path, {"[0, 1]"});
  }
  // The ends of the range are allowed.
  EXPECT_NO_THROW(build_model(tiny_with({{"materials", {{"rod_plate", {{"e", 1.0}}}}}}), kSource));
  EXPECT_NO_THROW(build_model(tiny_with({{"materials", {{"rod_plate", {{"e", 0.0}}}}}}), kSource));
}

TEST(SceneValidation, NegativeOrZeroSizes) {
  expect_rejected(tiny_with({{"bead", {{"diameter", -0.8}}}}), "/bead/diameter", {"(0, 100] mm"});
  expect_rejected(tiny_with({{"bead", {{"diameter", 0}}}}), "/bead/diameter", {"(0, 100] mm"});
  expect_rejected(tiny_with({{"rod", {{"length", -4.5}}}}), "/rod/length", {"[0.1, 100] mm"});
  expect_rejected(tiny_with({{"rod", {{"length", 0}}}}), "/rod/length", {"[0.1, 100] mm"});
  expect_rejected(tiny_with({{"plates", {{"gap", 0}}}}), "/plates/gap", {"(0, 1000] mm"});
  expect_rejected(tiny_with({{"plates", {{"gap", -1.2}}}}), "/plates/gap", {"(0, 1000] mm"});
  expect_rejected(tiny_with({{"rod", {{"sphere_diameters", json::array({1.1, 0, 0.72})}}}}),
                  "/rod/sphere_diameters/1", {"(0, 100] mm"});
  expect_rejected(tiny_with({{"rod", {{"density", 0}}}}), "/rod/density", {"(0, 100] g/cm^3"});
  expect_rejected(tiny_with({{"time", {{"dt", 0}}}}), "/time/dt", {"(0, 0.0001] s"});
  expect_rejected(tiny_with({{"rods", {{"count", -1}}}}), "/rods/count", {"[0, 1e+07]"});
}

TEST(SceneValidation, RodShorterThanItsEndSpheres) {
  expect_rejected(tiny_with({{"rod", {{"length", 0.5}}}}), "/rod/length", {"end spheres"});
}

TEST(SceneValidation, SphereSectionsMismatch) {
  expect_rejected(tiny_with({{"rod", {{"sphere_counts", json::array({7, 6})}}}}),
                  "/rod/sphere_counts", {"sections"});
}

TEST(SceneValidation, GapNotLargerThanLargestSphere) {
  // The rod's tail spheres are 1.1 mm: a gap of 1.1 mm (equal) or 1.0 mm is rejected ...
  expect_rejected(tiny_with({{"plates", {{"gap", 1.1}}}}), "/plates/gap", {"1.1"});
  expect_rejected(tiny_with({{"plates", {{"gap", 1.0}}}}), "/plates/gap", {"1.1"});
  // ... just above is fine.
  EXPECT_NO_THROW(build_model(tiny_with({{"plates", {{"gap", 1.11}}}}), kSource));
  // Beads only (0.8 mm): 1.0 mm is enough, 0.8 mm is not.
  const json beads_only = tiny_with({{"rods", {{"count", 0}}}});
  json ok = beads_only, bad = beads_only;
  ok["plates"]["gap"] = 1.0;
  bad["plates"]["gap"] = 0.8;
  EXPECT_NO_THROW(build_model(ok, kSource));
  expect_rejected(bad, "/plates/gap", {"0.8"});
}

TEST(SceneValidation, AreaFractionsAboveWhatFits) {
  // 0.30 + 0.60 = 0.90 > 0.85: each fraction is within its own range, their sum is not. The
  // message names the species that covers more (the beads here), the key most worth lowering.
  json scene = {{"box", {{"L", 4}}},
                {"rods", {{"area_fraction", 0.30}}},
                {"beads", {{"area_fraction", 0.60}}},
                {"time", {{"duration", 0.002}, {"output_interval", 0.001}}}};
  expect_rejected(scene, "/beads/area_fraction", {"0.85"});
  scene["rods"]["area_fraction"] = 0.20; // 0.80 fits
  EXPECT_NO_THROW(build_model(scene, kSource));
}

TEST(SceneValidation, RodCountTooLarge) {
  // 400 rods of 4.12 mm^2 in an 18 mm box (324 mm^2): far beyond 0.85.
  expect_rejected(tiny_with({{"rods", {{"count", 400}}}}), "/rods/count", {"0.85"});
  // Beyond the schema's range.
  expect_rejected(tiny_with({{"rods", {{"count", 20000000}}}}), "/rods/count", {"[0, 1e+07]"});
}

TEST(SceneValidation, BeadCountTooLargeNamesTheBeads) {
  // Only the beads are to blame here (no rods): the message must point at /beads/count, not at
  // a rods key the user never wrote.
  expect_rejected(tiny_with({{"rods", {{"count", 0}}}, {"beads", {{"count", 100000}}}}),
                  "/beads/count", {"0.85"});
}

TEST(SceneValidation, OutputIntervalNotAMultipleOfDt) {
  expect_rejected(tiny_with({{"time", {{"dt", 5e-6}, {"output_interval", 0.0010012}}}}),
                  "/time/output_interval", {"multiple", "/time/dt"});
  expect_rejected(tiny_with({{"time", {{"dt", 5e-6}, {"output_interval", 2e-6}}}}),
                  "/time/output_interval", {"multiple", "/time/dt"});
}

TEST(SceneValidation, DurationNotAMultipleOfOutputInterval) {
  expect_rejected(tiny_with({{"time", {{"duration", 0.0025}}}}), "/time/duration",
                  {"multiple", "/time/output_interval"});
  expect_rejected(tiny_with({{"time", {{"duration", 0.0004}}}}), "/time/duration",
                  {"multiple", "/time/output_interval"});
}

TEST(SceneValidation, CountAndAreaFractionTogether) {
  expect_rejected(tiny_with({{"rods", {{"count", 3}, {"area_fraction", 0.1}}}}), "/rods",
                  {"count", "area_fraction"});
  expect_rejected(tiny_with({{"beads", {{"count", 3}, {"area_fraction", 0.1}}}}), "/beads",
                  {"count", "area_fraction"});
}

TEST(SceneValidation, BadChoiceStrings) {
  expect_rejected(tiny_with({{"noise", {{"mode", "replace"}}}}), "/noise/mode",
                  {"one of \"set\" \"add\""});
  expect_rejected(tiny_with({{"boundary", {{"type", "square"}}}}), "/boundary/type",
                  {"one of \"none\" \"circle\" \"annulus\""});
  expect_rejected(tiny_with({{"initial", {{"type", "lattice"}}}}), "/initial/type",
                  {"one of \"random\" \"aligned\""});
  expect_rejected(tiny_with({{"noise", {{"mode", 1}}}}), "/noise/mode", {"expected a string"});
}

TEST(SceneValidation, SoftRodPlateContactCombinations) {
  // The soft contact resolves rod-plate contacts in time itself, and must last long enough that
  // the steps' ends see it.
  expect_rejected(
      tiny_with({{"solver", {{"rod_plate_contact", "soft"}, {"late_impacts", "time_of_impact"}}}}),
      "/solver/rod_plate_contact", {"\"time_of_impact\""});
  expect_rejected(
      tiny_with({{"solver", {{"rod_plate_contact", "soft"}, {"rod_plate_window", 1e-6}}}}),
      "/solver/rod_plate_contact", {"/solver/rod_plate_window = 0"});
  expect_rejected(
      tiny_with({{"solver", {{"rod_plate_contact", "soft"}, {"rod_plate_contact_time", 4e-6}}}}),
      "/solver/rod_plate_contact_time", {"at least 2 /time/dt"});
  expect_rejected(tiny_with({{"solver", {{"rod_plate_contact", "hard"}}}}),
                  "/solver/rod_plate_contact", {"one of \"impulse\" \"soft\""});
  // Alone, the soft contact takes first_order (docs/scene.md).
  const Model soft = build_model(tiny_with({{"solver", {{"rod_plate_contact", "soft"}}}}), kSource);
  EXPECT_EQ(soft.late_impacts, LateImpacts::first_order);
  EXPECT_DOUBLE_EQ(soft.dt, 2.5e-6);
  EXPECT_EQ(soft.scene.at("solver").at("late_impacts"), "first_order");
}

TEST(SceneValidation, LandingWindowNeedsStepEndImpacts) {
  // time_of_impact redoes a rod's landings in time, where a window would be silently ignored.
  expect_rejected(tiny_with({{"solver", {{"rod_plate_window", 1e-6}}}}), "/solver/rod_plate_window",
                  {"\"time_of_impact\"", "allowed 0"});
  EXPECT_NO_THROW(build_model(
      tiny_with({{"solver", {{"rod_plate_window", 1e-6}, {"late_impacts", "first_order"}}}}),
      kSource));
}

TEST(SceneValidation, BoxTooSmall) {
  // Periodic: the box must hold 3 (l + 1) mm = 16.5 mm for l = 4.5 mm, i.e. L >= 3.67.
  expect_rejected(
      tiny_with({{"box", {{"L", 3}}}, {"rods", {{"count", 1}}}, {"beads", {{"count", 0}}}}),
      "/box/L", {"allowed >= 3.66"});
  expect_rejected(tiny_with({{"box", {{"L", 1}}}}), "/box/L", {"[2, 1000] rod lengths"});
}

TEST(SceneValidation, LateralBoundaryDoesNotFit) {
  expect_rejected(tiny_with({{"boundary", {{"type", "circle"}, {"outer_diameter", 30}}}}),
                  "/boundary/outer_diameter", {"box side"});
  expect_rejected(tiny_with({{"boundary", {{"type", "annulus"}, {"inner_diameter", 10}}}}),
                  "/boundary/inner_diameter", {"no room"});
}

TEST(SceneValidation, LoadSceneNamesTheFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rodbead_test_scene_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "wrong_gap.json").string();
  {
    std::ofstream out(path);
    out << tiny_with({{"plates", {{"gap", -3}}}}).dump(2);
  }
  try {
    load_scene(path);
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("/plates/gap"), std::string::npos) << message;
    EXPECT_NE(message.find("(0, 1000] mm"), std::string::npos) << message;
  }
  // Not JSON at all, and a missing file.
  {
    std::ofstream out(path);
    out << "{ \"box\": ";
  }
  try {
    load_scene(path);
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scene((dir / "missing.json").string()), SceneError);
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- defaults (the paper's)

TEST(SceneDefaults, ArePapersValues) {
  const Model m = build_model(json::object(), "defaults");
  // Rod: 13 spheres, 7 x 1.1 mm at the tail, 3 x 0.88 mm, 3 x 0.72 mm at the head, 4.5 mm long.
  ASSERT_EQ(m.rod.radius.size(), 13u);
  for (int k = 0; k < 7; ++k)
    EXPECT_DOUBLE_EQ(m.rod.radius[k], 0.55) << k;
  for (int k = 7; k < 10; ++k)
    EXPECT_DOUBLE_EQ(m.rod.radius[k], 0.44) << k;
  for (int k = 10; k < 13; ++k)
    EXPECT_DOUBLE_EQ(m.rod.radius[k], 0.36) << k;
  EXPECT_DOUBLE_EQ(m.rod.length, 4.5);
  // Centre spacing (4.5 - 0.55 - 0.36) / 12 = 0.29917 mm; tail first (negative offsets).
  ASSERT_EQ(m.rod.offset.size(), 13u);
  for (int k = 1; k < 13; ++k)
    EXPECT_NEAR(m.rod.offset[k] - m.rod.offset[k - 1], 3.59 / 12, 1e-12) << k;
  EXPECT_LT(m.rod.offset.front(), 0);
  // Densities: brass 8.7 g/cm^3 (mass = 8.7 mg/mm^3 x union volume), aluminium 2.7 g/cm^3.
  EXPECT_NEAR(m.rod.mass, 8.7 * m.rod.volume, 1e-12 * m.rod.mass);
  EXPECT_DOUBLE_EQ(m.bead_radius, 0.4);
  EXPECT_NEAR(m.bead_mass, 2.7 * 4.0 / 3.0 * std::numbers::pi * 0.064, 1e-12);
  // Plates.
  EXPECT_DOUBLE_EQ(m.gap, 1.2);
  EXPECT_DOUBLE_EQ(m.frequency, 200);
  EXPECT_DOUBLE_EQ(m.amplitude, 0.04);
  EXPECT_TRUE(m.lid);
  EXPECT_DOUBLE_EQ(m.gravity, 9810);
  EXPECT_NEAR(m.gamma(), 6.44, 0.01);
  EXPECT_NEAR(m.gamma(), 0.04 * std::pow(2 * std::numbers::pi * 200, 2) / 9810, 1e-12);
  // Table 1.
  EXPECT_DOUBLE_EQ(m.particle_particle.mu, 0.05);
  EXPECT_DOUBLE_EQ(m.particle_particle.e, 0.3);
  EXPECT_DOUBLE_EQ(m.rod_plate.mu, 0.03);
  EXPECT_DOUBLE_EQ(m.rod_plate.e, 0.1);
  EXPECT_DOUBLE_EQ(m.rod_boundary.mu, 0.01);
  EXPECT_DOUBLE_EQ(m.rod_boundary.e, 0.3);
  EXPECT_DOUBLE_EQ(m.bead_wall.mu, 0.01);
  EXPECT_DOUBLE_EQ(m.bead_wall.e, 0.3);
  // Noise, box, boundary, initial condition.
  EXPECT_DOUBLE_EQ(m.noise_eps, 0.015);
  EXPECT_EQ(m.noise_mode, NoiseMode::set);
  EXPECT_DOUBLE_EQ(m.box_length, 14 * 4.5);
  EXPECT_EQ(m.boundary, LateralBoundary::none);
  EXPECT_TRUE(m.periodic());
  EXPECT_EQ(m.initial, InitialCondition::random);
  // The time step: 4 us with rods, whose plate impacts are solved in time (docs/ACCURACY.md
  // (iv n)), 2.5 us with their impacts at the step's end, 5 us for beads alone; the resolved
  // values are kept in the scene.
  EXPECT_DOUBLE_EQ(m.dt, 4e-6);
  EXPECT_EQ(m.scene.at("time").at("dt"), 4e-6);
  EXPECT_EQ(m.late_impacts, LateImpacts::time_of_impact);
  EXPECT_EQ(m.scene.at("solver").at("late_impacts"), "time_of_impact");
  EXPECT_DOUBLE_EQ(build_model(json{{"rods", {{"count", 0}}}}, kSource).dt, 5e-6);
  const Model first_order =
      build_model(json{{"solver", {{"late_impacts", "first_order"}}}}, kSource);
  EXPECT_DOUBLE_EQ(first_order.dt, 2.5e-6);
  EXPECT_EQ(first_order.scene.at("time").at("dt"), 2.5e-6);
  // The restitution threshold defaults to 2 (g + a0 w^2) max(dt, 5 us), far below the plate's
  // 50 mm/s.
  const double w = 2 * std::numbers::pi * 200;
  EXPECT_NEAR(m.restitution_threshold, 2 * (9810 + 0.04 * w * w) * 5e-6, 1e-9);
  EXPECT_LT(m.restitution_threshold, 0.05 * 0.04 * w);
  // The full scene, every default filled in, is kept for the outputs.
  EXPECT_EQ(m.scene.at("plates").at("gap"), 1.2);
  EXPECT_EQ(m.scene.at("noise").at("mode"), "set");
}

TEST(SceneDefaults, RestitutionThresholdIsAModelSpeedBelowTheDefaultStep) {
  // 2 (g + a0 w^2) max(dt, 5 us): a physical speed of the model (which impacts restitute and give
  // the rods' noise kicks) that does not shrink with the time step, and grows with it above 5 us
  // so that a resting contact's per-step approach stays below it.
  const double w = 2 * std::numbers::pi * 200, resting = 9810 + 0.04 * w * w; // mm/s^2
  for (double dt : {6.25e-7, 1.25e-6, 2.5e-6, 5e-6})
    EXPECT_NEAR(build_model(json{{"time", {{"dt", dt}}}}, "dt").restitution_threshold,
                2 * resting * 5e-6, 1e-9)
        << "dt " << dt;
  for (double dt : {1e-5, 2e-5})
    EXPECT_NEAR(build_model(json{{"time", {{"dt", dt}}}}, "dt").restitution_threshold,
                2 * resting * dt, 1e-9)
        << "dt " << dt;
}

TEST(SceneDefaults, AreaFractionsToCounts) {
  // The paper's flock state: L = 14, Phi_r = 0.11, Phi_b = 0.60 -> about 106 rods, 4738 beads.
  const Model m = build_model(json::object(), "defaults");
  EXPECT_NEAR(m.rod.projected_area, 4.12, 0.01);
  EXPECT_EQ(m.rod_count, 106u);
  EXPECT_EQ(m.bead_count, 4738u);
  // N = round(Phi area / area_each), also for other fractions and boxes.
  const Model n = build_model(json::parse(R"({"box": {"L": 28}, "rods": {"area_fraction": 0.05},
                      "beads": {"area_fraction": 0.3}})"),
                              "fractions");
  const double area = std::pow(28 * 4.5, 2);
  EXPECT_EQ(n.rod_count, std::size_t(std::llround(0.05 * area / n.rod.projected_area)));
  EXPECT_EQ(n.bead_count, std::size_t(std::llround(0.3 * area / (std::numbers::pi * 0.16))));
  // An explicit count replaces the default fraction.
  const Model c = build_model(json::parse(R"({"rods": {"count": 7}})"), "count");
  EXPECT_EQ(c.rod_count, 7u);
  EXPECT_EQ(c.bead_count, 4738u);
  // Inside a circular boundary the fraction refers to the disk.
  const Model d =
      build_model(json::parse(R"({"boundary": {"type": "circle"}, "rods": {"area_fraction": 0.1},
                      "beads": {"count": 0}})"),
                  "circle");
  const double disk = std::numbers::pi * std::pow(14 * 4.5 / 2, 2);
  EXPECT_EQ(d.rod_count, std::size_t(std::llround(0.1 * disk / d.rod.projected_area)));
}

// ---------------------------------------------------------------- --set overrides

TEST(SceneOverrides, NumbersBooleansStringsAndNestedKeys) {
  json scene = tiny();
  apply_overrides(scene, {"plates.amplitude=0.05", "plates.lid=false", "noise.mode=add",
                          "boundary.type=circle", "materials.rod_plate.e=0.2", "seed=77",
                          "rods.count=5", "initial.type=\"aligned\""});
  EXPECT_EQ(scene["plates"]["amplitude"], 0.05);
  EXPECT_TRUE(scene["plates"]["amplitude"].is_number_float());
  EXPECT_EQ(scene["plates"]["lid"], false);
  EXPECT_TRUE(scene["plates"]["lid"].is_boolean());
  EXPECT_EQ(scene["noise"]["mode"], "add");
  EXPECT_EQ(scene["seed"], 77);
  EXPECT_TRUE(scene["seed"].is_number_integer());
  EXPECT_EQ(scene["initial"]["type"], "aligned");
  EXPECT_EQ(scene["box"]["L"], 4); // untouched keys stay
  const Model m = build_model(scene, "overridden");
  EXPECT_DOUBLE_EQ(m.amplitude, 0.05);
  EXPECT_FALSE(m.lid);
  EXPECT_EQ(m.noise_mode, NoiseMode::add);
  EXPECT_EQ(m.boundary, LateralBoundary::circle);
  EXPECT_DOUBLE_EQ(m.rod_plate.e, 0.2);
  EXPECT_EQ(m.seed, 77u);
  EXPECT_EQ(m.rod_count, 5u);
  EXPECT_EQ(m.initial, InitialCondition::aligned);
}

TEST(SceneOverrides, LaterOverrideWins) {
  json scene = tiny();
  apply_overrides(scene, {"plates.gap=1.5", "plates.gap=1.3"});
  EXPECT_EQ(scene["plates"]["gap"], 1.3);
}

TEST(SceneOverrides, OverriddenValuesAreValidated) {
  json scene = tiny();
  apply_overrides(scene, {"plates.gap=abc"}); // not JSON: taken as the string "abc"
  EXPECT_EQ(scene["plates"]["gap"], "abc");
  expect_rejected(scene, "/plates/gap", {"expected a number"});
  json unknown = tiny();
  apply_overrides(unknown, {"plates.gapp=1.3"});
  expect_rejected(unknown, "/plates/gapp", {"unknown key"});
}

TEST(SceneOverrides, MalformedOverrideIsASceneError) {
  json scene = tiny();
  EXPECT_THROW(apply_overrides(scene, {"plates.gap"}), SceneError);
  EXPECT_THROW(apply_overrides(scene, {"=1.2"}), SceneError);
}

TEST(SceneOverrides, LoadSceneAppliesOverrides) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rodbead_test_overrides_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "scene.json").string();
  {
    std::ofstream out(path);
    out << tiny().dump();
  }
  const Model m = load_scene(path, {"beads.count=11", "noise.eps=0"});
  EXPECT_EQ(m.bead_count, 11u);
  EXPECT_EQ(m.noise_eps, 0.0);
  EXPECT_EQ(m.scene.at("beads").at("count"), 11);
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- the time step's caveat

TEST(SceneTimeStep, CaveatAboveTheValidatedStep) {
  // docs/ACCURACY.md validates rods up to 4 us with their plate impacts in time ((iv n)), 2.5 us
  // with the soft contact ((iv l)), 0.625 us with first_order ((iv l)), and beads alone up to 20
  // us; above,
  // the note names the step and the document, and at or below it says nothing.
  auto caveat = [](const json& scene) { return time_step_caveat(build_model(scene, kSource)); };
  const json rods = {{"rods", {{"count", 2}}}, {"beads", {{"count", 0}}}, {"box", {{"L", 4}}}};
  const json beads = {{"rods", {{"count", 0}}}, {"beads", {{"count", 10}}}, {"box", {{"L", 4}}}};
  auto with = [](json scene, double dt, const json& solver = json::object()) {
    scene["time"] = {{"dt", dt}, {"duration", 0.01}, {"output_interval", 0.001}};
    scene["solver"] = solver;
    return scene;
  };
  EXPECT_EQ(caveat(rods), "");
  EXPECT_EQ(caveat(with(rods, 1.25e-6)), "");
  EXPECT_EQ(caveat(with(rods, 4e-6)), "");
  for (double dt : {5e-6, 1e-5}) {
    const std::string note = caveat(with(rods, dt));
    EXPECT_NE(note.find("time.dt = " + std::to_string(int(dt * 1e6)) + " us"), std::string::npos)
        << note;
    EXPECT_NE(note.find("above the 4 us validated"), std::string::npos) << note;
    EXPECT_NE(note.find("docs/ACCURACY.md (iv n)"), std::string::npos) << note;
  }
  const json first_order = {{"late_impacts", "first_order"}};
  EXPECT_EQ(caveat(with(rods, 6.25e-7, first_order)), "");
  const std::string late = caveat(with(rods, 2.5e-6, first_order));
  EXPECT_NE(late.find("above the 0.625 us validated"), std::string::npos) << late;
  EXPECT_NE(late.find("(iv l)"), std::string::npos) << late;
  const json soft = {{"rod_plate_contact", "soft"}};
  EXPECT_EQ(caveat(with(rods, 2.5e-6, soft)), "");
  EXPECT_NE(caveat(with(rods, 4e-6, soft)).find("above the 2.5 us validated"), std::string::npos);
  EXPECT_EQ(caveat(beads), "");
  EXPECT_EQ(caveat(with(beads, 2e-5)), "");
  EXPECT_NE(caveat(with(beads, 5e-5)).find("20 us validated for beads"), std::string::npos);
}

TEST(SceneTimeStep, CaveatForRodsBeyondTheFirstSecond) {
  // (iv f): the rods' step is validated over the first second after a random start only (a lone
  // rod's over 2 s, (ii): it leaves its head-first cycle every 15-40 s, more often and for longer
  // the smaller the step); a longer run with rods gets a note.
  auto caveat = [](const json& scene) { return time_step_caveat(build_model(scene, kSource)); };
  auto lasting = [](int rods, double seconds, double dt) {
    return json{{"rods", {{"count", rods}}},
                {"beads", {{"count", 0}}},
                {"box", {{"L", 4}}},
                {"time", {{"dt", dt}, {"duration", seconds}, {"output_interval", 0.5}}}};
  };
  EXPECT_EQ(caveat(lasting(2, 1.0, 2.5e-6)), "");
  const std::string note = caveat(lasting(2, 2.0, 2.5e-6));
  EXPECT_NE(note.find("a run of 2 s with rods"), std::string::npos) << note;
  EXPECT_NE(note.find("docs/ACCURACY.md (iv f)"), std::string::npos) << note;
  EXPECT_NE(note.find("(iv h)"), std::string::npos) << note;
  EXPECT_EQ(caveat(lasting(1, 2.0, 2.5e-6)), "");
  const std::string lone = caveat(lasting(1, 50.0, 2.5e-6));
  EXPECT_NE(lone.find("longer than the 2 s"), std::string::npos) << lone;
  EXPECT_NE(lone.find("solver.rod_plate_substeps=8"), std::string::npos) << lone;
  // (iv g): one rod alone with impacts in time and sustained contact at 0.625 us needs no note.
  json resolved = lasting(1, 50.0, 5e-6);
  resolved["solver"] = {{"late_impacts", "time_of_impact"}, {"rod_plate_substeps", 8}};
  EXPECT_EQ(caveat(resolved).find("a run of"), std::string::npos) << caveat(resolved);
  resolved["solver"]["rod_plate_substeps"] = 4; // 1.25 us: not resolved
  EXPECT_NE(caveat(resolved).find("a run of"), std::string::npos);
  EXPECT_NE(note.find("solver.rod_plate_contact=soft"), std::string::npos) << note;
  // (iv j): with the soft rod-plate contact the long run needs no note.
  json soft = lasting(2, 20.0, 2.5e-6);
  soft["solver"] = {{"rod_plate_contact", "soft"}};
  EXPECT_EQ(caveat(soft), "");
  const std::string both = caveat(lasting(2, 2.0, 5e-6));
  EXPECT_NE(both.find("time.dt = 5 us"), std::string::npos) << both;
  EXPECT_NE(both.find("; a run of 2 s"), std::string::npos) << both;
}

// ---------------------------------------------------------------- the documentation

TEST(SceneSchema, TableHasEveryKeyOnce) {
  const std::string table = scene_schema_markdown();
  for (const char* key :
       {"`box.L`", "`rods.count`", "`rods.area_fraction`", "`beads.count`", "`beads.area_fraction`",
        "`plates.gap`", "`plates.lid`", "`noise.eps`", "`noise.mode`", "`boundary.type`",
        "`initial.type`", "`time.dt`", "`time.duration`", "`time.output_interval`", "`seed`"}) {
    const auto at = table.find(key);
    EXPECT_NE(at, std::string::npos) << key;
    EXPECT_EQ(table.find(key, at + 1), std::string::npos) << key << " twice";
  }
}

TEST(SceneSchema, DocsSceneMdContainsTheCurrentTable) {
  std::ifstream in(RODBEAD_SOURCE "/docs/scene.md");
  ASSERT_TRUE(in) << "cannot read docs/scene.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string table = scene_schema_markdown();
  EXPECT_NE(text.str().find(table), std::string::npos)
      << "docs/scene.md does not contain the schema table verbatim; replace its table with:\n"
      << table;
}
