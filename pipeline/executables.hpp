#pragma once
// The stage executables a workflow names, found on the search path and asked, once per run, for
// their identity (`--build-info`, one JSON line) and the options they accept (`--help`: every
// `--name` it mentions). The identity is the executable's part of every cache key.
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rodbead::pipeline {

struct ExecutableInfo {
  std::string name;                 // as in the workflow: "simulate" or "rb-<analysis>"
  std::vector<std::string> command; // argv prefix, e.g. {"/…/bin/rodbead", "simulate"}
  nlohmann::json build_info;        // the parsed --build-info answer
  std::string identity;             // build_info["identity"]
  std::set<std::string> options;    // the --options its --help mentions
};

class ExecutableCatalog {
public:
  // search_dirs are tried in order, then the directory of the running executable.
  explicit ExecutableCatalog(std::vector<std::string> search_dirs);

  // nullptr when the executable is not found or does not answer --build-info; problem() says why.
  // Thread-safe; each executable is queried once.
  const ExecutableInfo* find(const std::string& name);
  std::string problem(const std::string& name);

private:
  struct Entry {
    bool found = false;
    ExecutableInfo info;
    std::string problem;
  };
  Entry query(const std::string& name) const;

  std::vector<std::string> search_dirs_;
  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

// The directory holding the running executable (/proc/self/exe).
std::string own_directory();

} // namespace rodbead::pipeline
