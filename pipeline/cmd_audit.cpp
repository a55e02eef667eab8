// rodbead audit: the full lineage of a stored output, down to the scene parameters and seeds of
// the simulations it came from, with every executable's version, source hashes, compiler and
// libraries, host and time, and a re-verification of every file's SHA-256 along the way.
#include <cstdio>
#include <filesystem>
#include <set>

#include "command_support.hpp"
#include "index.hpp"
#include "pipeline_commands.hpp"
#include "sha256.hpp"

namespace rodbead::pipeline {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kHelp = R"(usage: rodbead audit TARGET [options]
       rodbead audit --all [options]

TARGET is a stored file (any path to it, or any file with the same SHA-256), an artifact key or a
unique prefix of one (at least 6 hex digits), or a stage (its name or instance id: every stored
output of it is audited). Prints the lineage tree: for each artifact its stage, parameters, seed,
executable (version, git SHA, source hashes, compiler, flags, HDF5), host, times, resources and
command, then its inputs, recursively. Every file is re-hashed.

  --all            verify the hash of every stored file instead (no lineage)
  --results DIR    results directory (default: results)
  --help           this text

Exit status: 0 when every file is present with its recorded hash, 1 when one is missing or
tampered with (or an input has been replaced since it was read), 2 on bad usage or unknown target.
)";

struct Auditor {
  Index& index;
  sql::Database& db;
  int problems = 0;
  std::set<std::string> shown;

  void line(int depth, const std::string& text) {
    std::printf("%*s%s\n", 2 * depth, "", text.c_str());
  }

  // "ok", "MISSING" or "TAMPERED (...)"; counts problems.
  std::string verify(const std::string& file, const std::string& sha256) {
    const std::string path = index.absolute(file);
    if (!fs::exists(path)) {
      ++problems;
      return "MISSING";
    }
    const std::string actual = sha256_file_hex(path);
    if (actual == sha256)
      return "ok";
    ++problems;
    return "TAMPERED (recorded " + sha256.substr(0, 16) + ", file now " + actual.substr(0, 16) +
           ")";
  }

  void executable(int depth, const std::string& identity) {
    auto query = db.prepare("SELECT name, path, build_info FROM executables WHERE identity = ?");
    query.bind_all(identity);
    if (!query.step()) {
      line(depth, "executable " + identity + " (no record)");
      return;
    }
    const json info = json::parse(query.text(2));
    line(depth, "executable " + query.text(0) + " (" + query.text(1) + ")");
    line(depth + 1, "version " + info.value("version", "?") + "  git " +
                        info.value("git_sha", "?") + "  identity " + identity);
    line(depth + 1, "compiler " + info.value("compiler", "?") + "  flags " +
                        info.value("flags", "?") + "  build " + info.value("build_type", "?") +
                        "  hdf5 " + info.value("hdf5_version", "?"));
    const json hashes = info.value("source_hashes", json::object());
    for (const auto& [component, hash] : hashes.items())
      line(depth + 1, "source " + component + " " + hash.get<std::string>());
  }

  void runner(int depth, std::int64_t run_id) {
    auto query = db.prepare("SELECT host, started, runner, preset FROM runs WHERE run_id = ?");
    query.bind_all(run_id);
    if (!query.step())
      return;
    const json info = json::parse(query.text(2));
    line(depth, "run " + std::to_string(run_id) + " on " + query.text(0) + " at " + query.text(1) +
                    " preset '" + query.text(3) + "' by rodbead " + info.value("version", "?") +
                    " (git " + info.value("git_sha", "?") + ", sqlite " +
                    info.value("sqlite_version", "?") + ", " + info.value("openssl_version", "?") +
                    ", hdf5 " + info.value("hdf5_runtime_version", "?") + ")");
  }

  void stage_details(int depth, std::int64_t stage_run) {
    auto query = db.prepare(
        "SELECT run_id, executable, params, seed, host, started, finished, wall_s, cpu_s, "
        "peak_rss_kb, exit_status, command FROM stages WHERE stage_run = ?");
    query.bind_all(stage_run);
    if (!query.step()) {
      ++problems;
      line(depth, "stage record " + std::to_string(stage_run) + " MISSING");
      return;
    }
    line(depth, "params " + query.text(2));
    line(depth, "seed " + (query.is_null(3) ? std::string("none") : query.text(3)));
    char resources[200];
    std::snprintf(resources, sizeof resources, "wall %.3f s  cpu %.3f s  peak %.1f MiB  exit %lld",
                  query.real(7), query.real(8), query.integer(9) / 1024.0,
                  static_cast<long long>(query.integer(10)));
    line(depth, "ran on " + query.text(4) + " from " + query.text(5) + " to " + query.text(6) +
                    "  " + resources);
    line(depth, "command " + query.text(11));
    executable(depth, query.text(1));
    runner(depth, query.integer(0));
  }

