#pragma once
// The cache key of a stage instance: SHA-256 over the canonical JSON of its key parts
//   {"executable": {"name", "identity"}, "params": {...}, "seed": N | null,
//    "inputs": {"<input>": ["<upstream key>", ...]}}
// Engine stages' params are the whole scene with the workflow's overrides applied, flattened to
// dotted keys, so an edit of the scene file and a --set of the same key are the same change.
// Paths, host, time and environment are deliberately not part of it (docs/pipeline.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "executables.hpp"
#include "workflow.hpp"

namespace rodbead::pipeline {

// upstream_keys[i] is the key of workflow instance i (every input's key is known before).
nlohmann::json key_parts(const StageInstance& instance, const ExecutableInfo& executable,
                         const std::vector<std::string>& upstream_keys);

std::string cache_key(const nlohmann::json& parts);

// The scene with dotted overrides applied, flattened to {"a.b": leaf}.
nlohmann::json engine_parameters(const StageInstance& instance);

// What differs between two key parts, one line each: "param a.b: 1 -> 2",
// "executable rb-x: identity 1a2b.. -> 3c4d..", "seed: 1 -> 2", "input traj: 1a2b.. -> 3c4d..".
std::vector<std::string> key_changes(const nlohmann::json& before, const nlohmann::json& after);

} // namespace rodbead::pipeline
