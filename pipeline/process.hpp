#pragma once
// Child processes for stages and for executable queries (--build-info, --help): spawned with
// posix_spawn, so that no runner state leaks into them (every runner descriptor is close-on-exec),
// and reaped with wait4 for their CPU time and peak memory.
#include <string>
#include <vector>

namespace rodbead::pipeline {

struct ProcessResult {
  int exit_code = -1; // the exit status, or 128 + signal when a signal ended the process
  int signal = 0;     // the signal that ended it, 0 if it exited
  double wall_s = 0;
  double cpu_s = 0; // user + system
  long peak_rss_kb = 0;
};

// Runs argv[0] (a path) with stdout and stderr written to log_path; waits for it.
// Throws std::runtime_error when the process cannot be started.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path);

struct CapturedOutput {
  int exit_code = -1;
  std::string out; // stdout; stderr is discarded
};
CapturedOutput capture_output(const std::vector<std::string>& argv);

// The last max_bytes of a file (the stderr tail of a failed stage).
std::string file_tail(const std::string& path, std::size_t max_bytes);

} // namespace rodbead::pipeline