  void inputs(int depth, std::int64_t stage_run) {
    auto query = db.prepare(
        "SELECT input_name, position, input_key, input_sha256 FROM lineage WHERE stage_run = ? "
        "ORDER BY input_name, position");
    query.bind_all(stage_run);
    std::vector<std::tuple<std::string, std::int64_t, std::string, std::string>> rows;
    while (query.step())
      rows.emplace_back(query.text(0), query.integer(1), query.text(2), query.text(3));
    for (const auto& [name, position, key, sha256] : rows) {
      line(depth, "input " + name + "[" + std::to_string(position) + "] read " +
                      sha256.substr(0, 16) + ":");
      artifact(depth + 1, key, sha256);
    }
  }

  // expected_sha256: what a downstream stage read, "" for the audit target itself.
  void artifact(int depth, const std::string& key, const std::string& expected_sha256) {
    auto query = db.prepare("SELECT stage, file, sha256, size, created, stage_run FROM artifacts "
                            "WHERE key = ?");
    query.bind_all(key);
    if (!query.step()) {
      ++problems;
      line(depth, "artifact " + key + " NOT INDEXED (removed from the store)");
      return;
    }
    const std::string file = query.text(1);
    const std::string sha256 = query.text(2);
    const std::int64_t stage_run = query.integer(5);
    line(depth, "artifact " + key + "  stage " + query.text(0));
    line(depth + 1, "file " + index.absolute(file) + "  " + query.text(3) + " bytes  created " +
                        query.text(4));
    line(depth + 1, "sha256 " + sha256 + "  " + verify(file, sha256));
    if (!expected_sha256.empty() && expected_sha256 != sha256) {
      ++problems;
      line(depth + 1, "REPLACED since it was read (read " + expected_sha256.substr(0, 16) + ")");
    }
    if (!shown.insert(key).second) {
      line(depth + 1, "(lineage shown above)");
      return;
    }
    stage_details(depth + 1, stage_run);
    inputs(depth + 1, stage_run);
  }
};

std::vector<std::string> keys_where(sql::Database& db, const std::string& condition,
                                    const std::string& value) {
  auto query = db.prepare("SELECT key FROM artifacts WHERE " + condition + " ORDER BY stage");
  query.bind_all(value);
  std::vector<std::string> keys;
  while (query.step())
    keys.push_back(query.text(0));
  return keys;
}

std::vector<std::string> resolve(Index& index, sql::Database& db, const std::string& target) {
  if (fs::is_regular_file(target)) {
    const std::string absolute = fs::weakly_canonical(target).string();
    const std::string store = fs::weakly_canonical(index.results_dir()).string() + "/";
    if (absolute.rfind(store, 0) == 0) {
      auto keys = keys_where(db, "file = ?", absolute.substr(store.size()));
      if (!keys.empty())
        return keys;
    }
    return keys_where(db, "sha256 = ?", sha256_file_hex(target));
  }
  const bool hex =
      target.size() >= 6 && target.find_first_not_of("0123456789abcdef") == std::string::npos;
  if (hex)
    return keys_where(db, "key LIKE ? || '%'", target);
  auto keys = keys_where(db, "stage = ? OR stage LIKE '%/' || ?1", target);
  if (keys.empty())
    keys = keys_where(db, "stage LIKE '%/' || ? || '[%'", target);
  return keys;
}

int verify_all(Index& index, sql::Database& db) {
  Auditor auditor{index, db, 0, {}};
  auto query = db.prepare("SELECT key, stage, file, sha256 FROM artifacts ORDER BY stage");
  int count = 0;
  while (query.step()) {
    ++count;
    const std::string verdict = auditor.verify(query.text(2), query.text(3));
    if (verdict != "ok")
      std::printf("%s  %s  %s  %s\n", verdict.c_str(), query.text(0).c_str(), query.text(1).c_str(),
                  index.absolute(query.text(2)).c_str());
  }
  std::printf("%d stored files verified, %d problems\n", count, auditor.problems);
  return auditor.problems ? kExitFailed : 0;
}

int audit(const std::string& target, bool all, const CommonOptions& common) {
  Index index(common.results_dir);
  return index.with_database([&](sql::Database& db) {
    if (all)
      return verify_all(index, db);
    const auto keys = resolve(index, db, target);
    if (keys.empty()) {
      std::fprintf(stderr, "rodbead audit: '%s' matches no stored artifact in %s\n", target.c_str(),
                   index.results_dir().c_str());
      return kExitUsage;
    }
    Auditor auditor{index, db, 0, {}};
    for (const auto& key : keys)
      auditor.artifact(0, key, "");
    std::printf("%zu artifact(s) audited: %d problem(s)\n", keys.size(), auditor.problems);
    return auditor.problems ? kExitFailed : 0;
  });
}

} // namespace

int audit_main(int argc, char** argv) {
  CommonOptions common;
  std::string target;
  bool all = false;
  return command_main(
      "audit", kHelp, argc, argv, common,
      [&](Arguments&, const std::string& arg) {
        if (arg == "--all")
          all = true;
        else
          take_operand(target, arg);
      },
      [&] {
        if (target.empty() == !all)
          throw std::invalid_argument("give one TARGET or --all");
      },
      [&] { return audit(target, all, common); });
}

} // namespace rodbead::pipeline
