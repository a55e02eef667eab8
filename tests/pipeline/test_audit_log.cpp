// Provenance: audit prints the lineage down to the scene parameters and seeds and re-verifies
// every file (tampered or missing -> non-zero exit); the event log is append-only and the cache
// state is derivable from it; log filters; gc removes only what no workflow refers to.
#include <filesystem>
#include <fstream>

#include "pipeline_test_support.hpp"
#include "sqlite.hpp"

namespace rodbead::pipeline::testing {
namespace {

namespace fs = std::filesystem;

class Provenance : public PipelineTest {
protected:
  void SetUp() override {
    PipelineTest::SetUp();
    write_standard(standard_workflow());
    ASSERT_EQ(rodbead("run", {path("workflow.json").string()}), 0);
  }
};

TEST_F(Provenance, AuditPrintsFullLineage) {
  std::string out;
  EXPECT_EQ(rodbead_captured("audit", {"total"}, out), 0) << out;
  for (const char* expected :
       {"stage t/total", "stage t/sum[seed=1]", "stage t/sim[seed=2]", "\"value\":2",
        "\"nested.a\":1", "seed 2", "executable simulate", "identity engine-v1",
        "executable rb-test-sum", "source stand_in", "compiler test", "sqlite 3.", "ran on ",
        "input all[1]", "input traj[0]", "0 problem(s)"})
    EXPECT_NE(out.find(expected), std::string::npos) << "missing '" << expected << "' in\n" << out;
}

TEST_F(Provenance, AuditFindsArtifactByFileAndByKeyPrefix) {
  std::string out;
  const std::string file = stored_file("t/sum[seed=1]");
  EXPECT_EQ(rodbead_captured("audit", {file}, out), 0);
  EXPECT_NE(out.find("stage t/sum[seed=1]"), std::string::npos) << out;
  const std::string key = fs::path(file).stem().string();
  EXPECT_EQ(rodbead_captured("audit", {key.substr(0, 10)}, out), 0);
  EXPECT_NE(out.find("artifact " + key), std::string::npos);
  EXPECT_EQ(rodbead_captured("audit", {"no-such-target"}, out), 2);
}

TEST_F(Provenance, AuditCatchesTamperedAndMissingFiles) {
  const std::string sim = stored_file("t/sim[seed=1]");
  fs::permissions(sim, fs::perms::owner_write, fs::perm_options::add);
  std::fstream(sim, std::ios::in | std::ios::out | std::ios::binary).seekp(100).put('\x7f');
  std::string out;
  EXPECT_EQ(rodbead_captured("audit", {"total"}, out), 1);
  EXPECT_NE(out.find("TAMPERED"), std::string::npos) << out;
  fs::remove(stored_file("t/sum[seed=2]"));
  EXPECT_EQ(rodbead_captured("audit", {"--all"}, out), 1);
  EXPECT_NE(out.find("MISSING"), std::string::npos) << out;
  EXPECT_NE(out.find("2 problems"), std::string::npos) << out;
}

TEST_F(Provenance, EventLogIsAppendOnly) {
  sql::Database db(path("results/index.sqlite").string());
  EXPECT_THROW(db.execute("UPDATE events SET kind = 'finished'"), sql::Error);
  EXPECT_THROW(db.execute("DELETE FROM events"), sql::Error);
}

TEST_F(Provenance, CacheStateIsDerivableFromTheEventLog) {
  ASSERT_EQ(rodbead("run", {path("workflow.json").string(), "--force", "sum[seed=1]"}), 0);
  // Keys whose latest finished/removed event is `finished` are exactly the indexed artifacts.
  const char* derived =
      "SELECT COUNT(*) FROM (SELECT key FROM events e WHERE kind IN ('finished', 'removed') AND "
      "event_id = (SELECT MAX(event_id) FROM events WHERE key = e.key AND kind IN ('finished', "
      "'removed')) AND kind = 'finished')";
  EXPECT_EQ(query_integer(derived), 5);
  EXPECT_EQ(query_integer(std::string(derived) + " WHERE key NOT IN (SELECT key FROM artifacts)"),
            0);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM events WHERE kind = 'planned'"), 10);
}

TEST_F(Provenance, LogFiltersByStageAndKind) {
  std::string out;
  EXPECT_EQ(rodbead_captured("log", {"--stage", "sim[seed=2]", "--kind", "finished"}, out), 0);
  EXPECT_NE(out.find("finished   t/sim[seed=2]"), std::string::npos) << out;
  EXPECT_EQ(out.find("sum"), std::string::npos) << out;
  EXPECT_EQ(rodbead_captured("log", {"--since", "2999"}, out), 0);
  EXPECT_TRUE(out.empty()) << out;
}

TEST_F(Provenance, GcRemovesOnlyWhatNoWorkflowRefersTo) {
  auto changed = standard_workflow();
  changed["stages"]["sum"]["params"]["scale"] = 5;
  write_standard(changed);
  ASSERT_EQ(rodbead("run", {path("workflow.json").string()}), 0); // 3 new artifacts
  std::string out;
  EXPECT_EQ(rodbead_captured("gc", {path("workflow.json").string()}, out), 0);
  EXPECT_NE(out.find("3 artifacts and 0 unindexed files"), std::string::npos) << out;
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM artifacts"), 8); // listed, not removed
  EXPECT_EQ(rodbead_captured("gc", {path("workflow.json").string(), "--yes"}, out), 0);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM artifacts"), 5);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM events WHERE kind = 'removed'"), 3);
  EXPECT_EQ(rodbead_captured("audit", {"--all"}, out), 0) << out;
  const int sums = executions("sum");
  ASSERT_EQ(rodbead("run", {path("workflow.json").string()}), 0);
  EXPECT_EQ(executions("sum"), sums); // what the workflow uses survived
}

} // namespace
} // namespace rodbead::pipeline::testing
