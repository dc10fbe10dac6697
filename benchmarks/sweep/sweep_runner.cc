#include "benchmarks/sweep/sweep_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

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

// Test hooks of the kill-and-resume tests (tests/sweep/sweep_cli_test.cc), read once per
// process from the environment; unset, they change nothing.
//   WARMSTART_TEST_RECORD_PADDING_BYTES=N: each record line gets N spaces before its closing
//     brace: the same JSON value, in a write large enough to be torn by a kill.
//   WARMSTART_TEST_TEAR_APPEND_BYTES=N with WARMSTART_TEST_TEAR_APPEND_MARKER=PATH: the first
//     append of each appender (a sweep process has one) writes the first N bytes of its line
//     (fsync'ed), creates PATH and waits 60 s before it writes the rest, so that a test can kill
//     it with a torn last line.
struct AppendTestHooks {
  size_t padding_bytes = 0;
  size_t tear_after_bytes = 0;
  std::string tear_marker;
};

const AppendTestHooks& TestHooks() {
  static const AppendTestHooks hooks = [] {
    AppendTestHooks h;
    if (const char* padding = std::getenv("WARMSTART_TEST_RECORD_PADDING_BYTES")) {
      h.padding_bytes = std::strtoul(padding, nullptr, 10);
    }
    const char* tear = std::getenv("WARMSTART_TEST_TEAR_APPEND_BYTES");
    const char* marker = std::getenv("WARMSTART_TEST_TEAR_APPEND_MARKER");
    if (tear && marker) {
      h.tear_after_bytes = std::strtoul(tear, nullptr, 10);
      h.tear_marker = marker;
    }
    return h;
  }();
  return hooks;
}

// Writes text[from, to) to fd; the errno of a failed write, or 0.
int WriteRange(int fd, const std::string& text, size_t from, size_t to) {
  while (from < to) {
    const ssize_t n = write(fd, text.data() + from, to - from);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    from += static_cast<size_t>(n);
  }
  return 0;
}

// Appends whole lines to a file, each followed by fsync. A kill can still end a large write()
// between page copies: the file may then end in one torn line (no newline), which the next
// --resume cuts off before it appends (RecordedKeys) and readers ignore with a notice.
class DurableAppender {
 public:
  explicit DurableAppender(const std::string& path) : path_(path) {
    fd_ = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd_ < 0) throw InputError(path + ": cannot open for appending: " + std::strerror(errno));
  }
  ~DurableAppender() {
    if (fd_ >= 0) close(fd_);
  }
  // Throws InputError when the line cannot be written whole (a full disk, an I/O error); the
  // file is then cut back to its previous whole records.
  void Append(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    const AppendTestHooks& hooks = TestHooks();
    std::string text = line;
    if (hooks.padding_bytes > 0 && !text.empty() && text.back() == '}') {
      text.insert(text.size() - 1, hooks.padding_bytes, ' ');
    }
    text += "\n";
    const off_t before = lseek(fd_, 0, SEEK_END);
    size_t split = 0;  // where the tear hook pauses; 0: no pause
    if (!hooks.tear_marker.empty() && !tore_once_) {
      tore_once_ = true;
      split = std::min(hooks.tear_after_bytes, text.size());
    }
    int error = WriteRange(fd_, text, 0, split);
    if (error == 0 && split > 0) {
      fsync(fd_);
      std::ofstream(hooks.tear_marker) << split << "\n";
      std::this_thread::sleep_for(std::chrono::seconds(60));
    }
    if (error == 0) error = WriteRange(fd_, text, split, text.size());
    if (error != 0) {
      if (before >= 0 && ftruncate(fd_, before) == 0) fsync(fd_);
      throw InputError(path_ + ": cannot append a run record (" + std::strerror(error) +
                       "); the records before it are intact, rerun with --resume once there "
                       "is room");
    }
    if (fsync(fd_) != 0)
      throw std::runtime_error(path_ + ": fsync failed: " + std::strerror(errno));
  }

 private:
  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
  bool tore_once_ = false;
};

std::string FormatSeconds(double s) {
  std::ostringstream out;
  const int total = static_cast<int>(s + 0.5);
  if (total >= 3600) out << total / 3600 << "h";
  if (total >= 60) out << std::setw(total >= 3600 ? 2 : 1) << std::setfill('0') << (total / 60) % 60 << "m";
  out << std::setw(total >= 60 ? 2 : 1) << std::setfill('0') << total % 60 << "s";
  return out.str();
}

nlohmann::json FailureRecord(const std::string& schema, const std::string& reason,
                             const std::string& error) {
  return {{"schema", schema}, {"success", false}, {"failure_reason", reason}, {"error", error}};
}

void WriteAll(int fd, const std::string& text) {
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    written += static_cast<size_t>(n);
  }
}

