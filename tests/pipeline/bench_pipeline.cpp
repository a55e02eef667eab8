// The runner-overhead benchmark (docs/BENCHMARKS.md, "Pipeline"): a workflow of N stand-in
// simulate stages (one seed each) is run once with -j1 (every stage executed), then again (every
// stage cached). Prints one JSON line: wall times, the per-stage overhead of the runner on top of
// the stage processes' own wall time, and the event log's size per stage.
// usage: bench_pipeline [N] (default 1000)
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline_commands.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double timed_run(const std::vector<std::string>& arguments) {
  std::vector<std::string> args = arguments;
  std::vector<char*> argv;
  for (auto& arg : args)
    argv.push_back(arg.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const int status = rodbead::pipeline::run_main(static_cast<int>(args.size()), argv.data());
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (status != 0)
    std::fprintf(stderr, "run failed with status %d\n", status);
  return wall;
}

double query(const fs::path& db_path, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* statement = nullptr;
  sqlite3_prepare_v2(db, sql, -1, &statement, nullptr);
  double value = sqlite3_step(statement) == SQLITE_ROW ? sqlite3_column_double(statement, 0) : -1;
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return value;
}

} // namespace

int main(int argc, char** argv) {
  const int stages = argc > 1 ? std::stoi(argv[1]) : 1000;
  const fs::path dir =
      fs::temp_directory_path() / ("rb-bench-pipeline-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << json{{"n", 4}, {"value", 1.0}, {"seed", 0}}.dump();
  json seeds = json::array();
  for (int s = 0; s < stages; ++s)
    seeds.push_back(s);
  json workflow = {
      {"name", "bench"},
      {"stages",
       {{"sim", {{"executable", "simulate"}, {"scene", "scene.json"}, {"seeds", seeds}}}}}};
  std::ofstream(dir / "workflow.json") << workflow.dump();
  const std::vector<std::string> run = {"run",       (dir / "workflow.json").string(),
                                        "--results", (dir / "results").string(),
                                        "--bin",     RB_TEST_BIN_DIR};
  const double executed = timed_run(run);
  const double cached = timed_run(run);
  const fs::path db = dir / "results" / "index.sqlite";
  const double stage_wall = query(db, "SELECT SUM(wall_s) FROM stages");
  const double event_bytes =
      query(db, "SELECT SUM(length(time) + length(kind) + length(stage) + length(key) + "
                "IFNULL(length(detail), 0) + 16) FROM events");
  const double events = query(db, "SELECT COUNT(*) FROM events");
  const json result = {{"stages", stages},
                       {"executed_run_s", executed},
                       {"executed_overhead_ms_per_stage", 1e3 * (executed - stage_wall) / stages},
                       {"stage_process_ms_per_stage", 1e3 * stage_wall / stages},
                       {"cached_run_s", cached},
                       {"cached_ms_per_stage", 1e3 * cached / stages},
                       {"events_per_stage", events / stages},
                       {"event_bytes_per_stage", event_bytes / stages},
                       {"index_bytes_per_stage", static_cast<double>(fs::file_size(db)) / stages}};
  std::puts(result.dump().c_str());
  fs::remove_all(dir);
  return 0;
}
