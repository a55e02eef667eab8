// The scheduler (a small thread pool over a ready list) and the life of one stage execution.
#include "executor.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <filesystem>
#include <thread>

#include "process.hpp"
#include "sha256.hpp"

namespace rodbead::pipeline {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr std::size_t kStderrTailBytes = 2000;

// The HDF5 library of the distribution is not built thread-safe.
std::mutex hdf5_mutex;

bool readable_hdf5(const std::string& path) {
  std::lock_guard lock(hdf5_mutex);
  H5E_BEGIN_TRY {
    if (H5Fis_hdf5(path.c_str()) <= 0)
      return false;
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
      return false;
    H5Fclose(file);
  }
  H5E_END_TRY;
  return true;
}

void sync_path(const std::string& path, int flags) {
  const int fd = open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0)
    return;
  fsync(fd);
  close(fd);
}

// An exclusive flock on the key's lock file, held while the object lives.
class KeyLock {
public:
  explicit KeyLock(const std::string& path)
      : fd_(open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0)
      throw std::runtime_error("cannot open lock file '" + path + "'");
    while (flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR)
        throw std::runtime_error("cannot lock '" + path + "'");
  }
  ~KeyLock() { close(fd_); }
  KeyLock(const KeyLock&) = delete;
  KeyLock& operator=(const KeyLock&) = delete;

private:
  int fd_;
};

std::string option_text(const json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

class Executor {
public:
  Executor(const Plan& plan, Index& index, std::int64_t run_id, const ExecutorOptions& options,
           Progress& progress)
      : plan_(plan), index_(index), run_id_(run_id), options_(options), progress_(progress) {
    const std::size_t n = plan.stages.size();
    state_.assign(n, State::kIdle);
    for (std::size_t i = 0; i < n; ++i)
      if (plan.stages[i].runs())
        state_[i] = State::kWaiting;
    slots_free_ = std::max(1, options.jobs);
  }

  bool run() {
    record_plan();
    std::vector<std::thread> workers;
    for (int w = 0; w < std::max(1, options_.jobs); ++w)
      workers.emplace_back([this] { work(); });
    for (auto& worker : workers)
      worker.join();
    return progress_.failed == 0 && progress_.skipped == 0;
  }

private:
  enum class State { kIdle, kWaiting, kRunning, kDone, kFailed };

  void notify() {
    if (options_.on_progress)
      options_.on_progress(progress_);
  }

  void record_plan() {
    std::vector<Event> events;
    for (const auto& stage : plan_.stages) {
      if (!stage.selected)
        continue;
      ++progress_.total;
      json reason = stage.runs() ? json(stage.reasons) : json("cached");
      events.push_back({"planned", stage.qualified, stage.key, std::nullopt, {{"reason", reason}}});
      if (!stage.runs()) {
        events.push_back({"cache_hit", stage.qualified, stage.key, std::nullopt, nullptr});
        ++progress_.cached;
      }
    }
    index_.append(run_id_, events);
    notify();
  }

  int slots_for(const PlannedStage& stage) const {
    return std::min(std::max(1, options_.jobs), plan_.workflow.instances[stage.instance].cores);
  }

  // The next stage whose inputs are all available, or npos when none is (yet); marks stages
  // whose inputs failed as skipped.
  std::size_t take_ready() {
    for (std::size_t i = 0; i < state_.size(); ++i) {
      if (state_[i] != State::kWaiting)
        continue;
      bool ready = true;
      bool blocked = false;
      for (const auto& input : plan_.workflow.instances[i].inputs)
        for (std::size_t upstream : input.upstream) {
          if (state_[upstream] == State::kFailed)
            blocked = true;
          if (state_[upstream] == State::kWaiting || state_[upstream] == State::kRunning)
            ready = false;
        }
      if (blocked) {
        state_[i] = State::kFailed;
        ++progress_.skipped;
        return take_ready();
      }
      if (ready && slots_for(plan_.stages[i]) <= slots_free_)
        return i;
    }
    return std::string::npos;
  }

  bool anything_waiting() const {
    return std::find(state_.begin(), state_.end(), State::kWaiting) != state_.end();
  }

  void work() {
    std::unique_lock lock(mutex_);
    while (true) {
      std::size_t next = take_ready();
      if (next == std::string::npos) {
        if (!anything_waiting())
          break;
        changed_.wait(lock);
        continue;
      }
      state_[next] = State::kRunning;
      const int slots = slots_for(plan_.stages[next]);
      slots_free_ -= slots;
      lock.unlock();
      const bool ok = execute_guarded(plan_.stages[next]);
      lock.lock();
      slots_free_ += slots;
      state_[next] = ok ? State::kDone : State::kFailed;
      changed_.notify_all();
    }
    changed_.notify_all();
  }

  bool execute_guarded(const PlannedStage& stage) {
    try {
      return execute(stage);
    } catch (const std::exception& error) {
      --progress_.running;
      ++progress_.failed;
      report_failure(stage.qualified + ": " + error.what());
      return false;
    }
  }

  void report_failure(const std::string& message) {
    if (options_.on_failure)
      options_.on_failure(message);
    notify();
  }

  StageRun stage_record(const PlannedStage& stage, const std::vector<std::string>& command) const {
    const StageInstance& instance = plan_.workflow.instances[stage.instance];
    StageRun record;
    record.key = stage.key;
    record.stage = stage.qualified;
    record.workflow = plan_.workflow.name;
    record.executable = stage.executable->identity;
    record.params = stage.key_parts.at("params");
    record.seed = instance.seed;
    record.key_parts = stage.key_parts;
    record.command = command;
    record.host = host_name();
    return record;
  }

  bool execute(const PlannedStage& stage) {
    ++progress_.running;
    notify();
    KeyLock lock(index_.lock_file(stage.key));
    if (!stage.forced && index_.has_stored(stage.key)) {
      index_.append(run_id_, {{"cache_hit",
                               stage.qualified,
                               stage.key,
                               std::nullopt,
                               {{"note", "stored by another runner meanwhile"}}}});
      --progress_.running;
      ++progress_.cached;
      notify();
      return true;
    }
    const std::string temp = index_.temp_file(stage.key);
    const auto command = stage_command(plan_, stage, index_, temp);
    StageRun record = stage_record(stage, command);
    record.started = utc_now();
    index_.append(run_id_, {{"started",
                             stage.qualified,
                             stage.key,
                             std::nullopt,
                             {{"host", record.host}, {"pid", getpid()}}}});
    const std::string log = temp + ".log";
    const ProcessResult result = run_process(command, log);
    record.finished = utc_now();
    record.wall_s = result.wall_s;
    record.cpu_s = result.cpu_s;
    record.peak_rss_kb = result.peak_rss_kb;
    record.exit_status = result.exit_code;
    std::error_code ignored;
    fs::rename(log, index_.log_file(stage.key), ignored);
    const std::string problem = result.exit_code != 0
                                    ? "exited with status " + std::to_string(result.exit_code)
                                : !readable_hdf5(temp) ? "exited 0 but wrote no readable HDF5 file"
                                                       : "";
    if (!problem.empty())
      return fail(stage, record, result, problem, temp);
    store(stage, record, temp);
    --progress_.running;
    ++progress_.done;
    notify();
    return true;
  }

  bool fail(const PlannedStage& stage, StageRun& record, const ProcessResult& result,
            const std::string& problem, const std::string& temp) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    if (record.exit_status == 0)
      record.exit_status = -1;
    const std::string tail = file_tail(index_.log_file(stage.key), kStderrTailBytes);
    json detail = {
        {"problem", problem}, {"stderr_tail", tail}, {"log", "logs/" + stage.key + ".log"}};
    if (result.signal)
      detail["signal"] = result.signal;
    index_.commit_failure(run_id_, record,
                          {"failed", stage.qualified, stage.key, record.exit_status, detail});
    --progress_.running;
    ++progress_.failed;
    report_failure(stage.qualified + ": " + problem + "\n" + tail);
    return false;
  }

  void store(const PlannedStage& stage, const StageRun& record, const std::string& temp) {
    sync_path(temp, O_RDONLY);
    ArtifactRow artifact;
    artifact.key = stage.key;
    artifact.stage = stage.qualified;
    artifact.file = index_.relative_store_file(stage.key);
    artifact.sha256 = sha256_file_hex(temp);
    artifact.size = static_cast<std::int64_t>(fs::file_size(temp));
    artifact.created = utc_now();
    const fs::path target = index_.absolute(artifact.file);
    fs::create_directories(target.parent_path());
    fs::permissions(temp, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    fs::rename(temp, target);
    sync_path(target.parent_path().string(), O_RDONLY | O_DIRECTORY);
    index_.commit_success(run_id_, record, lineage(stage), artifact,
                          {"finished",
                           stage.qualified,
                           stage.key,
                           0,
                           {{"sha256", artifact.sha256},
                            {"size", artifact.size},
                            {"file", artifact.file},
                            {"wall_s", record.wall_s}}});
  }

  std::vector<LineageRow> lineage(const PlannedStage& stage) {
    std::vector<LineageRow> rows;
    for (const auto& input : plan_.workflow.instances[stage.instance].inputs)
      for (std::size_t position = 0; position < input.upstream.size(); ++position) {
        const std::string& key = plan_.stages[input.upstream[position]].key;
        const auto artifact = index_.artifact(key);
        rows.push_back({input.name, static_cast<int>(position), key,
                        artifact ? artifact->sha256 : std::string()});
      }
    return rows;
  }

  const Plan& plan_;
  Index& index_;
  std::int64_t run_id_;
  const ExecutorOptions& options_;
  Progress& progress_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<State> state_;
  int slots_free_ = 1;
};

} // namespace

