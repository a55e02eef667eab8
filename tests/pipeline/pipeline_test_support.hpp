#pragma once
// Shared fixture of the pipeline tests: a fresh directory with a results/ folder, the stand-in
// stages on the search path, a way to call each rodbead pipeline command in-process, and
// independent ways to observe what happened (the stand-ins' execution count file, SQL queries).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rodbead::pipeline::testing {

class PipelineTest : public ::testing::Test {
protected:
  void SetUp() override;
  void TearDown() override;

  std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  std::string results() const { return (dir_ / "results").string(); }
  void write_json(const std::string& name, const nlohmann::json& value) const;

  // The standard test workflow: sim (2 seeds) -> sum (one per sim) -> total (gathers all sums).
  nlohmann::ordered_json standard_workflow() const;
  void write_standard(const nlohmann::ordered_json& workflow);

  // Calls `rodbead VERB args... --results DIR [--bin STAND_INS]` in this process.
  int rodbead(const std::string& verb, std::vector<std::string> args) const;
  // The same with stdout captured into `out`.
  int rodbead_captured(const std::string& verb, std::vector<std::string> args,
                       std::string& out) const;

  // Lines in the stand-ins' execution log starting with prefix ("simulate", "sum").
  int executions(const std::string& prefix) const;
  std::int64_t query_integer(const std::string& sql) const;
  std::vector<double> read_values(const std::string& file) const;
  // The stored file of the stage's current key (qualified id "t/<instance id>"); "" if none.
  std::string stored_file(const std::string& stage) const;

private:
  std::filesystem::path dir_;
};

} // namespace rodbead::pipeline::testing
