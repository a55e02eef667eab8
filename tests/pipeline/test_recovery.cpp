// Failures and interruptions: a failing stage, a stage that kills itself with SIGKILL in the
// middle of writing its output, a runner killed with SIGKILL, and two runners on one results/.
// In every case nothing partial is indexed and the next run completes only what is unfinished.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "pipeline_test_support.hpp"

namespace rodbead::pipeline::testing {
namespace {

namespace fs = std::filesystem;

class Recovery : public PipelineTest {
protected:
  void SetUp() override {
    PipelineTest::SetUp();
    write_standard(standard_workflow());
  }

  std::int64_t artifacts() { return query_integer("SELECT COUNT(*) FROM artifacts"); }

  // `rodbead run` in a child process; returns its pid.
  pid_t run_in_child(std::vector<std::string> args) {
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      args.insert(args.begin(), path("workflow.json").string());
      _exit(rodbead("run", args));
    }
    return pid;
  }

  static int wait_exit(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  std::size_t files_in(const std::string& sub) {
    std::size_t count = 0;
    for (const auto& entry : fs::recursive_directory_iterator(path("results/" + sub)))
      count += entry.is_regular_file();
    return count;
  }
};

TEST_F(Recovery, FailedStageIsLoggedWithExitCodeAndStderrAndDownstreamSkipped) {
  setenv("RB_TEST_FAIL_SEED", "2", 1);
  EXPECT_EQ(rodbead("run", {path("workflow.json").string()}), 1);
  EXPECT_EQ(artifacts(), 2); // sim[seed=1], sum[seed=1]
  EXPECT_EQ(query_integer("SELECT exit_code FROM events WHERE kind = 'failed'"), 3);
  EXPECT_EQ(
      query_integer("SELECT COUNT(*) FROM events WHERE kind = 'failed' AND "
                    "json_extract(detail, '$.stderr_tail') LIKE '%asked to fail for seed 2%'"),
      1);
  EXPECT_EQ(query_integer("SELECT exit_status FROM stages WHERE stage = 't/sim[seed=2]'"), 3);
  std::string status;
  rodbead_captured("status", {path("workflow.json").string()}, status);
  EXPECT_NE(status.find("failed   sim[seed=2]"), std::string::npos) << status;
  unsetenv("RB_TEST_FAIL_SEED");
  EXPECT_EQ(rodbead("run", {path("workflow.json").string()}), 0);
  EXPECT_EQ(executions("simulate"), 3); // seed 1 once, seed 2 twice
  EXPECT_EQ(executions("sum"), 3);      // sum[seed=1] once, sum[seed=2] and total once
}

TEST_F(Recovery, ExitZeroWithoutOutputIsAFailure) {
  setenv("RB_TEST_SUM_NO_OUTPUT", "1", 1);
  EXPECT_EQ(rodbead("run", {path("workflow.json").string()}), 1);
  EXPECT_EQ(artifacts(), 2);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM events WHERE kind = 'failed' AND "
                          "json_extract(detail, '$.problem') LIKE '%no readable HDF5%'"),
            2);
}

TEST_F(Recovery, StageKilledMidWriteLeavesNothingIndexedAndRerunCompletes) {
  setenv("RB_TEST_DIE_SEED", "1", 1);
  EXPECT_EQ(rodbead("run", {path("workflow.json").string()}), 1);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM artifacts WHERE stage LIKE 't/sim[seed=1]'"), 0);
  EXPECT_EQ(
      query_integer("SELECT json_extract(detail, '$.signal') FROM events WHERE kind = 'failed'"),
      SIGKILL);
  EXPECT_EQ(files_in("store"), static_cast<std::size_t>(artifacts()));
  EXPECT_EQ(files_in("tmp"), 0u);
  unsetenv("RB_TEST_DIE_SEED");
  EXPECT_EQ(rodbead("run", {path("workflow.json").string()}), 0);
  EXPECT_EQ(artifacts(), 5);
  EXPECT_EQ(executions("simulate seed=2"), 1); // the finished stage was not redone
  EXPECT_EQ(read_values(stored_file("t/total")).size(), 4u);
}

TEST_F(Recovery, RunnerKilledMidStageLeavesNothingIndexedAndRerunCompletes) {
  setenv("RB_TEST_SLEEP_MS", "1500", 1);
  const pid_t runner = run_in_child({"-j", "2"});
  for (int i = 0; i < 200 && executions("simulate") < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(executions("simulate"), 2) << "the stages never started";
  kill(runner, SIGKILL);
  EXPECT_EQ(wait_exit(runner), 128 + SIGKILL);
  EXPECT_EQ(artifacts(), 0);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM events WHERE kind = 'started'"), 2);
  unsetenv("RB_TEST_SLEEP_MS");
  EXPECT_EQ(rodbead("run", {path("workflow.json").string()}), 0);
  EXPECT_EQ(artifacts(), 5);
  EXPECT_EQ(executions("simulate"), 4);
}

TEST_F(Recovery, TwoConcurrentRunnersNeitherCorruptNorDuplicate) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["seeds"] = {1, 2, 3, 4};
  write_standard(workflow);
  setenv("RB_TEST_SLEEP_MS", "150", 1);
  const pid_t first = run_in_child({"-j", "2"});
  const pid_t second = run_in_child({"-j", "2"});
  EXPECT_EQ(wait_exit(first), 0);
  EXPECT_EQ(wait_exit(second), 0);
  EXPECT_EQ(executions("simulate"), 4);
  EXPECT_EQ(executions("sum"), 5);
  EXPECT_EQ(artifacts(), 9);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM events WHERE kind = 'finished'"), 9);
  EXPECT_EQ(
      query_integer("SELECT COUNT(*) FROM pragma_integrity_check WHERE integrity_check = 'ok'"), 1);
  EXPECT_EQ(query_integer("SELECT COUNT(DISTINCT run_id) FROM events"), 2);
}

TEST_F(Recovery, ParallelStagesOverlap) {
  auto workflow = standard_workflow();
  workflow["stages"]["sim"]["seeds"] = {1, 2};
  write_standard(workflow);
  setenv("RB_TEST_SLEEP_MS", "300", 1);
  EXPECT_EQ(rodbead("run", {path("workflow.json").string(), "-j", "2"}), 0);
  // The second simulation started before the first finished.
  EXPECT_EQ(query_integer(
                "SELECT COUNT(*) FROM stages a JOIN stages b ON a.stage_run < b.stage_run "
                "WHERE a.stage LIKE 't/sim%' AND b.stage LIKE 't/sim%' AND b.started < a.finished"),
            1);
}

} // namespace
} // namespace rodbead::pipeline::testing
