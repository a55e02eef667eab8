// Cache semantics of `rodbead run`: a hit for an unchanged key, a miss for a change in each part
// of the key (parameter, scene, seed, executable, input), recomputation of exactly the stages
// downstream of a change, and the --only / --from / --force selections.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "pipeline_test_support.hpp"

namespace rodbead::pipeline::testing {
namespace {

class RunCache : public PipelineTest {
protected:
  void SetUp() override {
    PipelineTest::SetUp();
    write_standard(standard_workflow());
    ASSERT_EQ(rodbead("run", {path("workflow.json").string()}), 0);
    ASSERT_EQ(executions("simulate"), 2);
    ASSERT_EQ(executions("sum"), 3);
  }

  // Reruns the workflow (after an edit) and returns {simulations, sums} executed by that run.
  std::pair<int, int> rerun(std::vector<std::string> extra = {}) {
    const int sims = executions("simulate");
    const int sums = executions("sum");
    extra.insert(extra.begin(), path("workflow.json").string());
    EXPECT_EQ(rodbead("run", extra), 0);
    return {executions("simulate") - sims, executions("sum") - sums};
  }

  std::string status_output() {
    std::string out;
    EXPECT_EQ(rodbead_captured("status", {path("workflow.json").string()}, out), 0);
    return out;
  }
};

TEST_F(RunCache, FirstRunStoresCorrectOutputs) {
  // sim[seed=s] = 2 + 0.001 s i; sum = 2 sim; total = sum over seeds: 8, 8.006, 8.012, 8.018.
  const auto total = read_values(stored_file("t/total"));
  ASSERT_EQ(total.size(), 4u);
  EXPECT_DOUBLE_EQ(total[0], 8.0);
  EXPECT_NEAR(total[3], 8.018, 1e-12);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM artifacts"), 5);
}

TEST_F(RunCache, UnchangedWorkflowIsEntirelyCached) {
  EXPECT_EQ(rerun(), std::make_pair(0, 0));
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM events WHERE run_id = 2 AND kind = 'cache_hit'"),
            5);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM events WHERE run_id = 2 AND kind = 'started'"), 0);
}

TEST_F(RunCache, ParameterChangeRerunsTheStageAndDownstreamOnly) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["params"]["scale"] = 3;
  write_standard(workflow);
  const std::string status = status_output();
  EXPECT_NE(status.find("stale    sum[seed=1]"), std::string::npos) << status;
  EXPECT_NE(status.find("param scale: 2 -> 3"), std::string::npos) << status;
  EXPECT_NE(status.find("input all:"), std::string::npos) << status;
  EXPECT_NE(status.find("cached   sim[seed=1]"), std::string::npos) << status;
  EXPECT_EQ(rerun(), std::make_pair(0, 3));
  EXPECT_DOUBLE_EQ(read_values(stored_file("t/total"))[0], 12.0);
}

TEST_F(RunCache, IntegralFloatAndIntegerAreTheSameParameter) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["params"]["scale"] = 2.0;
  write_standard(workflow);
  EXPECT_EQ(rerun(), std::make_pair(0, 0));
}

TEST_F(RunCache, SceneFileEditIsAParameterChange) {
  write_json("scene.json", {{"n", 4}, {"value", 1.0}, {"seed", 0}, {"nested", {{"a", 5}}}});
  EXPECT_NE(status_output().find("param nested.a: 1 -> 5"), std::string::npos);
  EXPECT_EQ(rerun(), std::make_pair(2, 3));
}

TEST_F(RunCache, SeedChangeIsAKeyChange) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"].erase("seeds");
  workflow["stages"]["sim"]["seed"] = 7;
  write_standard(workflow);
  rerun();
  workflow["stages"]["sim"]["seed"] = 8;
  write_standard(workflow);
  EXPECT_NE(status_output().find("seed: 7 -> 8"), std::string::npos);
  EXPECT_EQ(rerun(), std::make_pair(1, 2));
}

