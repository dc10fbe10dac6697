#include "benchmarks/sweep/sweep_runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "benchmarks/sweep/isolated_run.h"
#include "benchmarks/sweep/runs_log.h"
#include "common/error.h"
#include "common/json_reader.h"

namespace warmstart::sweep {
namespace {

std::string CommandOutput(const std::string& command) {
  std::string out;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[256];
    while (fgets(buffer, sizeof(buffer), pipe)) out += buffer;
    pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

std::string FormatSeconds(double s) {
  std::ostringstream out;
  const int total = static_cast<int>(s + 0.5);
  if (total >= 3600) out << total / 3600 << "h";
  if (total >= 60) out << std::setw(total >= 3600 ? 2 : 1) << std::setfill('0') << (total / 60) % 60 << "m";
  out << std::setw(total >= 60 ? 2 : 1) << std::setfill('0') << total % 60 << "s";
  return out.str();
}

// The state that the worker threads of a sweep share.
struct SweepWork {
  SweepWork(const SweepConfig& config, const SweepOptions& options, const RunFunction& run,
            std::ostream& progress, const std::vector<RunSpec>& todo, const SweepSummary& summary,
            DurableAppender& appender, const std::string& hash)
      : config(config),
        options(options),
        run(run),
        progress(progress),
        todo(todo),
        summary(summary),
        appender(appender),
        live(!options.force_plain_progress && isatty(STDERR_FILENO) && &progress == &std::cerr),
        start(std::chrono::steady_clock::now()),
        hash(hash) {}

  const SweepConfig& config;
  const SweepOptions& options;
  const RunFunction& run;
  std::ostream& progress;
  const std::vector<RunSpec>& todo;
  const SweepSummary& summary;  // the runs in the shard and those skipped, for the progress
  DurableAppender& appender;
  const bool live;  // one progress line, rewritten in place
  const std::chrono::steady_clock::time_point start;
  const std::string hash;
  std::atomic<int> next{0}, finished{0}, failed{0}, errors{0};
  std::mutex progress_mutex;
  // A record that cannot be written stops the sweep: the first such error is rethrown after the
  // workers have finished the runs they hold.
  std::mutex fatal_mutex;
  std::exception_ptr fatal;
  std::atomic<bool> stop{false};
};

void ReportProgress(SweepWork* work, const RunSpec& spec, bool success) {
  std::lock_guard<std::mutex> lock(work->progress_mutex);
  const int n = work->finished.load();
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - work->start).count();
  const double eta = n > 0 ? elapsed / n * (static_cast<int>(work->todo.size()) - n) : 0;
  std::ostringstream line;
  line << "[" << n + work->summary.skipped << "/" << work->summary.total << "] failures "
       << work->failed.load() << "  elapsed " << FormatSeconds(elapsed) << "  eta "
       << FormatSeconds(eta);
  if (work->live) {
    work->progress << "\r" << line.str() << "   " << std::flush;
  } else {
    work->progress << line.str() << "  " << spec.scene.label << " seed " << spec.world_seed
                   << " run " << spec.run_index << " " << spec.planner.label
                   << (success ? " ok" : " FAILED") << "\n";
  }
}

// The record of running `spec` (in a child process with options.isolate); an error record when
// that throws.
nlohmann::json RunRecord(const SweepWork& work, const RunSpec& spec, const std::string& schema) {
  nlohmann::json record;
  try {
    record = work.options.isolate ? RunInChild(spec, schema, work.options.child_command,
                                                 work.options.run_timeout_s)
                                : work.run(spec);
  } catch (const std::exception& e) {
    record = FailureRecord(schema, "error", e.what());
  }
  return record;
}

// Names the run of `record` and its place in the sweep.
void AddRunFields(const SweepWork& work, const RunSpec& spec, nlohmann::json* record) {
  nlohmann::json& r = *record;
  r["key"] = spec.key;
  r["config_hash"] = work.hash;
  r["sweep"] = work.config.name;
  r["scene"] = spec.scene.label;
  r["world_seed"] = spec.world_seed;
  r["run_seed"] = spec.run_seed;
  r["run_index"] = spec.run_index;
  r["sweep_index"] = spec.index;  // position in the expanded sweep, for ordering
  r["planner"] = spec.planner.label;
  r["initializer"] = spec.planner.initializer;
}

// One worker thread: runs the next run to do and appends its record, until none is left or a
// record could not be written.
void RunWorker(SweepWork* work) {
  for (;;) {
    if (work->stop.load()) return;
    const int i = work->next.fetch_add(1);
    if (i >= static_cast<int>(work->todo.size())) return;
    const RunSpec& spec = work->todo[i];
    const std::string schema =
        work->config.experiment == "solves" ? "warmstart.solves/1" : "warmstart.flight/1";
    nlohmann::json record = RunRecord(*work, spec, schema);
    if (record.contains("error")) ++work->errors;  // made by the runner: thrown, crashed, killed
    AddRunFields(*work, spec, &record);
    const bool success = record.value("success", false);
    if (!success) ++work->failed;
    try {
      work->appender.Append(record.dump());
    } catch (...) {
      std::lock_guard<std::mutex> lock(work->fatal_mutex);
      if (!work->fatal) work->fatal = std::current_exception();
      work->stop = true;
      return;
    }
    ++work->finished;
    ReportProgress(work, spec, success);
  }
}

// The runs of this shard that are not `done`; counts the shard's runs and the skipped ones.
std::vector<RunSpec> RunsToDo(const SweepConfig& config, const SweepOptions& options,
                              const std::set<std::string>& done, SweepSummary* summary) {
  std::vector<RunSpec> todo;
  for (const auto& spec : ExpandRuns(config)) {
    if (spec.index % options.shard_count != options.shard_index - 1) continue;
    ++summary->total;
    if (done.count(spec.key)) {
      ++summary->skipped;
      continue;
    }
    todo.push_back(spec);
  }
  return todo;
}

void WriteSweepRecord(const SweepConfig& config, const SweepOptions& options,
                      const std::string& config_hash, int runs_in_shard) {
  nlohmann::json sweep_record = {
      {"schema", "warmstart.sweep-run/1"},
      {"config", ToJson(config)},
      {"config_hash", config_hash},
      {"config_file", config.source},
      {"environment", RunEnvironment()},
      {"jobs", options.jobs},
      {"shard", std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count)},
      {"runs_in_shard", runs_in_shard}};
  WriteJsonFile(options.out_dir + "/sweep.json", sweep_record);
}

}  // namespace

