// Shared plumbing of the pipeline commands.
#include "command_support.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <openssl/opensslv.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>

#include "build_info_json.hpp"
#include "workflow_check.hpp"

namespace rodbead::pipeline {

std::string Arguments::value_of(const std::string& option) {
  if (done())
    throw std::invalid_argument("option " + option + " needs a value");
  return next();
}

bool Arguments::take_common(CommonOptions& options) {
  if (peek() == "--results") {
    const std::string option = next();
    options.results_dir = value_of(option);
    return true;
  }
  if (peek() == "--bin") {
    const std::string option = next();
    options.bin_dirs.push_back(value_of(option));
    return true;
  }
  return false;
}

std::optional<Workflow> load_checked(const std::string& file, const std::string& preset,
                                     ExecutableCatalog& catalog) {
  try {
    Workflow workflow = load_workflow(file, preset);
    check_against_executables(workflow, catalog);
    return workflow;
  } catch (const InvalidWorkflow& invalid) {
    std::fprintf(stderr, "invalid workflow; nothing was run:\n%s", invalid.what());
    return std::nullopt;
  }
}

void print_plan(std::FILE* out, const Plan& plan, bool with_cached) {
  int would_run = 0;
  int cached = 0;
  for (const auto& stage : plan.stages) {
    if (!stage.selected)
      continue;
    const std::string& id = plan.workflow.instances[stage.instance].id;
    if (!stage.runs()) {
      ++cached;
      if (with_cached)
        std::fprintf(out, "cached  %s  %.12s\n", id.c_str(), stage.key.c_str());
      continue;
    }
    ++would_run;
    std::string reasons;
    for (const auto& reason : stage.reasons)
      reasons += (reasons.empty() ? "" : "; ") + reason;
    std::fprintf(out, "run     %s  %.12s  %s\n", id.c_str(), stage.key.c_str(), reasons.c_str());
  }
  std::fprintf(out, "%d to run, %d cached\n", would_run, cached);
}

nlohmann::json runner_info() {
  nlohmann::json info = nlohmann::json::parse(rodbead::build_info_json("rodbead", {"pipeline"}));
  info["sqlite_version"] = sqlite3_libversion();
  info["openssl_version"] = OPENSSL_VERSION_TEXT;
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  info["hdf5_runtime_version"] =
      std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
  return info;
}

int usage_error(const char* command, const std::string& message, const char* help) {
  std::fprintf(stderr, "rodbead %s: %s\n\n%s", command, message.c_str(), help);
  return kExitUsage;
}

int command_main(const char* command, const char* help, int argc, char** argv,
                 CommonOptions& common,
                 const std::function<void(Arguments&, const std::string&)>& take_argument,
                 const std::function<void()>& check_arguments, const std::function<int()>& run) {
  Arguments args(argc, argv);
  try {
    while (!args.done()) {
      if (args.take_common(common))
        continue;
      const std::string arg = args.next();
      if (arg == "--help" || arg == "-h") {
        std::fputs(help, stdout);
        return 0;
      }
      take_argument(args, arg);
    }
    if (check_arguments)
      check_arguments();
  } catch (const std::exception& error) {
    return usage_error(command, error.what(), help);
  }
  try {
    return run();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rodbead %s: %s\n", command, error.what());
    return kExitFailed;
  }
}

void reject_option(const std::string& arg) {
  if (!arg.empty() && arg[0] == '-')
    throw std::invalid_argument("unknown option '" + arg + "'");
}

void take_operand(std::string& operand, const std::string& arg) {
  reject_option(arg);
  if (!operand.empty())
    throw std::invalid_argument("unexpected argument '" + arg + "'");
  operand = arg;
}

bool lock_is_held(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return false;
  const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0;
  close(fd);
  return held;
}

} // namespace rodbead::pipeline