std::vector<std::string> stage_command(const Plan& plan, const PlannedStage& stage, Index& index,
                                       const std::string& output_path) {
  const StageInstance& instance = plan.workflow.instances[stage.instance];
  std::vector<std::string> argv = stage.executable->command;
  if (instance.executable == kEngineExecutable) {
    argv.insert(argv.end(), {instance.scene_path, "-o", output_path});
    for (const auto& [key, value] : instance.params.items())
      argv.insert(argv.end(), {"--set", key + "=" + option_text(value)});
    if (instance.seed)
      argv.insert(argv.end(), {"--set", "seed=" + std::to_string(*instance.seed)});
    return argv;
  }
  for (const auto& input : instance.inputs)
    for (std::size_t upstream : input.upstream)
      argv.insert(argv.end(),
                  {"--in", index.absolute(index.relative_store_file(plan.stages[upstream].key))});
  argv.insert(argv.end(), {"--out", output_path});
  for (const auto& [key, value] : instance.params.items()) {
    if (value.is_boolean()) {
      if (value.get<bool>())
        argv.push_back("--" + key);
      continue;
    }
    argv.insert(argv.end(), {"--" + key, option_text(value)});
  }
  if (instance.seed)
    argv.insert(argv.end(), {"--seed", std::to_string(*instance.seed)});
  return argv;
}

bool execute_plan(const Plan& plan, Index& index, std::int64_t run_id,
                  const ExecutorOptions& options, Progress& progress) {
  return Executor(plan, index, run_id, options, progress).run();
}

} // namespace rodbead::pipeline