void ParseShard(const std::string& text, const std::string& flag, SweepOptions* options) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    options->shard_index = std::stoi(text.substr(0, slash));
    options->shard_count = std::stoi(text.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError(flag + ": expected K/N (e.g. 2/4), got \"" + text + "\"");
  }
}

std::string SweepSummaryText(const SweepConfig& config, const SweepSummary& summary,
                             const std::string& out_dir) {
  std::ostringstream text;
  text << "sweep " << config.name << ": " << summary.ran << " runs in " << summary.wall_s
       << " s (" << summary.skipped << " already recorded), " << summary.failed
       << " unsuccessful, " << summary.errors << " errors\n"
       << "wrote " << out_dir << "/runs.jsonl\n";
  return text.str();
}

nlohmann::json RunEnvironment() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  std::string revision =
      CommandOutput("git -C '" WARMSTART_SOURCE_DIR "' rev-parse HEAD 2>/dev/null");
  if (revision.empty()) revision = "unknown";
  const bool dirty =
      !CommandOutput("git -C '" WARMSTART_SOURCE_DIR "' status --porcelain 2>/dev/null").empty();
  return {{"git_revision", revision},
          {"git_dirty", dirty},
          {"build_type", WARMSTART_BUILD_TYPE},
          {"host", host},
          {"cpu", CpuModel()},
          {"hardware_threads", std::thread::hardware_concurrency()}};
}

SweepSummary RunSweep(const SweepConfig& config, const SweepOptions& options,
                      const RunFunction& run, std::ostream& progress) {
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count) {
    throw InputError("--shard: expected K/N with 1 <= K <= N, got " +
                     std::to_string(options.shard_index) + "/" +
                     std::to_string(options.shard_count));
  }
  if (options.jobs < 1) throw InputError("--jobs: expected an integer >= 1");
  if (config.solves.timing.pin_cpu >= 0 && options.jobs != 1) {
    throw InputError(config.source +
                     ": solves.timing.pin_cpu: the runs of a pinned timing "
                     "study share one CPU, so it needs --jobs 1 (got --jobs " +
                     std::to_string(options.jobs) + ")");
  }
  if (IsIsolatedRunChild()) RunIsolatedChild(config, run);
  if (options.isolate && !(options.run_timeout_s > 0)) {
    throw InputError("--run-timeout: expected a number of seconds > 0");
  }
  if (options.isolate && options.child_command.empty()) {
    throw std::invalid_argument("RunSweep: isolate needs options.child_command");
  }
  const std::string runs_path = options.out_dir + "/runs.jsonl";
  const std::string config_hash = ConfigHash(config);
  std::filesystem::create_directories(options.out_dir);
  const std::set<std::string> done =
      KeysAlreadyRecorded(options.resume, runs_path, config_hash, progress);
  SweepSummary summary;
  const std::vector<RunSpec> todo = RunsToDo(config, options, done, &summary);
  WriteSweepRecord(config, options, config_hash, summary.total);

  DurableAppender appender(runs_path);
  SweepWork work(config, options, run, progress, todo, summary, appender, config_hash);
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(options.jobs, std::max<size_t>(1, todo.size())); ++j) {
    threads.emplace_back(RunWorker, &work);
  }
  for (auto& t : threads) t.join();
  if (work.live && !todo.empty()) progress << "\n";
  if (work.fatal) std::rethrow_exception(work.fatal);
  summary.ran = work.finished.load();
  summary.failed = work.failed.load();
  summary.errors = work.errors.load();
  summary.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - work.start).count();
  return summary;
}

}  // namespace warmstart::sweep
