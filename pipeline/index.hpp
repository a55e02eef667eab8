#pragma once
// The results directory and its SQLite index (schema: docs/provenance.md).
//
//   results/index.sqlite        WAL mode; tables runs, executables, artifacts, stages, lineage,
//                               events (append-only: triggers refuse UPDATE and DELETE)
//   results/store/ab/<key>.h5   one stored output per cache key
//   results/tmp/                stages write here; a file moves to store/ only when complete
//   results/logs/<key>.log      stdout and stderr of the last execution of a key
//   results/locks/<key>.lock    flock'ed by the runner executing that key
//
// An artifact row, its stage row, its lineage rows and its `finished` event are written in one
// transaction after the file has been renamed into the store, so the index never names a partial
// file. One Index serves the threads of one runner (a mutex serialises them); runners in other
// processes are serialised by SQLite's own locking.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sqlite.hpp"

namespace rodbead::pipeline {

struct ArtifactRow {
  std::string key;
  std::string stage;  // qualified stage id: "<workflow>/<instance id>"
  std::string file;   // relative to the results directory
  std::string sha256; // of the file's bytes
  std::int64_t size = 0;
  std::string created;
  std::int64_t stage_run = 0;
};

struct StageRun {
  std::string key;
  std::string stage;
  std::string workflow;
  std::string executable; // identity
  nlohmann::json params;
  std::optional<std::int64_t> seed;
  nlohmann::json key_parts;
  nlohmann::json command; // argv as run
  std::string host;
  std::string started;
  std::string finished;
  double wall_s = 0;
  double cpu_s = 0;
  std::int64_t peak_rss_kb = 0;
  int exit_status = 0;
};

struct LineageRow {
  std::string input_name;
  int position = 0;
  std::string input_key;
  std::string input_sha256;
};

struct Event {
  std::string kind; // planned, started, cache_hit, finished, failed, removed
  std::string stage;
  std::string key;
  std::optional<std::int64_t> exit_code;
  nlohmann::json detail; // null or an object
};

class Index {
public:
  explicit Index(const std::string& results_dir); // creates the layout and schema if needed

  const std::string& results_dir() const { return results_dir_; }
  std::string relative_store_file(const std::string& key) const;
  std::string absolute(const std::string& relative) const;
  std::string temp_file(const std::string& key) const;
  std::string log_file(const std::string& key) const;
  std::string lock_file(const std::string& key) const;

  std::optional<ArtifactRow> artifact(const std::string& key);
  // Whether the key's output is usable: indexed, and its file present with the recorded size.
  bool has_stored(const std::string& key);
  // The key the stage last finished or hit the cache with (from the event log).
  std::optional<std::string> last_used_key(const std::string& stage);
  std::optional<nlohmann::json> key_parts_of(const std::string& key);

  std::int64_t begin_run(const std::string& workflow, const std::string& preset,
                         const nlohmann::json& argv, const nlohmann::json& runner_info);
  void append(std::int64_t run_id, const std::vector<Event>& events); // one transaction
  void remember_executable(const std::string& identity, const std::string& name,
                           const std::string& path, const nlohmann::json& build_info);
  std::int64_t commit_success(std::int64_t run_id, const StageRun& stage,
                              const std::vector<LineageRow>& lineage, ArtifactRow artifact,
                              const Event& finished);
  void commit_failure(std::int64_t run_id, const StageRun& stage, const Event& failed);
  // Deletes the artifact row and appends a `removed` event, in one transaction.
  void forget_artifact(std::int64_t run_id, const ArtifactRow& artifact);

  // For the read-only commands (audit, log, gc): the connection, under the index's lock.
  template <typename Function> auto with_database(Function&& function) {
    std::lock_guard lock(mutex_);
    return function(db_);
  }

private:
  void insert_events(std::int64_t run_id, const std::vector<Event>& events);
  std::int64_t insert_stage(std::int64_t run_id, const StageRun& stage);

  std::string results_dir_;
  std::mutex mutex_;
  sql::Database db_;
};

// UTC, ISO 8601 with milliseconds: sortable as text.
std::string utc_now();
std::string host_name();

} // namespace rodbead::pipeline
