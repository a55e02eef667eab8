// The real executables end to end at smoke size: workflows/order_vs_beads.json (rodbead simulate
// over a small sweep, then rb-order over all runs), run, rerun fully cached, and audited. Skipped
// when the build has no engine or no rb-order (RB_REAL_BIN_DIR is then undefined).
#include "pipeline_test_support.hpp"

namespace rodbead::pipeline::testing {
namespace {

class EndToEnd : public PipelineTest {};

TEST_F(EndToEnd, SimulateThenOrderRunsCachesAndAudits) {
#ifndef RB_REAL_BIN_DIR
  GTEST_SKIP() << "rodbead simulate or rb-order is not built";
#else
  const std::string workflow = std::string(RB_SOURCE_DIR) + "/workflows/order_vs_beads.json";
  const std::vector<std::string> run = {workflow, "--preset", "smoke",        "-j",
                                        "2",      "--bin",    RB_REAL_BIN_DIR};
  ASSERT_EQ(rodbead("run", run), 0);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM artifacts"), 3); // 2 simulations + rb-order
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM stages WHERE exit_status = 0"), 3);
  ASSERT_EQ(rodbead("run", run), 0);
  EXPECT_EQ(query_integer("SELECT COUNT(*) FROM stages"), 3); // nothing recomputed
  std::string out;
  EXPECT_EQ(rodbead_captured("audit", {"order"}, out), 0) << out;
  EXPECT_NE(out.find("executable rb-order"), std::string::npos) << out;
  EXPECT_NE(out.find("\"beads.count\":10"), std::string::npos) << out;
  EXPECT_NE(out.find("source core "), std::string::npos) << out;
#endif
}

} // namespace
} // namespace rodbead::pipeline::testing
