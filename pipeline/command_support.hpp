#pragma once
// What the pipeline commands share: the options every one of them takes (--results, --bin),
// loading and checking a workflow with its errors printed, and the plan table that
// `run --dry-run` and `status` print.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "executables.hpp"
#include "plan.hpp"

namespace rodbead::pipeline {

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

struct CommonOptions {
  std::string results_dir = "results";
  std::vector<std::string> bin_dirs; // searched for stage executables before rodbead's own dir
};

// Arguments after the verb, consumed left to right.
class Arguments {
public:
  Arguments(int argc, char** argv) : args_(argv + 1, argv + argc) {}
  bool done() const { return position_ >= args_.size(); }
  const std::string& peek() const { return args_[position_]; }
  std::string next() { return args_[position_++]; }
  // The value after an option; throws std::invalid_argument quoting the option when missing.
  std::string value_of(const std::string& option);
  // Consumes --results DIR and --bin DIR; true if the current argument was one of them.
  bool take_common(CommonOptions& options);

private:
  std::vector<std::string> args_;
  std::size_t position_ = 0;
};

// Loads, validates and checks a workflow against its executables; on failure prints every
// problem to stderr and returns nullopt.
std::optional<Workflow> load_checked(const std::string& file, const std::string& preset,
                                     ExecutableCatalog& catalog);

// One line per selected stage: "run    ID  reason; reason" or "cached ID".
void print_plan(std::FILE* out, const Plan& plan, bool with_cached);

// The runner's own identity, stamped into every run row.
nlohmann::json runner_info();

int usage_error(const char* command, const std::string& message, const char* help);

} // namespace rodbead::pipeline
