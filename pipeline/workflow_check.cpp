// Validation against the executables; problems are de-duplicated because every instance of a
// swept stage repeats the stage's parameters.
#include "workflow_check.hpp"

#include <set>
#include <sstream>

namespace rodbead::pipeline {
namespace {

using json = nlohmann::json;

const std::set<std::string> kReservedOptions = {"in", "out", "seed", "help", "build-info"};

std::string kind_of(const json& value) {
  if (value.is_number_integer())
    return "an integer";
  if (value.is_number())
    return "a number";
  return std::string("a ") + value.type_name();
}

// Whether a value may replace what the scene has: same JSON type; an integer may stand where a
// number is, but not the other way round.
bool same_kind(const json& scene_has, const json& value) {
  if (scene_has.is_number_integer())
    return value.is_number_integer();
  if (scene_has.is_number())
    return value.is_number();
  if (scene_has.is_null())
    return true;
  return scene_has.type() == value.type();
}

class Checker {
public:
  Checker(const Workflow& workflow, ExecutableCatalog& catalog)
      : workflow_(workflow), catalog_(catalog) {}

  void check() {
    for (const auto& instance : workflow_.instances)
      check_instance(instance);
    if (!problems_.empty())
      throw InvalidWorkflow(workflow_.file, problems_);
  }

private:
  void add(const std::string& path, const std::string& message) {
    if (seen_.insert(path + "\n" + message).second)
      problems_.push_back({path, message});
  }

  void check_instance(const StageInstance& instance) {
    const ExecutableInfo* executable = catalog_.find(instance.executable);
    if (!executable) {
      add("/stages/" + pointer_token(instance.stage) + "/executable",
          catalog_.problem(instance.executable));
      return;
    }
    for (const auto& [key, value] : instance.params.items()) {
      const std::string path = instance.param_paths.at(key);
      if (instance.executable == kEngineExecutable)
        check_scene_parameter(instance, key, value, path);
      else
        check_option(*executable, key, value, path);
    }
    if (instance.seed && instance.executable != kEngineExecutable &&
        !executable->options.count("seed"))
      add("/stages/" + pointer_token(instance.stage),
          "a seed is given but '" + instance.executable + " --help' lists no --seed");
  }

  void check_scene_parameter(const StageInstance& instance, const std::string& key,
                             const json& value, const std::string& path) {
    if (key == "seed") {
      add(path, "set the seed with the stage's \"seed\" or \"seeds\" field, not as a parameter");
      return;
    }
    const json* scene_has = scene_value(*instance.scene, key);
    if (!scene_has) {
      add(path, "unknown parameter '" + key + "': the scene '" + instance.scene_path +
                    "' has no such key");
      return;
    }
    if (scene_has->is_object()) {
      add(path,
          "'" + key + "' is a section of the scene; set its keys one by one (" + key + ".NAME)");
      return;
    }
    if (!same_kind(*scene_has, value))
      add(path, "wrong type for '" + key + "': the scene has " + kind_of(*scene_has) + " (" +
                    scene_has->dump() + "), the workflow gives " + kind_of(value) + " (" +
                    value.dump() + ")");
  }

  void check_option(const ExecutableInfo& executable, const std::string& key, const json& value,
                    const std::string& path) {
    if (kReservedOptions.count(key)) {
      add(path, "'" + key + "' is set by the runner (inputs, output, seed), not as a parameter");
      return;
    }
    if (!executable.options.count(key)) {
      add(path,
          "unknown parameter '" + key + "': '" + executable.name + " --help' lists no --" + key);
      return;
    }
    if (value.is_object() || value.is_array() || value.is_null())
      add(path, "wrong type for '" + key +
                    "': an option takes a number, a string or a boolean, "
                    "not " +
                    kind_of(value) + " (" + value.dump() + ")");
  }

  const Workflow& workflow_;
  ExecutableCatalog& catalog_;
  std::vector<WorkflowProblem> problems_;
  std::set<std::string> seen_;
};

} // namespace

const json* scene_value(const json& scene, const std::string& dotted_key) {
  const json* node = &scene;
  std::istringstream parts(dotted_key);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node->is_object() || !node->contains(part))
      return nullptr;
    node = &(*node)[part];
  }
  return node;
}

void check_against_executables(const Workflow& workflow, ExecutableCatalog& catalog) {
  Checker(workflow, catalog).check();
}

} // namespace rodbead::pipeline
