#pragma once
// The command-line convention shared by every rb-<name> analysis (compile.cc style): a kHelp
// string, strict argument checks (unknown options, missing or malformed values and repeated
// single-valued options are errors), `--help`, `--build-info`, and an exit status that is 0 only
// on success. Keeping it in one place makes the analyses agree on it.
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace rodbead::reader {

struct OptionSpec {
  std::string name;        // e.g. "--in"
  bool repeatable = false; // may be given several times (e.g. --in)
  bool flag = false;       // takes no value
};

class CommandLine {
public:
  // Throws std::invalid_argument on an unknown option, a missing value or a repeated option.
  CommandLine(int argc, const char* const* argv, const std::vector<OptionSpec>& specs);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  const std::vector<std::string>& all(const std::string& name) const; // empty if absent
  std::string text(const std::string& name) const;                    // required
  std::string text(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name, double fallback) const;
  long integer(const std::string& name, long fallback) const;

private:
  std::map<std::string, std::vector<std::string>> values_;
};

// Runs an analysis main: prints kHelp for --help and the build info for --build-info (both alone
// on the command line), otherwise calls body; any exception becomes "<executable>: error: ..."
// on stderr and exit status 1.
int run_analysis(int argc, const char* const* argv, const std::string& executable,
                 const std::string& help, const std::function<std::string()>& build_info,
                 const std::function<void(int, const char* const*)>& body);

} // namespace rodbead::reader
