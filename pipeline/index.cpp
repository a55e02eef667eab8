// Schema creation and the few statements the runner needs. The schema text here is the one
// documented in docs/provenance.md.
#include "index.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>

namespace rodbead::pipeline {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kSchema = R"SQL(
CREATE TABLE IF NOT EXISTS runs (
  run_id      INTEGER PRIMARY KEY,
  workflow    TEXT NOT NULL,
  preset      TEXT NOT NULL,
  argv        TEXT NOT NULL,
  host        TEXT NOT NULL,
  pid         INTEGER NOT NULL,
  started     TEXT NOT NULL,
  runner      TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS executables (
  identity    TEXT PRIMARY KEY,
  name        TEXT NOT NULL,
  path        TEXT NOT NULL,
  build_info  TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS stages (
  stage_run   INTEGER PRIMARY KEY,
  run_id      INTEGER NOT NULL REFERENCES runs(run_id),
  key         TEXT NOT NULL,
  stage       TEXT NOT NULL,
  workflow    TEXT NOT NULL,
  executable  TEXT NOT NULL REFERENCES executables(identity),
  params      TEXT NOT NULL,
  seed        INTEGER,
  key_parts   TEXT NOT NULL,
  command     TEXT NOT NULL,
  host        TEXT NOT NULL,
  started     TEXT NOT NULL,
  finished    TEXT NOT NULL,
  wall_s      REAL NOT NULL,
  cpu_s       REAL NOT NULL,
  peak_rss_kb INTEGER NOT NULL,
  exit_status INTEGER NOT NULL
);
CREATE INDEX IF NOT EXISTS stages_by_key ON stages(key);
CREATE TABLE IF NOT EXISTS artifacts (
  key         TEXT PRIMARY KEY,
  stage       TEXT NOT NULL,
  file        TEXT NOT NULL,
  sha256      TEXT NOT NULL,
  size        INTEGER NOT NULL,
  created     TEXT NOT NULL,
  stage_run   INTEGER NOT NULL REFERENCES stages(stage_run)
);
CREATE TABLE IF NOT EXISTS lineage (
  stage_run   INTEGER NOT NULL REFERENCES stages(stage_run),
  input_name  TEXT NOT NULL,
  position    INTEGER NOT NULL,
  input_key   TEXT NOT NULL,
  input_sha256 TEXT NOT NULL,
  PRIMARY KEY (stage_run, input_name, position)
);
CREATE TABLE IF NOT EXISTS events (
  event_id    INTEGER PRIMARY KEY,
  time        TEXT NOT NULL,
  run_id      INTEGER NOT NULL REFERENCES runs(run_id),
  kind        TEXT NOT NULL CHECK (kind IN
                ('planned','started','cache_hit','finished','failed','removed')),
  stage       TEXT NOT NULL,
  key         TEXT NOT NULL,
  exit_code   INTEGER,
  detail      TEXT
);
CREATE INDEX IF NOT EXISTS events_by_stage ON events(stage, event_id);
CREATE TRIGGER IF NOT EXISTS events_are_append_only_update BEFORE UPDATE ON events
  BEGIN SELECT RAISE(ABORT, 'events are append-only'); END;
CREATE TRIGGER IF NOT EXISTS events_are_append_only_delete BEFORE DELETE ON events
  BEGIN SELECT RAISE(ABORT, 'events are append-only'); END;
)SQL";

std::string prepare_layout(const std::string& results_dir) {
  for (const char* sub : {"store", "tmp", "logs", "locks"})
    fs::create_directories(fs::path(results_dir) / sub);
  return (fs::path(results_dir) / "index.sqlite").string();
}

std::string detail_text(const json& detail) {
  return detail.is_null() ? "" : detail.dump();
}

} // namespace

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto millis =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[64];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>(millis));
  return text;
}

std::string host_name() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

Index::Index(const std::string& results_dir)
    : results_dir_(fs::absolute(results_dir).lexically_normal().string()),
      db_(prepare_layout(results_dir_)) {
  db_.use_write_ahead_log();
  db_.execute("PRAGMA synchronous=NORMAL");
  db_.execute("PRAGMA foreign_keys=ON");
  sql::Transaction transaction(db_);
  db_.execute(kSchema);
  transaction.commit();
}

std::string Index::relative_store_file(const std::string& key) const {
  return "store/" + key.substr(0, 2) + "/" + key + ".h5";
}

std::string Index::absolute(const std::string& relative) const {
  return (fs::path(results_dir_) / relative).string();
}

std::string Index::temp_file(const std::string& key) const {
  static std::atomic<unsigned> counter{0};
  return absolute("tmp/" + key + "." + std::to_string(getpid()) + "." + std::to_string(counter++) +
                  ".h5");
}

std::string Index::log_file(const std::string& key) const {
  return absolute("logs/" + key + ".log");
}

std::string Index::lock_file(const std::string& key) const {
  return absolute("locks/" + key + ".lock");
}

std::optional<ArtifactRow> Index::artifact(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto query = db_.prepare(
      "SELECT key, stage, file, sha256, size, created, stage_run FROM artifacts WHERE key = ?");
  query.bind_all(key);
  if (!query.step())
    return std::nullopt;
  return ArtifactRow{query.text(0),    query.text(1), query.text(2),   query.text(3),
                     query.integer(4), query.text(5), query.integer(6)};
}

