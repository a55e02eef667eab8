// The pipeline test fixture.
#include "pipeline_test_support.hpp"

#include <sqlite3.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "pipeline_commands.hpp"
#include "stand_ins/h5_values.hpp"

namespace rodbead::pipeline::testing {
namespace fs = std::filesystem;

namespace {

const char* const kKnobs[] = {"RB_TEST_ENGINE_IDENTITY", "RB_TEST_FAIL_SEED",    "RB_TEST_DIE_SEED",
                              "RB_TEST_SLEEP_MS",        "RB_TEST_SUM_IDENTITY", "RB_TEST_SUM_FAIL",
                              "RB_TEST_SUM_NO_OUTPUT"};

} // namespace

void PipelineTest::SetUp() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  dir_ = fs::temp_directory_path() / ("rb-pipeline-" + std::to_string(getpid()) + "-" +
                                      info->test_suite_name() + "-" + info->name());
  fs::remove_all(dir_);
  fs::create_directories(dir_);
  for (const char* knob : kKnobs)
    unsetenv(knob);
  setenv("RB_TEST_COUNT_FILE", (dir_ / "executions.txt").c_str(), 1);
  write_json("scene.json", {{"n", 4}, {"value", 1.0}, {"seed", 0}, {"nested", {{"a", 1}}}});
}

void PipelineTest::TearDown() {
  for (const char* knob : kKnobs)
    unsetenv(knob);
  unsetenv("RB_TEST_COUNT_FILE");
  std::error_code ignored;
  fs::remove_all(dir_, ignored);
}

void PipelineTest::write_json(const std::string& name, const nlohmann::json& value) const {
  std::ofstream(dir_ / name) << value.dump(2);
}

nlohmann::ordered_json PipelineTest::standard_workflow() const {
  return nlohmann::ordered_json::parse(R"({
    "name": "t",
    "stages": {
      "sim": {"executable": "simulate", "scene": "scene.json", "params": {"value": 2.0},
              "seeds": [1, 2]},
      "sum": {"executable": "rb-test-sum", "inputs": {"traj": "sim"}, "params": {"scale": 2}},
      "total": {"executable": "rb-test-sum", "inputs": {"all": {"stage": "sum", "gather": "all"}}}
    }
  })");
}

void PipelineTest::write_standard(const nlohmann::ordered_json& workflow) {
  std::ofstream(dir_ / "workflow.json") << workflow.dump(2);
}

int PipelineTest::rodbead(const std::string& verb, std::vector<std::string> args) const {
  args.insert(args.begin(), verb);
  args.insert(args.end(), {"--results", results()});
  if (verb == "run" || verb == "status" || verb == "gc")
    args.insert(args.end(), {"--bin", RB_TEST_BIN_DIR});
  std::vector<char*> argv;
  for (auto& arg : args)
    argv.push_back(arg.data());
  const int argc = static_cast<int>(argv.size());
  argv.push_back(nullptr);
  if (verb == "run")
    return run_main(argc, argv.data());
  if (verb == "status")
    return status_main(argc, argv.data());
  if (verb == "audit")
    return audit_main(argc, argv.data());
  if (verb == "log")
    return log_main(argc, argv.data());
  if (verb == "gc")
    return gc_main(argc, argv.data());
  ADD_FAILURE() << "no pipeline command " << verb;
  return -1;
}

int PipelineTest::rodbead_captured(const std::string& verb, std::vector<std::string> args,
                                   std::string& out) const {
  ::testing::internal::CaptureStdout();
  const int status = rodbead(verb, std::move(args));
  std::fflush(stdout);
  out = ::testing::internal::GetCapturedStdout();
  return status;
}

int PipelineTest::executions(const std::string& prefix) const {
  std::ifstream in(dir_ / "executions.txt");
  int count = 0;
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0)
      ++count;
  return count;
}

std::int64_t PipelineTest::query_integer(const std::string& sql) const {
  sqlite3* db = nullptr;
  sqlite3_open_v2((dir_ / "results" / "index.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* statement = nullptr;
  std::int64_t value = -1;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK &&
      sqlite3_step(statement) == SQLITE_ROW)
    value = sqlite3_column_int64(statement, 0);
  else
    ADD_FAILURE() << "query failed: " << sql << ": " << sqlite3_errmsg(db);
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return value;
}

std::vector<double> PipelineTest::read_values(const std::string& file) const {
  try {
    return stand_in::read_values(file);
  } catch (const std::runtime_error& error) {
    ADD_FAILURE() << error.what();
    return {};
  }
}

std::string PipelineTest::stored_file(const std::string& stage) const {
  sqlite3* db = nullptr;
  sqlite3_open_v2((dir_ / "results" / "index.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* statement = nullptr;
  std::string file;
  sqlite3_prepare_v2(
      db,
      "SELECT file FROM artifacts WHERE key = (SELECT key FROM events WHERE stage = ? AND "
      "kind IN ('finished', 'cache_hit') ORDER BY event_id DESC LIMIT 1)",
      -1, &statement, nullptr);
  sqlite3_bind_text(statement, 1, stage.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(statement) == SQLITE_ROW)
    file = (dir_ / "results" / reinterpret_cast<const char*>(sqlite3_column_text(statement, 0)))
               .string();
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return file;
}

} // namespace rodbead::pipeline::testing
