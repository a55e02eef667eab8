// rodbead status: the state of every stage of a workflow against the cache, without running
// anything: cached, stale (with the part of its key that changed), failed, or running elsewhere.
#include <cstdio>
#include <map>

#include "command_support.hpp"
#include "pipeline_commands.hpp"

namespace rodbead::pipeline {
namespace {

constexpr const char* kHelp = R"(usage: rodbead status WORKFLOW.json [options]

Prints one line per stage instance: cached, stale (and which part of its cache key changed since
it last finished: a parameter with its old and new value, the executable, the seed, an input),
failed (its current key failed last time, with the exit code) or running (another runner holds
its lock), then a summary.

  --preset P       select preset P (default: the workflow's default_preset)
  --results DIR    results directory (default: results)
  --bin DIR        look for stage executables in DIR first (repeatable)
  --help           this text

Exit status: 0 when the workflow is valid, 2 when it is not or on bad usage.
)";

// The exit code of the stage's last event when that event is a failure of this key.
std::optional<std::int64_t> failed_last_time(Index& index, const PlannedStage& stage) {
  return index.with_database([&](sql::Database& db) -> std::optional<std::int64_t> {
    auto query = db.prepare("SELECT kind, key, exit_code FROM events WHERE stage = ? AND kind IN "
                            "('finished', 'cache_hit', 'failed') ORDER BY event_id DESC LIMIT 1");
    query.bind_all(stage.qualified);
    if (!query.step() || query.text(0) != "failed" || query.text(1) != stage.key)
      return std::nullopt;
    return query.integer(2);
  });
}

std::string describe(Index& index, const PlannedStage& stage, std::string& state) {
  if (!stage.runs()) {
    state = "cached";
    return "";
  }
  std::string reasons;
  for (const auto& reason : stage.reasons)
    reasons += (reasons.empty() ? "" : "; ") + reason;
  if (lock_is_held(index.lock_file(stage.key))) {
    state = "running";
  } else if (const auto exit_code = failed_last_time(index, stage)) {
    state = "failed";
    reasons = "exit " + std::to_string(*exit_code) + "; " + reasons;
  } else {
    state = "stale";
  }
  return reasons;
}

int status(const std::string& file, const std::string& preset, const CommonOptions& common) {
  ExecutableCatalog catalog(common.bin_dirs);
  auto workflow = load_checked(file, preset, catalog);
  if (!workflow)
    return kExitUsage;
  Index index(common.results_dir);
  const Plan plan = make_plan(std::move(*workflow), catalog, index, {});
  std::map<std::string, int> counts;
  for (const auto& stage : plan.stages) {
    std::string state;
    const std::string reasons = describe(index, stage, state);
    ++counts[state];
    std::printf("%-8s %s  %.12s%s%s\n", state.c_str(),
                plan.workflow.instances[stage.instance].id.c_str(), stage.key.c_str(),
                reasons.empty() ? "" : "  ", reasons.c_str());
  }
  std::printf("%zu stages:", plan.stages.size());
  for (const char* state : {"cached", "stale", "failed", "running"})
    std::printf(" %d %s", counts[state], state);
  std::printf("\n");
  return 0;
}

} // namespace

int status_main(int argc, char** argv) {
  CommonOptions common;
  std::string file;
  std::string preset;
  return command_main(
      "status", kHelp, argc, argv, common,
      [&](Arguments& args, const std::string& arg) {
        if (arg == "--preset")
          preset = args.value_of(arg);
        else
          take_operand(file, arg);
      },
      [&] {
        if (file.empty())
          throw std::invalid_argument("missing WORKFLOW.json");
      },
      [&] { return status(file, preset, common); });
}

} // namespace rodbead::pipeline