// How a parent names the run its child is to run, and where the child writes the record.
constexpr char kChildIndexVariable[] = "WARMSTART_ISOLATED_RUN_INDEX";
constexpr char kChildKeyVariable[] = "WARMSTART_ISOLATED_RUN_KEY";
constexpr int kChildRecordFd = 3;

// In the child: runs the run named by the environment, writes its record (or an error record)
// to kChildRecordFd and exits without returning.
[[noreturn]] void RunIsolatedChild(const SweepConfig& config, const RunFunction& run) {
  const std::string schema =
      config.experiment == "solves" ? "warmstart.solves/1" : "warmstart.flight/1";
  const std::string index_text = std::getenv(kChildIndexVariable);
  const char* key = std::getenv(kChildKeyVariable);
  std::string text;
  try {
    const RunSpec* found = nullptr;
    const std::vector<RunSpec> runs = ExpandRuns(config);
    for (const auto& spec : runs) {
      if (std::to_string(spec.index) == index_text) found = &spec;
    }
    if (!found || !key || found->key != key) {
      throw std::runtime_error("isolated child: run " + index_text + " (" + (key ? key : "?") +
                               ") is not in the sweep this process expanded");
    }
    text = run(*found).dump();
  } catch (const std::exception& e) {
    text = FailureRecord(schema, "error", e.what()).dump();
  }
  WriteAll(kChildRecordFd, text);
  close(kChildRecordFd);
  std::fflush(nullptr);
  _exit(0);  // skip static destructors: nothing of this process outlives the record
}

// A pipe for the child's record, as `fds`. The write end is above kChildRecordFd, so that the
// dup2 in the child always makes a new, inheritable descriptor; every other descriptor of ours
// stays close-on-exec, so children spawned at once by other jobs never hold this pipe open.
void OpenRecordPipe(int fds[2]) {
  if (pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  const int write_fd = fcntl(fds[1], F_DUPFD_CLOEXEC, 10);
  close(fds[1]);
  fds[1] = write_fd;
  if (write_fd < 0) {
    close(fds[0]);
    throw std::runtime_error(std::string("fcntl: ") + std::strerror(errno));
  }
}

// Our environment, with the run the child is to run in place of any such entries of ours.
std::vector<std::string> ChildEnvironment(const RunSpec& spec) {
  std::vector<std::string> environment;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    if (entry.rfind(std::string(kChildIndexVariable) + "=", 0) == 0 ||
        entry.rfind(std::string(kChildKeyVariable) + "=", 0) == 0) {
      continue;
    }
    environment.push_back(entry);
  }
  environment.push_back(std::string(kChildIndexVariable) + "=" + std::to_string(spec.index));
  environment.push_back(std::string(kChildKeyVariable) + "=" + spec.key);
  return environment;
}

// Starts `command` for `spec` with the write end of `fds` as its kChildRecordFd and its stdout
// on /dev/null. When it cannot, closes both ends of `fds` and throws.
pid_t SpawnChild(const RunSpec& spec, const std::vector<std::string>& command, const int fds[2]) {
  std::vector<std::string> environment = ChildEnvironment(spec);
  std::vector<char*> envp, argv;
  for (auto& entry : environment) envp.push_back(entry.data());
  envp.push_back(nullptr);
  std::vector<std::string> arguments = command;
  for (auto& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], kChildRecordFd);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned =
      posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error(std::string("posix_spawn: ") + std::strerror(spawned));
  }
  return pid;
}

// Appends what arrives on `fd` to `text` until the writer closes its end; true when timeout_s
// (from now) runs out first.
bool ReadUntilClosed(int fd, double timeout_s, std::string* text) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buffer[65536];
  for (;;) {
    const double left_ms =
        std::chrono::duration<double, std::milli>(deadline - std::chrono::steady_clock::now())
            .count();
    if (left_ms <= 0) return true;
    pollfd p{fd, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min(left_ms, 1000.0)) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;  // EOF: the child closed its end (done or dead)
    text->append(buffer, static_cast<size_t>(n));
  }
}

