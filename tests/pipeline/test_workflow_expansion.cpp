// Sweeps, seed lists, presets, mapped and gathered inputs expand into the intended instances.
#include <fstream>

#include "pipeline_test_support.hpp"
#include "workflow.hpp"

namespace rodbead::pipeline::testing {
namespace {

using nlohmann::ordered_json;

class Expansion : public PipelineTest {
protected:
  Workflow load(const std::string& text, const std::string& preset = "") {
    std::ofstream(path("w.json")) << text;
    return load_workflow(path("w.json").string(), preset);
  }

  static std::vector<std::string> ids(const Workflow& workflow, const std::string& stage) {
    std::vector<std::string> out;
    for (const auto& instance : workflow.instances)
      if (instance.stage == stage)
        out.push_back(instance.id);
    return out;
  }
};

TEST_F(Expansion, GridTimesSeeds) {
  const auto workflow = load(R"({"stages": {"sim": {"executable": "simulate",
      "scene": "scene.json", "sweep": {"grid": {"value": [1, 2], "n": [3, 4, 5]}},
      "seeds": [7, 8]}}})");
  const auto sims = ids(workflow, "sim");
  ASSERT_EQ(sims.size(), 12u);
  EXPECT_EQ(sims.front(), "sim[value=1,n=3,seed=7]");
  EXPECT_EQ(sims.back(), "sim[value=2,n=5,seed=8]");
  EXPECT_EQ(workflow.instances.back().params["n"], 5);
  EXPECT_EQ(*workflow.instances.back().seed, 8);
  EXPECT_EQ(workflow.instances.back().param_paths.at("n"), "/stages/sim/sweep/grid/n");
}

TEST_F(Expansion, ListSweep) {
  const auto workflow = load(R"({"stages": {"sim": {"executable": "simulate",
      "scene": "scene.json", "sweep": {"list": [{"value": 1, "n": 2}, {"value": 3, "n": 4}]}}}})");
  EXPECT_EQ(ids(workflow, "sim"),
            (std::vector<std::string>{"sim[value=1,n=2]", "sim[value=3,n=4]"}));
}

TEST_F(Expansion, MappedInputFollowsEachUpstreamInstance) {
  const auto workflow = load(R"({"stages": {
      "a": {"executable": "rb-test-sum", "inputs": {"x": "sim"}, "params": {"scale": 2}},
      "sim": {"executable": "simulate", "scene": "scene.json", "seeds": [1, 2, 3]}}})");
  EXPECT_EQ(ids(workflow, "a"), (std::vector<std::string>{"a[seed=1]", "a[seed=2]", "a[seed=3]"}));
  EXPECT_EQ(workflow.instances.front().stage, "sim"); // topological order, not file order
  EXPECT_EQ(workflow.instances[4].inputs.at(0).upstream, std::vector<std::size_t>{1});
}

TEST_F(Expansion, GatherOverSeedsKeepsTheOtherCoordinates) {
  const auto workflow = load(R"({"stages": {
      "sim": {"executable": "simulate", "scene": "scene.json",
              "sweep": {"grid": {"value": [1, 2]}}, "seeds": [1, 2, 3]},
      "mean": {"executable": "rb-test-sum", "inputs": {"x": {"stage": "sim", "gather": ["seed"]}}},
      "all": {"executable": "rb-test-sum", "inputs": {"x": {"stage": "mean", "gather": "all"}}}}})");
  EXPECT_EQ(ids(workflow, "mean"), (std::vector<std::string>{"mean[value=1]", "mean[value=2]"}));
  EXPECT_EQ(workflow.instances[6].inputs.at(0).upstream, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(ids(workflow, "all"), std::vector<std::string>{"all"});
  EXPECT_EQ(workflow.instances.back().inputs.at(0).upstream.size(), 2u);
}

TEST_F(Expansion, TwoInputsFromOneSweepAreZippedByCoordinates) {
  const auto workflow = load(R"({"stages": {
      "sim": {"executable": "simulate", "scene": "scene.json", "seeds": [1, 2]},
      "a": {"executable": "rb-test-sum", "inputs": {"x": "sim"}},
      "b": {"executable": "rb-test-sum", "inputs": {"x": "sim", "y": "a"}}}})");
  EXPECT_EQ(ids(workflow, "b"), (std::vector<std::string>{"b[seed=1]", "b[seed=2]"}));
}

TEST_F(Expansion, PresetPatchesParametersAndSeeds) {
  const std::string text = R"({"default_preset": "smoke",
      "presets": {"smoke": {"sim": {"params": {"n": 2}, "seeds": [1]}},
                  "paper": {"sim": {"params": {"n": 1000}}}},
      "stages": {"sim": {"executable": "simulate", "scene": "scene.json", "params": {"n": 10},
                         "seeds": [1, 2, 3]}}})";
  const auto smoke = load(text);
  EXPECT_EQ(smoke.preset, "smoke");
  ASSERT_EQ(smoke.instances.size(), 1u);
  EXPECT_EQ(smoke.instances[0].params["n"], 2);
  EXPECT_EQ(smoke.instances[0].param_paths.at("n"), "/presets/smoke/sim/params/n");
  const auto paper = load(text, "paper");
  EXPECT_EQ(paper.instances.size(), 3u);
  EXPECT_EQ(paper.instances[0].params["n"], 1000);
}

} // namespace
} // namespace rodbead::pipeline::testing