bool Index::has_stored(const std::string& key) {
  const auto row = artifact(key);
  std::error_code error;
  const auto size = row ? fs::file_size(absolute(row->file), error) : 0;
  return row && !error && static_cast<std::int64_t>(size) == row->size;
}

std::optional<std::string> Index::last_used_key(const std::string& stage) {
  std::lock_guard lock(mutex_);
  auto query =
      db_.prepare("SELECT key FROM events WHERE stage = ? AND kind IN ('finished', 'cache_hit') "
                  "ORDER BY event_id DESC LIMIT 1");
  query.bind_all(stage);
  if (!query.step())
    return std::nullopt;
  return query.text(0);
}

std::optional<json> Index::key_parts_of(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto query =
      db_.prepare("SELECT key_parts FROM stages WHERE key = ? ORDER BY stage_run DESC LIMIT 1");
  query.bind_all(key);
  if (!query.step())
    return std::nullopt;
  return json::parse(query.text(0));
}

std::int64_t Index::begin_run(const std::string& workflow, const std::string& preset,
                              const json& argv, const json& runner_info) {
  std::lock_guard lock(mutex_);
  sql::Transaction transaction(db_);
  db_.prepare("INSERT INTO runs (workflow, preset, argv, host, pid, started, runner) "
              "VALUES (?, ?, ?, ?, ?, ?, ?)")
      .bind_all(workflow, preset, argv.dump(), host_name(), static_cast<std::int64_t>(getpid()),
                utc_now(), runner_info.dump())
      .run();
  const std::int64_t run_id = db_.last_insert_id();
  transaction.commit();
  return run_id;
}

void Index::insert_events(std::int64_t run_id, const std::vector<Event>& events) {
  auto insert =
      db_.prepare("INSERT INTO events (time, run_id, kind, stage, key, exit_code, detail) "
                  "VALUES (?, ?, ?, ?, ?, ?, NULLIF(?, ''))");
  const std::string now = utc_now();
  for (const auto& event : events) {
    insert.bind_all(now, run_id, event.kind, event.stage, event.key, event.exit_code,
                    detail_text(event.detail));
    insert.run();
  }
}

void Index::append(std::int64_t run_id, const std::vector<Event>& events) {
  std::lock_guard lock(mutex_);
  sql::Transaction transaction(db_);
  insert_events(run_id, events);
  transaction.commit();
}

void Index::remember_executable(const std::string& identity, const std::string& name,
                                const std::string& path, const json& build_info) {
  std::lock_guard lock(mutex_);
  db_.prepare("INSERT OR IGNORE INTO executables (identity, name, path, build_info) "
              "VALUES (?, ?, ?, ?)")
      .bind_all(identity, name, path, build_info.dump())
      .run();
}

std::int64_t Index::insert_stage(std::int64_t run_id, const StageRun& stage) {
  db_.prepare(
         "INSERT INTO stages (run_id, key, stage, workflow, executable, params, seed, key_parts, "
         "command, host, started, finished, wall_s, cpu_s, peak_rss_kb, exit_status) "
         "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .bind_all(run_id, stage.key, stage.stage, stage.workflow, stage.executable,
                stage.params.dump(), stage.seed, stage.key_parts.dump(), stage.command.dump(),
                stage.host, stage.started, stage.finished, stage.wall_s, stage.cpu_s,
                stage.peak_rss_kb, stage.exit_status)
      .run();
  return db_.last_insert_id();
}

std::int64_t Index::commit_success(std::int64_t run_id, const StageRun& stage,
                                   const std::vector<LineageRow>& lineage, ArtifactRow artifact,
                                   const Event& finished) {
  std::lock_guard lock(mutex_);
  sql::Transaction transaction(db_);
  artifact.stage_run = insert_stage(run_id, stage);
  auto insert_lineage =
      db_.prepare("INSERT INTO lineage (stage_run, input_name, position, input_key, input_sha256) "
                  "VALUES (?, ?, ?, ?, ?)");
  for (const auto& row : lineage) {
    insert_lineage.bind_all(artifact.stage_run, row.input_name, row.position, row.input_key,
                            row.input_sha256);
    insert_lineage.run();
  }
  db_.prepare("INSERT OR REPLACE INTO artifacts (key, stage, file, sha256, size, created, "
              "stage_run) VALUES (?, ?, ?, ?, ?, ?, ?)")
      .bind_all(artifact.key, artifact.stage, artifact.file, artifact.sha256, artifact.size,
                artifact.created, artifact.stage_run)
      .run();
  insert_events(run_id, {finished});
  transaction.commit();
  return artifact.stage_run;
}

void Index::commit_failure(std::int64_t run_id, const StageRun& stage, const Event& failed) {
  std::lock_guard lock(mutex_);
  sql::Transaction transaction(db_);
  insert_stage(run_id, stage);
  insert_events(run_id, {failed});
  transaction.commit();
}

void Index::forget_artifact(std::int64_t run_id, const ArtifactRow& artifact) {
  std::lock_guard lock(mutex_);
  sql::Transaction transaction(db_);
  db_.prepare("DELETE FROM artifacts WHERE key = ?").bind_all(artifact.key).run();
  insert_events(run_id, {{"removed", artifact.stage, artifact.key, std::nullopt,
                          json{{"file", artifact.file}, {"sha256", artifact.sha256}}}});
  transaction.commit();
}

} // namespace rodbead::pipeline
