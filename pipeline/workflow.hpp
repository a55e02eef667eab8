#pragma once
// A workflow file (docs/pipeline.md) turned into the list of stage instances the runner executes:
// the preset is applied, sweeps and seed lists are expanded, inputs are resolved to the upstream
// instances they read. Every structural problem is collected with its JSON pointer before anything
// runs; checks that need the executables themselves live in workflow_check.hpp.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rodbead::pipeline {

// The executable name that means the engine: `rodbead simulate SCENE -o OUT --set key=value`.
inline constexpr const char* kEngineExecutable = "simulate";

struct WorkflowProblem {
  std::string json_path; // RFC 6901 pointer into the workflow file ("" for the whole file)
  std::string message;
};

// Thrown with every problem found; what() lists them one per line as "FILE: PATH: message".
class InvalidWorkflow : public std::runtime_error {
public:
  InvalidWorkflow(std::string file, std::vector<WorkflowProblem> problems);
  const std::string& file() const { return file_; }
  const std::vector<WorkflowProblem>& problems() const { return problems_; }

private:
  std::string file_;
  std::vector<WorkflowProblem> problems_;
};

struct InstanceInput {
  std::string name;                  // the input's name in the workflow
  std::vector<std::size_t> upstream; // indices into Workflow::instances, in --in order
};

struct StageInstance {
  std::string id;         // stage name plus sweep coordinates, e.g. "sim[gamma=2,seed=1]"
  std::string stage;      // the stage's name in the workflow
  std::string executable; // kEngineExecutable or an analysis name such as "rb-order"
  std::string scene_path; // engine stages: the scene file, absolute
  std::shared_ptr<const nlohmann::json> scene;      // engine stages: its parsed content
  nlohmann::json params = nlohmann::json::object(); // option -> value (engine: dotted scene keys)
  std::map<std::string, std::string> param_paths;   // option -> JSON pointer where it was set
  std::optional<std::int64_t> seed;
  std::vector<InstanceInput> inputs;
  int cores = 1;
  nlohmann::ordered_json coordinates = nlohmann::ordered_json::object(); // sweep point
};

struct Workflow {
  std::string file;   // as given
  std::string name;   // "name" field, else the file's stem; qualifies stage ids in the index
  std::string preset; // "" when the workflow has no presets
  std::vector<std::string> stage_names; // declaration order
  std::vector<StageInstance> instances; // topological order: inputs come first
};

// preset: "" selects the workflow's default_preset (if any). Throws InvalidWorkflow.
Workflow load_workflow(const std::string& file, const std::string& preset);

// A JSON value without the order of its object keys: canonical for hashing and comparison.
// Integral floating-point values become integers, so that 2 and 2.0 are the same parameter.
nlohmann::json canonical(const nlohmann::ordered_json& value);

// Escapes one reference token of a JSON pointer (RFC 6901: "~" -> "~0", "/" -> "~1").
std::string pointer_token(const std::string& token);

} // namespace rodbead::pipeline