TEST_F(RunCache, NewSeedInAListRunsOnlyThatSeedAndWhatReadsIt) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["seeds"] = {1, 2, 3};
  write_standard(workflow);
  EXPECT_NE(status_output().find("sim[seed=3]  "), std::string::npos);
  EXPECT_EQ(rerun(), std::make_pair(1, 2)); // sum[seed=3] and total
}

TEST_F(RunCache, AnalysisIdentityChangeRerunsAnalysesNotSimulations) {
  setenv("RB_TEST_SUM_IDENTITY", "-v2", 1);
  EXPECT_NE(status_output().find("executable rb-test-sum: identity sum-v1 -> sum-v1-v2"),
            std::string::npos);
  EXPECT_EQ(rerun(), std::make_pair(0, 3));
}

TEST_F(RunCache, EngineIdentityChangeRerunsEverything) {
  setenv("RB_TEST_ENGINE_IDENTITY", "-v2", 1);
  EXPECT_EQ(rerun(), std::make_pair(2, 3));
}

TEST_F(RunCache, UpstreamChangeIsReportedAsAnInputChange) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["params"]["value"] = 3.0;
  write_standard(workflow);
  const std::string status = status_output();
  EXPECT_NE(status.find("param value: 2 -> 3"), std::string::npos) << status;
  EXPECT_NE(status.find("input traj:"), std::string::npos) << status;
  EXPECT_EQ(rerun(), std::make_pair(2, 3));
}

TEST_F(RunCache, OnlyRerunsOneStageFromCachedInputs) {
  EXPECT_EQ(rerun({"--only", "sum"}), std::make_pair(0, 2));
  EXPECT_EQ(rerun({"--only", "sum[seed=1]"}), std::make_pair(0, 1));
}

TEST_F(RunCache, OnlyRefusesInputsThatAreNotCached) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["params"]["value"] = 5.0;
  write_standard(workflow);
  EXPECT_NE(rodbead("run", {path("workflow.json").string(), "--only", "sum"}), 0);
  EXPECT_EQ(executions("sum"), 3);
}

TEST_F(RunCache, ForceRecomputesTheStageAndEverythingDownstream) {
  EXPECT_EQ(rerun({"--force", "sim[seed=1]"}), std::make_pair(1, 2));
  EXPECT_EQ(rerun({"--force", "sim"}), std::make_pair(2, 3));
}

TEST_F(RunCache, FromRunsTheStageAndDownstreamButNothingElse) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["params"]["value"] = 5.0; // sim is now stale but not selected
  write_standard(workflow);
  const int sims = executions("simulate");
  EXPECT_NE(rodbead("run", {path("workflow.json").string(), "--from", "sum"}), 0);
  EXPECT_EQ(executions("simulate"), sims);
  write_standard(standard_workflow());
  EXPECT_EQ(rerun({"--from", "sum"}), std::make_pair(0, 3));
}

TEST_F(RunCache, UnknownSelectionIsRejected) {
  EXPECT_EQ(rodbead("run", {path("workflow.json").string(), "--only", "nosuch"}), 2);
}

TEST_F(RunCache, DryRunRunsNothingAndSaysWhy) {
  auto workflow = standard_workflow();
  workflow["stages"]["sum"]["params"]["scale"] = 4;
  write_standard(workflow);
  std::string out;
  EXPECT_EQ(rodbead_captured("run", {path("workflow.json").string(), "--dry-run"}, out), 0);
  EXPECT_NE(out.find("param scale: 2 -> 4"), std::string::npos) << out;
  EXPECT_NE(out.find("3 to run, 2 cached"), std::string::npos) << out;
  EXPECT_EQ(executions("sum"), 3);
}

TEST_F(RunCache, DeletedStoredFileIsRecomputed) {
  std::filesystem::remove(stored_file("t/sim[seed=1]"));
  EXPECT_NE(status_output().find("stored file missing"), std::string::npos);
  EXPECT_EQ(rerun(), std::make_pair(1, 0)); // same bytes, so downstream keys are unchanged
}

} // namespace
} // namespace rodbead::pipeline::testing
