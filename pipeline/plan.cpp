// Keys in topological order, cache lookups, selection closure and reasons.
#include "plan.hpp"

#include <set>
#include <stdexcept>

#include "cache_key.hpp"

namespace rodbead::pipeline {
namespace {

std::vector<std::size_t> matching(const Workflow& workflow, const std::string& selector) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < workflow.instances.size(); ++i)
    if (workflow.instances[i].stage == selector || workflow.instances[i].id == selector)
      out.push_back(i);
  if (out.empty())
    throw InvalidWorkflow(workflow.file,
                          {{"/stages", "no stage or stage instance '" + selector + "' to select"}});
  return out;
}

// The instances selected and everything downstream of them (instances are in topological order).
std::set<std::size_t> with_downstream(const Workflow& workflow, std::set<std::size_t> chosen) {
  for (std::size_t i = 0; i < workflow.instances.size(); ++i)
    for (const auto& input : workflow.instances[i].inputs)
      for (std::size_t upstream : input.upstream)
        if (chosen.count(upstream))
          chosen.insert(i);
  return chosen;
}

std::set<std::size_t> select(const Workflow& workflow, const std::vector<std::string>& selectors) {
  std::set<std::size_t> out;
  for (const auto& selector : selectors)
    for (std::size_t i : matching(workflow, selector))
      out.insert(i);
  return out;
}

std::vector<std::string> reasons_for(Index& index, const PlannedStage& stage, bool has_artifact) {
  if (stage.forced)
    return {"forced"};
  if (has_artifact)
    return {"stored file missing or truncated"};
  const auto last = index.last_used_key(stage.qualified);
  if (!last)
    return {"new stage: never run"};
  if (*last == stage.key)
    return {"output no longer stored (removed)"};
  const auto before = index.key_parts_of(*last);
  if (!before)
    return {"previous key " + last->substr(0, 12) + " has no record"};
  auto changes = key_changes(*before, stage.key_parts);
  if (changes.empty())
    changes.push_back("key changed");
  return changes;
}

} // namespace

Plan make_plan(Workflow workflow, ExecutableCatalog& catalog, Index& index,
               const Selection& selection) {
  Plan plan;
  const std::set<std::size_t> only = select(workflow, selection.only);
  const std::set<std::size_t> from = with_downstream(workflow, select(workflow, selection.from));
  const std::set<std::size_t> force = with_downstream(workflow, select(workflow, selection.force));
  const bool restricted = !selection.only.empty() || !selection.from.empty();
  std::vector<std::string> keys;
  for (std::size_t i = 0; i < workflow.instances.size(); ++i) {
    const StageInstance& instance = workflow.instances[i];
    PlannedStage stage;
    stage.instance = i;
    stage.qualified = workflow.name + "/" + instance.id;
    stage.executable = catalog.find(instance.executable);
    if (!stage.executable)
      throw std::runtime_error(catalog.problem(instance.executable));
    stage.key_parts = key_parts(instance, *stage.executable, keys);
    stage.key = cache_key(stage.key_parts);
    keys.push_back(stage.key);
    const bool indexed = index.artifact(stage.key).has_value();
    stage.cached = indexed && index.has_stored(stage.key);
    stage.selected = !restricted || only.count(i) || from.count(i);
    stage.forced = only.count(i) || from.count(i) || force.count(i);
    if (stage.runs())
      stage.reasons = reasons_for(index, stage, indexed);
    plan.stages.push_back(std::move(stage));
  }
  for (const auto& stage : plan.stages) {
    if (!stage.runs())
      continue;
    for (const auto& input : workflow.instances[stage.instance].inputs)
      for (std::size_t upstream : input.upstream) {
        const PlannedStage& source = plan.stages[upstream];
        if (!source.runs() && !source.cached)
          throw std::runtime_error("stage " + workflow.instances[stage.instance].id +
                                   " reads input '" + input.name + "' from " +
                                   workflow.instances[upstream].id +
                                   ", which is not cached and not selected: run it first");
      }
  }
  plan.workflow = std::move(workflow);
  return plan;
}

} // namespace rodbead::pipeline
