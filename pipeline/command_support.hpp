#pragma once
// What the pipeline commands share: the options every one of them takes (--results, --bin),
// the frame of their main functions, loading and checking a workflow with its errors printed,
// the plan table that `run --dry-run` and `status` print, and whether a runner holds a lock.
#include <cstdio>
#include <functional>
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

// The main function of a command other than `run`: consumes the arguments after the verb,
// --results and --bin into `common`, --help (or -h) by printing `help` and returning 0, every
// other argument by `take_argument` (which may read an option's value from the Arguments); then
// calls `check_arguments` (if given). A std::exception thrown while parsing is a usage error
// (the message and `help` on stderr, kExitUsage). Then returns what `run` returns; a
// std::exception thrown by it is printed as "rodbead COMMAND: message" and gives kExitFailed.
int command_main(const char* command, const char* help, int argc, char** argv,
                 CommonOptions& common,
                 const std::function<void(Arguments&, const std::string&)>& take_argument,
                 const std::function<void()>& check_arguments, const std::function<int()>& run);

// Throws std::invalid_argument "unknown option 'ARG'" when `arg` starts with '-'.
void reject_option(const std::string& arg);

// The command's one operand: stores `arg` in `operand`; throws std::invalid_argument when `arg`
// is an option (see reject_option) or when the operand was already given.
void take_operand(std::string& operand, const std::string& arg);

// Whether another process holds an exclusive flock on the file at `path` (false when there is
// no such file).
bool lock_is_held(const std::string& path);

} // namespace rodbead::pipeline
