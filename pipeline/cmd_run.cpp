// rodbead run: validate a workflow, plan it against the cache, and execute what must run.
#include <unistd.h>

#include <cstdio>
#include <mutex>

#include "command_support.hpp"
#include "executor.hpp"
#include "pipeline_commands.hpp"

namespace rodbead::pipeline {
namespace {

constexpr const char* kHelp = R"(usage: rodbead run WORKFLOW.json [options]

Validates the workflow (nothing runs if it is invalid), computes every stage's cache key, reuses
stored outputs whose key is unchanged and runs the rest, independent stages in parallel.

  --preset P       select preset P (default: the workflow's default_preset)
  -j N, --jobs N   run up to N stages (cores) at once (default 1)
  --dry-run        print what would run, with the part of the key that changed, and what is cached
  --only STAGE     rerun only STAGE (a stage name or instance id) from cached inputs
  --from STAGE     rerun STAGE and everything downstream of it, nothing else
  --force STAGE    recompute STAGE and everything downstream; run the rest of the workflow as usual
  --results DIR    results directory (default: results)
  --bin DIR        look for stage executables in DIR first (repeatable)
  --help           this text

--only, --from and --force may be repeated. Progress is shown when stdout is a terminal.
Exit status: 0 all stages done or cached, 1 a stage failed, 2 invalid workflow or usage.
)";

struct RunOptions {
  CommonOptions common;
  std::string workflow;
  std::string preset;
  int jobs = 1;
  bool dry_run = false;
  Selection selection;
};

int positive_integer(const std::string& text) {
  const bool digits =
      !text.empty() && text.size() < 6 && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoi(text) < 1)
    throw std::invalid_argument("-j needs a positive integer, not '" + text + "'");
  return std::stoi(text);
}

RunOptions parse(Arguments& args) {
  RunOptions options;
  while (!args.done()) {
    if (args.take_common(options.common))
      continue;
    const std::string arg = args.next();
    if (arg == "--preset") {
      options.preset = args.value_of(arg);
    } else if (arg == "-j" || arg == "--jobs" || arg.rfind("-j", 0) == 0) {
      options.jobs =
          positive_integer(arg.size() > 2 && arg[1] == 'j' ? arg.substr(2) : args.value_of(arg));
    } else if (arg == "--dry-run") {
      options.dry_run = true;
    } else if (arg == "--only") {
      options.selection.only.push_back(args.value_of(arg));
    } else if (arg == "--from") {
      options.selection.from.push_back(args.value_of(arg));
    } else if (arg == "--force") {
      options.selection.force.push_back(args.value_of(arg));
    } else if (!arg.empty() && arg[0] == '-') {
      throw std::invalid_argument("unknown option '" + arg + "'");
    } else if (options.workflow.empty()) {
      options.workflow = arg;
    } else {
      throw std::invalid_argument("unexpected argument '" + arg + "' (one workflow per run)");
    }
  }
  if (options.workflow.empty())
    throw std::invalid_argument("missing WORKFLOW.json");
  return options;
}

// A one-line display redrawn in place on a terminal; silent otherwise.
class ProgressLine {
public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  void draw(const Progress& p) {
    if (!enabled_)
      return;
    std::lock_guard lock(mutex_);
    std::printf("\r[%d/%d] done %d  running %d  cached %d  failed %d  skipped %d ",
                p.done + p.cached + p.failed + p.skipped, p.total, p.done.load(), p.running.load(),
                p.cached.load(), p.failed.load(), p.skipped.load());
    std::fflush(stdout);
  }
  void failure(const std::string& message) {
    std::lock_guard lock(mutex_);
    std::fprintf(stderr, "%sFAILED %s\n", enabled_ ? "\n" : "", message.c_str());
  }
  void finish() {
    if (enabled_)
      std::printf("\n");
  }

private:
  bool enabled_;
  std::mutex mutex_;
};

int run(const RunOptions& options, int argc, char** argv) {
  ExecutableCatalog catalog(options.common.bin_dirs);
  auto workflow = load_checked(options.workflow, options.preset, catalog);
  if (!workflow)
    return kExitUsage;
  Index index(options.common.results_dir);
  const Plan plan = make_plan(std::move(*workflow), catalog, index, options.selection);
  if (options.dry_run) {
    print_plan(stdout, plan, true);
    return 0;
  }
  for (const auto& stage : plan.stages)
    index.remember_executable(stage.executable->identity, stage.executable->name,
                              stage.executable->command.front(), stage.executable->build_info);
  const std::int64_t run_id =
      index.begin_run(plan.workflow.name, plan.workflow.preset,
                      nlohmann::json(std::vector<std::string>(argv, argv + argc)), runner_info());
  ProgressLine line(isatty(STDOUT_FILENO));
  ExecutorOptions executor;
  executor.jobs = options.jobs;
  executor.on_progress = [&](const Progress& progress) { line.draw(progress); };
  executor.on_failure = [&](const std::string& message) { line.failure(message); };
  Progress progress;
  const bool ok = execute_plan(plan, index, run_id, executor, progress);
  line.finish();
  std::printf("run %lld: %d done, %d cached, %d failed, %d skipped\n",
              static_cast<long long>(run_id), progress.done.load(), progress.cached.load(),
              progress.failed.load(), progress.skipped.load());
  return ok ? 0 : kExitFailed;
}

} // namespace

int run_main(int argc, char** argv) {
  Arguments args(argc, argv);
  RunOptions options;
  try {
    if (!args.done() && (args.peek() == "--help" || args.peek() == "-h")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    options = parse(args);
  } catch (const std::exception& error) {
    return usage_error("run", error.what(), kHelp);
  }
  try {
    return run(options, argc, argv);
  } catch (const InvalidWorkflow& invalid) {
    std::fprintf(stderr, "invalid selection; nothing was run:\n%s", invalid.what());
    return kExitUsage;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rodbead run: %s\n", error.what());
    return kExitFailed;
  }
}

} // namespace rodbead::pipeline