// The run's record out of the child's `text` and wait `status`, or the failure record of a child
// that timed out, died of a signal, exited without a record or sent one that does not parse.
nlohmann::json ChildRecord(const std::string& schema, double timeout_s, bool timed_out, int status,
                           const std::string& text) {
  if (timed_out) {
    std::ostringstream what;
    what << "still running after --run-timeout " << timeout_s << " s: killed";
    nlohmann::json record = FailureRecord(schema, "timeout", what.str());
    record["wall_timeout_s"] = timeout_s;  // distinguishes it from a flight's own sim timeout
    return record;
  }
  if (WIFSIGNALED(status)) {
    const int signal_number = WTERMSIG(status);
    nlohmann::json record =
        FailureRecord(schema, "crashed",
                      std::string("the run's process died of signal ") +
                          std::to_string(signal_number) + " (" + strsignal(signal_number) + ")");
    record["signal"] = signal_number;
    record["signal_name"] = sigabbrev_np(signal_number)
                                ? std::string("SIG") + sigabbrev_np(signal_number)
                                : std::to_string(signal_number);
    return record;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || text.empty()) {
    nlohmann::json record =
        FailureRecord(schema, "crashed",
                      "the run's process exited with status " +
                          std::to_string(WEXITSTATUS(status)) + " without a record");
    record["exit_code"] = WEXITSTATUS(status);
    return record;
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return FailureRecord(schema, "crashed",
                         std::string("unreadable record from the run's process: ") + e.what());
  }
}

// Runs `spec` in a fresh child process (options.child_command) that sends its record back
// through a pipe. A child killed by a signal is a "crashed" run, one still running after
// timeout_s a "timeout" (SIGKILLed).
nlohmann::json RunInChild(const RunSpec& spec, const std::string& schema,
                          const SweepOptions& options) {
  const double timeout_s = options.run_timeout_s;
  int fds[2];
  OpenRecordPipe(fds);
  const pid_t pid = SpawnChild(spec, options.child_command, fds);
  close(fds[1]);
  std::string text;
  const bool timed_out = ReadUntilClosed(fds[0], timeout_s, &text);
  close(fds[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return ChildRecord(schema, timeout_s, timed_out, status, text);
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
    record = work.options.isolate ? RunInChild(spec, schema, work.options) : work.run(spec);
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

// The keys of the runs already recorded in `runs_path` (none without options.resume, where the
// file must be empty or missing).
std::set<std::string> KeysAlreadyRecorded(const SweepOptions& options, const std::string& runs_path,
                                          const std::string& config_hash, std::ostream& progress) {
  std::filesystem::create_directories(options.out_dir);
  if (!options.resume && std::filesystem::exists(runs_path) &&
      std::filesystem::file_size(runs_path) > 0) {
    throw InputError(runs_path +
                     ": already holds runs; pass --resume to continue that sweep, or "
                     "choose another --out");
  }
  bool cut_torn_line = false;
  const std::vector<std::string> recorded = RecordedKeys(runs_path, &config_hash, &cut_torn_line);
  if (cut_torn_line) {
    progress << runs_path << ": 1 torn final line cut off (an interrupted append); its run is "
             << "redone\n";
  }
  return std::set<std::string>(recorded.begin(), recorded.end());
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

std::vector<std::string> RecordedKeys(const std::string& runs_path,
                                      const std::string* expected_config_hash,
                                      bool* cut_torn_line) {
  if (cut_torn_line) *cut_torn_line = false;
  std::vector<std::string> keys;
  std::ifstream in(runs_path);
  if (!in) return keys;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  size_t begin = 0;
  int line_number = 0;
  size_t good_end = 0;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    ++line_number;
    if (end == std::string::npos) break;  // a torn last line: dropped below
    const std::string line = text.substr(begin, end - begin);
    if (!line.empty()) {
      nlohmann::json record;
      try {
        record = nlohmann::json::parse(line);
      } catch (const nlohmann::json::exception& e) {
        throw InputError(runs_path + ":" + std::to_string(line_number) + ": not a JSON record");
      }
      if (!record.is_object() || !record.contains("key") || !record["key"].is_string()) {
        throw InputError(runs_path + ":" + std::to_string(line_number) +
                         ": expected a run record with a \"key\"");
      }
      keys.push_back(record["key"].get<std::string>());
      if (expected_config_hash != nullptr) {
        const std::string hash = record.contains("config_hash") && record["config_hash"].is_string()
                                     ? record["config_hash"].get<std::string>()
                                     : std::string("(none)");
        if (hash != *expected_config_hash) {
          throw InputError(
              runs_path + ":" + std::to_string(line_number) + ": recorded with config hash " +
              hash + ", but this sweep hashes to " + *expected_config_hash +
              " (another config, or runs of an older world generator, whose worlds differ: see "
              "docs/formats.md); --resume would mix them. Choose another --out");
        }
      }
    }
    begin = end + 1;
    good_end = begin;
  }
  if (good_end < text.size()) {  // truncate the torn line so that appends start clean
    std::filesystem::resize_file(runs_path, good_end);
    if (cut_torn_line) *cut_torn_line = true;
  }
  return keys;
}

bool IsIsolatedRunChild() { return std::getenv(kChildIndexVariable) != nullptr; }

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
  const std::set<std::string> done = KeysAlreadyRecorded(options, runs_path, config_hash, progress);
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
