#pragma once
// The checks of a workflow that need its executables: each must exist and answer --build-info;
// an analysis option must appear in the analysis's --help, with a scalar value; an engine
// parameter must be a key the scene file sets, with a value of the same JSON type.
#include "executables.hpp"
#include "workflow.hpp"

namespace rodbead::pipeline {

// Throws InvalidWorkflow listing every problem, each with its JSON pointer.
void check_against_executables(const Workflow& workflow, ExecutableCatalog& catalog);

// The value the scene has at a dotted key ("vibration.gamma"), or nullptr when it has none.
const nlohmann::json* scene_value(const nlohmann::json& scene, const std::string& dotted_key);

} // namespace rodbead::pipeline
