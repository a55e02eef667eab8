#pragma once
// Scene files: JSON in, validated constant Model out (docs/scene.md is the schema with units).
// Every key has a documented default (the paper's), a type and an allowed range; an unknown key,
// a wrong type or a value outside its range raises SceneError naming the file, the JSON path and
// what is allowed, before anything is written.
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rodbead/model.hpp"

namespace rodbead {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Applies `dotted.key=value` overrides (value parsed as JSON, else taken as a string).
void apply_overrides(nlohmann::json& scene, const std::vector<std::string>& overrides);

// Validates `scene` (read from `source`, used in messages) and builds the Model.
Model build_model(const nlohmann::json& scene, const std::string& source);

// Reads the file, applies the overrides and builds the Model.
Model load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// Empty when the model's time step is within what docs/ACCURACY.md validates for what the scene
// contains (rods: 4 us and below with late_impacts = time_of_impact, 2.5 us with the soft
// rod-plate contact, 0.625 us otherwise; beads alone: 20 us and below) and, with rods, the run
// lasts at most the time after its start that the rods' step is validated for (1 s, a lone rod 2
// s); otherwise a one-line caveat naming the measured error, for `rodbead simulate` to print. Not
// an error: larger steps stay physical (no energy gain, bounded overlaps) and the accuracy study
// itself runs them.
std::string time_step_caveat(const Model& m);

// The scene schema as Markdown rows (path, type, default, allowed range, unit, meaning):
// docs/scene.md is generated from it, so the document cannot drift from the code.
std::string scene_schema_markdown();

} // namespace rodbead
