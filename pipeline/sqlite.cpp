// SQLite wrapper; every error message carries SQLite's own text and the statement.
#include "sqlite.hpp"

#include <chrono>
#include <thread>

namespace rodbead::pipeline::sql {

namespace {
constexpr int kBusyTimeoutMs = 60000; // how long a connection waits for another one
} // namespace

Statement::Statement(sqlite3* db, std::string_view text) : db_(db) {
  if (sqlite3_prepare_v2(db, text.data(), static_cast<int>(text.size()), &statement_, nullptr) !=
      SQLITE_OK)
    throw Error("sqlite: " + std::string(sqlite3_errmsg(db)) + " in: " + std::string(text));
}

Statement::~Statement() {
  sqlite3_finalize(statement_);
}

Statement& Statement::bind(int index, std::int64_t value) {
  sqlite3_bind_int64(statement_, index, value);
  return *this;
}

Statement& Statement::bind(int index, double value) {
  sqlite3_bind_double(statement_, index, value);
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()),
                    SQLITE_TRANSIENT);
  return *this;
}

Statement& Statement::bind(int index, std::nullopt_t) {
  sqlite3_bind_null(statement_, index);
  return *this;
}

Statement& Statement::bind(int index, const std::optional<std::int64_t>& value) {
  return value ? bind(index, *value) : bind(index, std::nullopt);
}

bool Statement::step() {
  const int status = sqlite3_step(statement_);
  if (status == SQLITE_ROW)
    return true;
  if (status == SQLITE_DONE)
    return false;
  throw Error("sqlite: " + std::string(sqlite3_errmsg(db_)) + " in: " + sqlite3_sql(statement_));
}

std::string Statement::text(int column) const {
  const auto* text = sqlite3_column_text(statement_, column);
  return text ? std::string(reinterpret_cast<const char*>(text)) : std::string();
}

Database::Database(const std::string& path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw Error("cannot open the index '" + path + "': " + message);
  }
  // Another runner may hold the write lock for a moment: wait rather than fail.
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
}

Database::~Database() {
  sqlite3_close(db_);
}

void Database::execute(std::string_view sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, std::string(sql).c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "unknown error";
    sqlite3_free(message);
    throw Error("sqlite: " + text + " in: " + std::string(sql));
  }
}

// Converting the file to WAL needs exclusive access, and SQLite does not run the busy handler for
// it: two runners opening a fresh index at once failed with "database is locked" in 2 of 5 runs
// (tests/pipeline/test_recovery.cpp, TwoConcurrentRunnersNeitherCorruptNorDuplicate). So the
// conversion is retried every 10 ms, within the busy timeout, until the file reports "wal" (a
// refused conversion may also just report the old mode). Once a file is in WAL mode it stays so,
// and the pragma takes no lock.
void Database::use_write_ahead_log() {
  constexpr int kRetryMs = 10;
  for (int waited_ms = 0;; waited_ms += kRetryMs) {
    std::string mode;
    char* message = nullptr;
    const auto keep_mode = [](void* out, int, char** values, char**) {
      *static_cast<std::string*>(out) = values[0] ? values[0] : "";
      return 0;
    };
    const int rc = sqlite3_exec(db_, "PRAGMA journal_mode=WAL", keep_mode, &mode, &message);
    const std::string text = message ? message : "journal mode " + mode;
    sqlite3_free(message);
    if (rc == SQLITE_OK && mode == "wal")
      return;
    const bool busy = rc == SQLITE_OK || rc == SQLITE_BUSY || rc == SQLITE_LOCKED;
    if (!busy || waited_ms >= kBusyTimeoutMs)
      throw Error("sqlite: " + text + " in: PRAGMA journal_mode=WAL");
    std::this_thread::sleep_for(std::chrono::milliseconds(kRetryMs));
  }
}

Transaction::Transaction(Database& db) : db_(db) {
  db_.execute("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (!done_) {
    try {
      db_.execute("ROLLBACK");
    } catch (const Error&) {
      // The transaction is already gone (the connection rolled it back itself).
    }
  }
}

void Transaction::commit() {
  db_.execute("COMMIT");
  done_ = true;
}

} // namespace rodbead::pipeline::sql
