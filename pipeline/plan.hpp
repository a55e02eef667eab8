#pragma once
// The plan of a run: every stage instance with its cache key, whether the index already holds
// its output, whether the selection (--only, --from, --force) asks for it, and, for each stage
// that would run, why: which part of its key changed since the stage last finished.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "executables.hpp"
#include "index.hpp"
#include "workflow.hpp"

namespace rodbead::pipeline {

struct Selection {
  std::vector<std::string> only;  // run just these, recomputed, from cached inputs
  std::vector<std::string> from;  // these and everything downstream, recomputed
  std::vector<std::string> force; // recompute these and everything downstream; run the rest
};

struct PlannedStage {
  std::size_t instance = 0; // index into Workflow::instances
  std::string qualified;    // "<workflow>/<instance id>": the stage column of the index
  std::string key;
  nlohmann::json key_parts;
  const ExecutableInfo* executable = nullptr;
  bool cached = false;              // the index has an artifact for the key and its file exists
  bool selected = false;            // part of this run
  bool forced = false;              // recomputed even if cached
  std::vector<std::string> reasons; // why it runs (empty when it does not)

  bool runs() const { return selected && (forced || !cached); }
};

struct Plan {
  Workflow workflow;
  std::vector<PlannedStage> stages; // same order as workflow.instances
};

// Throws InvalidWorkflow for a selector that names no stage and std::runtime_error when a stage
// selected with --only or --from reads an input that is neither cached nor part of the run.
Plan make_plan(Workflow workflow, ExecutableCatalog& catalog, Index& index,
               const Selection& selection);

} // namespace rodbead::pipeline
