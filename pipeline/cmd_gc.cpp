// rodbead gc: removes stored outputs that none of the given workflows (under any of their presets)
// refers to, stored files the index does not name, and temporary files no runner is writing. It
// always says what it removes; without --yes it removes nothing.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "command_support.hpp"
#include "index.hpp"
#include "pipeline_commands.hpp"

namespace rodbead::pipeline {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHelp = R"(usage: rodbead gc WORKFLOW.json... [options]

Lists, then (with --yes) removes: every stored artifact whose key none of the given workflows
produces under any of their presets (its index row goes, a `removed` event is logged), every file
in the store that the index does not name, and leftover temporary files of stages no runner is
executing. Do not run it while a runner works on other workflows in the same results directory.

  --yes            remove what is listed (default: only list it)
  --results DIR    results directory (default: results)
  --bin DIR        look for stage executables in DIR first (repeatable)
  --help           this text

Exit status: 0 on success, 2 when a workflow is invalid or on bad usage.
)";

std::vector<std::string> preset_names(const std::string& file) {
  std::ifstream in(file);
  const auto document = nlohmann::ordered_json::parse(in, nullptr, false);
  std::vector<std::string> names;
  if (document.is_object() && document.contains("presets") && document["presets"].is_object())
    for (const auto& [name, value] : document["presets"].items())
      names.push_back(name);
  if (names.empty())
    names.push_back("");
  return names;
}

bool referenced_keys(const std::vector<std::string>& workflows, const CommonOptions& common,
                     Index& index, std::set<std::string>& keys) {
  ExecutableCatalog catalog(common.bin_dirs);
  for (const auto& file : workflows)
    for (const auto& preset : preset_names(file)) {
      auto workflow = load_checked(file, preset, catalog);
      if (!workflow)
        return false;
      for (const auto& stage : make_plan(std::move(*workflow), catalog, index, {}).stages)
        keys.insert(stage.key);
    }
  return true;
}

std::string key_of(const fs::path& file) {
  const std::string name = file.filename().string();
  return name.substr(0, name.find('.'));
}

int gc(const std::vector<std::string>& workflows, bool yes, const CommonOptions& common) {
  Index index(common.results_dir);
  std::set<std::string> keep;
  if (!referenced_keys(workflows, common, index, keep))
    return kExitUsage;
  std::vector<ArtifactRow> unreferenced;
  std::set<std::string> indexed_files;
  index.with_database([&](sql::Database& db) {
    auto query =
        db.prepare("SELECT key, stage, file, sha256, size, created, stage_run FROM artifacts");
    while (query.step()) {
      ArtifactRow row{query.text(0),    query.text(1), query.text(2),   query.text(3),
                      query.integer(4), query.text(5), query.integer(6)};
      indexed_files.insert(row.file);
      if (!keep.count(row.key))
        unreferenced.push_back(row);
    }
  });
  std::vector<fs::path> stray;
  for (const auto& entry : fs::recursive_directory_iterator(index.absolute("store")))
    if (entry.is_regular_file() &&
        !indexed_files.count(fs::relative(entry.path(), index.results_dir()).string()))
      stray.push_back(entry.path());
  for (const auto& entry : fs::directory_iterator(index.absolute("tmp")))
    if (!lock_is_held(index.lock_file(key_of(entry.path()))))
      stray.push_back(entry.path());
  std::int64_t bytes = 0;
  for (const auto& row : unreferenced) {
    bytes += row.size;
    std::printf("remove artifact %s  %s  %s\n", row.key.c_str(), row.stage.c_str(),
                index.absolute(row.file).c_str());
  }
  for (const auto& path : stray) {
    std::error_code error;
    bytes += static_cast<std::int64_t>(fs::file_size(path, error));
    std::printf("remove unindexed file %s\n", path.c_str());
  }
  std::printf("%zu artifacts and %zu unindexed files, %lld bytes%s\n", unreferenced.size(),
              stray.size(), static_cast<long long>(bytes),
              yes ? ": removed" : ": run with --yes to remove them");
  if (!yes || (unreferenced.empty() && stray.empty()))
    return 0;
  const std::int64_t run_id = index.begin_run("gc", "", nlohmann::json(workflows), runner_info());
  for (const auto& row : unreferenced) {
    index.forget_artifact(run_id, row);
    fs::remove(index.absolute(row.file));
  }
  for (const auto& path : stray)
    fs::remove(path);
  return 0;
}

} // namespace

int gc_main(int argc, char** argv) {
  CommonOptions common;
  std::vector<std::string> workflows;
  bool yes = false;
  return command_main(
      "gc", kHelp, argc, argv, common,
      [&](Arguments&, const std::string& arg) {
        if (arg == "--yes") {
          yes = true;
        } else {
          reject_option(arg);
          workflows.push_back(arg);
        }
      },
      [&] {
        if (workflows.empty())
          throw std::invalid_argument("name the workflows whose outputs to keep");
      },
      [&] { return gc(workflows, yes, common); });
}

} // namespace rodbead::pipeline
