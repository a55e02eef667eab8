// Every class of invalid workflow is reported with the file and the JSON pointer of the offending
// value, all problems at once, and nothing runs.
#include <fstream>

#include "executables.hpp"
#include "pipeline_test_support.hpp"
#include "workflow.hpp"
#include "workflow_check.hpp"

namespace rodbead::pipeline::testing {
namespace {

using nlohmann::ordered_json;

class Validation : public PipelineTest {
protected:
  // The problems loading (and checking) the workflow reports, as "PATH: message" lines.
  std::vector<WorkflowProblem> problems(const ordered_json& workflow,
                                        const std::string& preset = "") {
    write_standard(workflow);
    return problems_of_file(path("workflow.json").string(), preset);
  }

  std::vector<WorkflowProblem> problems_of_file(const std::string& file,
                                                const std::string& preset) {
    try {
      ExecutableCatalog catalog({RB_TEST_BIN_DIR});
      const Workflow loaded = load_workflow(file, preset);
      check_against_executables(loaded, catalog);
    } catch (const InvalidWorkflow& invalid) {
      EXPECT_NE(std::string(invalid.what()).find(file), std::string::npos);
      return invalid.problems();
    }
    return {};
  }

  // Expects a problem at exactly this JSON pointer whose message contains `words`.
  void expect_problem(const std::vector<WorkflowProblem>& found, const std::string& json_path,
                      const std::string& words) {
    for (const auto& problem : found)
      if (problem.json_path == json_path && problem.message.find(words) != std::string::npos)
        return;
    std::string all;
    for (const auto& problem : found)
      all += problem.json_path + ": " + problem.message + "\n";
    ADD_FAILURE() << "no problem at " << json_path << " mentioning '" << words << "'; got:\n"
                  << all;
  }
};

TEST_F(Validation, StandardWorkflowIsValid) {
  EXPECT_TRUE(problems(standard_workflow()).empty());
}

TEST_F(Validation, NotJson) {
  std::ofstream(path("broken.json")) << "{\"stages\": {";
  expect_problem(problems_of_file(path("broken.json").string(), ""), "", "not valid JSON");
}

TEST_F(Validation, MissingStagesAndUnknownTopLevelField) {
  const auto found = problems(ordered_json::parse(R"({"stagez": {}})"));
  expect_problem(found, "/stages", "missing");
  expect_problem(found, "/stagez", "unknown field");
}

TEST_F(Validation, UnknownStageFieldAndMissingExecutable) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["parms"] = ordered_json::object();
  workflow["stages"]["total"].erase("executable");
  const auto found = problems(workflow);
  expect_problem(found, "/stages/sum/parms", "unknown field 'parms'");
  expect_problem(found, "/stages/total/executable", "missing");
}

TEST_F(Validation, UnknownExecutable) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["executable"] = "rb-no-such-analysis";
  expect_problem(problems(workflow), "/stages/sum/executable",
                 "unknown executable 'rb-no-such-analysis'");
}

TEST_F(Validation, MissingInput) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["inputs"]["traj"] = "simulation";
  expect_problem(problems(workflow), "/stages/sum/inputs/traj", "no stage 'simulation'");
}

TEST_F(Validation, Cycle) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["inputs"]["back"] = "total";
  expect_problem(problems(workflow), "/stages/total/inputs/all", "cycle: sum -> total -> sum");
}

TEST_F(Validation, UnknownParameters) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["params"]["scal"] = 2;
  workflow["stages"]["sim"]["params"]["nested.b"] = 1;
  const auto found = problems(workflow);
  expect_problem(found, "/stages/sum/params/scal", "unknown parameter 'scal'");
  expect_problem(found, "/stages/sim/params/nested.b", "unknown parameter 'nested.b'");
}

// Structural problems are all reported together, before the executables are asked anything.
TEST_F(Validation, WrongStructuralTypes) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["seeds"] = {1, "two"};
  workflow["stages"]["total"]["params"] = "scale=2";
  workflow["stages"]["total"]["cores"] = 0;
  const auto found = problems(workflow);
  EXPECT_EQ(found.size(), 3u);
  expect_problem(found, "/stages/sim/seeds/1", "non-negative integer");
  expect_problem(found, "/stages/total/params", "must be an object");
  expect_problem(found, "/stages/total/cores", "positive integer");
}

TEST_F(Validation, WrongParameterTypes) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["params"]["n"] = 2.5;        // the scene has an integer
  workflow["stages"]["sum"]["params"]["scale"] = {1, 2}; // options are scalars
  const auto found = problems(workflow);
  expect_problem(found, "/stages/sim/params/n", "wrong type for 'n': the scene has an integer");
  expect_problem(found, "/stages/sum/params/scale", "wrong type");
}

TEST_F(Validation, SweepShapes) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["sweep"] = {{"grid", {{"value", 3}}}};
  workflow["stages"]["sum"]["sweep"] = {{"list", {{{"scale", 1}}, 7}}};
  const auto found = problems(workflow);
  expect_problem(found, "/stages/sim/sweep/grid/value", "non-empty array");
  expect_problem(found, "/stages/sum/sweep/list/1", "must be an object");
}

TEST_F(Validation, ReservedOptionsAndSceneSeed) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["params"]["out"] = "x.h5";
  workflow["stages"]["sim"]["params"]["seed"] = 3;
  const auto found = problems(workflow);
  expect_problem(found, "/stages/sum/params/out", "set by the runner");
  expect_problem(found, "/stages/sim/params/seed", "\"seeds\" field");
}

TEST_F(Validation, MissingSceneFile) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["scene"] = "no-such-scene.json";
  expect_problem(problems(workflow), "/stages/sim/scene", "not found");
}

TEST_F(Validation, Presets) {
  auto workflow = standard_workflow();
  workflow["presets"] = ordered_json::parse(
      R"({"smoke": {"sum": {"params": {"bogus": 1}}}, "small": {"nosuch": {"params": {}}},
          "paper": {}})");
  expect_problem(problems(workflow, "smoke"), "/presets/smoke/sum/params/bogus",
                 "unknown parameter 'bogus'");
  expect_problem(problems(workflow, "small"), "/presets/small/nosuch", "no stage 'nosuch'");
  expect_problem(problems(workflow, "huge"), "/presets",
                 "no preset 'huge' (known: smoke, small, paper)");
  EXPECT_TRUE(problems(workflow, "paper").empty());
}

TEST_F(Validation, InvalidWorkflowRunsNothing) {
  auto workflow = standard_workflow();
  workflow["stages"]["total"]["params"] = {{"scale", "x"}, {"nope", 1}};
  write_standard(workflow);
  EXPECT_EQ(rodbead("run", {path("workflow.json").string()}), 2);
  EXPECT_EQ(executions("simulate"), 0);
  EXPECT_FALSE(std::filesystem::exists(path("results/index.sqlite")));
}

} // namespace
} // namespace rodbead::pipeline::testing
