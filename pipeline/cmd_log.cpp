// rodbead log: the append-only event log, filtered by stage, kind, run and time.
#include <cstdio>
#include <filesystem>

#include "command_support.hpp"
#include "index.hpp"
#include "pipeline_commands.hpp"

namespace rodbead::pipeline {
namespace {

constexpr const char* kHelp = R"(usage: rodbead log [options]

Prints the event log (planned, started, cache_hit, finished, failed, removed), oldest first:
  TIME  run N  KIND  STAGE  KEY  [exit E]  DETAIL

  --stage TEXT     only stages whose id contains TEXT
  --kind KIND      only events of this kind
  --run N          only events of run N
  --since TIME     only events at or after TIME (UTC, ISO 8601; a prefix such as 2026-12-13 works)
  --until TIME     only events before TIME
  --last N         only the last N matching events
  --results DIR    results directory (default: results)
  --help           this text

Exit status: 0 on success, 2 on bad usage or when there is no index.
)";

struct LogFilter {
  std::string stage;
  std::string kind;
  std::string run;
  std::string since;
  std::string until;
  std::int64_t last = -1;
};

int print_log(const LogFilter& filter, const CommonOptions& common) {
  if (!std::filesystem::exists(std::filesystem::path(common.results_dir) / "index.sqlite")) {
    std::fprintf(stderr, "rodbead log: no index in '%s'\n", common.results_dir.c_str());
    return kExitUsage;
  }
  Index index(common.results_dir);
  return index.with_database([&](sql::Database& db) {
    auto query = db.prepare(
        "SELECT * FROM (SELECT event_id, time, run_id, kind, stage, key, exit_code, detail "
        "FROM events WHERE (?1 = '' OR instr(stage, ?1) > 0) AND (?2 = '' OR kind = ?2) "
        "AND (?3 = '' OR run_id = CAST(?3 AS INTEGER)) AND (?4 = '' OR time >= ?4) "
        "AND (?5 = '' OR time < ?5) ORDER BY event_id DESC LIMIT ?6) ORDER BY event_id");
    query.bind_all(filter.stage, filter.kind, filter.run, filter.since, filter.until, filter.last);
    while (query.step()) {
      std::string exit_code = query.is_null(6) ? "" : "  exit " + query.text(6);
      std::printf("%s  run %s  %-9s  %s  %.12s%s%s%s\n", query.text(1).c_str(),
                  query.text(2).c_str(), query.text(3).c_str(), query.text(4).c_str(),
                  query.text(5).c_str(), exit_code.c_str(), query.is_null(7) ? "" : "  ",
                  query.text(7).c_str());
    }
    return 0;
  });
}

} // namespace

int log_main(int argc, char** argv) {
  CommonOptions common;
  LogFilter filter;
  return command_main(
      "log", kHelp, argc, argv, common,
      [&](Arguments& args, const std::string& arg) {
        if (arg == "--stage")
          filter.stage = args.value_of(arg);
        else if (arg == "--kind")
          filter.kind = args.value_of(arg);
        else if (arg == "--run")
          filter.run = args.value_of(arg);
        else if (arg == "--since")
          filter.since = args.value_of(arg);
        else if (arg == "--until")
          filter.until = args.value_of(arg);
        else if (arg == "--last")
          filter.last = std::stoll(args.value_of(arg));
        else
          throw std::invalid_argument("unknown argument '" + arg + "'");
      },
      nullptr, [&] { return print_log(filter, common); });
}

} // namespace rodbead::pipeline
