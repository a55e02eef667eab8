// Executable lookup and the per-run cache of --build-info and --help answers.
#include "executables.hpp"

#include <unistd.h>

#include <filesystem>
#include <regex>

#include "process.hpp"
#include "workflow.hpp"

namespace rodbead::pipeline {
namespace fs = std::filesystem;

std::string own_directory() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? std::string(".") : self.parent_path().string();
}

ExecutableCatalog::ExecutableCatalog(std::vector<std::string> search_dirs)
    : search_dirs_(std::move(search_dirs)) {
  search_dirs_.push_back(own_directory());
}

const ExecutableInfo* ExecutableCatalog::find(const std::string& name) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(name);
  if (it == entries_.end())
    it = entries_.emplace(name, query(name)).first;
  return it->second.found ? &it->second.info : nullptr;
}

std::string ExecutableCatalog::problem(const std::string& name) {
  find(name);
  std::lock_guard lock(mutex_);
  return entries_[name].problem;
}

ExecutableCatalog::Entry ExecutableCatalog::query(const std::string& name) const {
  Entry entry;
  const bool engine = name == kEngineExecutable;
  const std::string file = engine ? "rodbead" : name;
  if (file.empty() || file.find('/') != std::string::npos) {
    entry.problem = "'" + name + "' is not an executable name (give a name, not a path)";
    return entry;
  }
  std::string path;
  for (const auto& dir : search_dirs_) {
    const fs::path candidate = fs::path(dir) / file;
    if (access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) {
      path = fs::absolute(candidate).lexically_normal().string();
      break;
    }
  }
  if (path.empty()) {
    std::string dirs;
    for (const auto& dir : search_dirs_)
      dirs += (dirs.empty() ? "" : ", ") + dir;
    entry.problem = "unknown executable '" + name + "': no '" + file + "' in " + dirs;
    return entry;
  }
  entry.info.name = name;
  entry.info.command =
      engine ? std::vector<std::string>{path, "simulate"} : std::vector<std::string>{path};
  auto with = [&](const char* flag) {
    auto argv = entry.info.command;
    argv.push_back(flag);
    return argv;
  };
  const CapturedOutput build_info = capture_output(with("--build-info"));
  try {
    entry.info.build_info = nlohmann::json::parse(build_info.out);
    entry.info.identity = entry.info.build_info.at("identity").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    entry.problem = "'" + path + " --build-info' did not print a JSON object with an identity";
    return entry;
  }
  if (build_info.exit_code != 0) {
    entry.problem =
        "'" + path + " --build-info' exited with status " + std::to_string(build_info.exit_code);
    return entry;
  }
  const std::string help = capture_output(with("--help")).out;
  static const std::regex option(R"(--([A-Za-z][A-Za-z0-9_.-]*))");
  for (auto it = std::sregex_iterator(help.begin(), help.end(), option);
       it != std::sregex_iterator(); ++it)
    entry.info.options.insert((*it)[1].str());
  entry.found = true;
  return entry;
}

} // namespace rodbead::pipeline
