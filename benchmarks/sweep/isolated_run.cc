#include "benchmarks/sweep/isolated_run.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace warmstart::sweep {
namespace {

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

}  // namespace

bool IsIsolatedRunChild() { return std::getenv(kChildIndexVariable) != nullptr; }

nlohmann::json FailureRecord(const std::string& schema, const std::string& reason,
                             const std::string& error) {
  return {{"schema", schema}, {"success", false}, {"failure_reason", reason}, {"error", error}};
}

// The record goes to kChildRecordFd; _exit, not return, so that nothing else of the sweep runs.
[[noreturn]] void RunIsolatedChild(const SweepConfig& config,
                                   const std::function<nlohmann::json(const RunSpec&)>& run) {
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

nlohmann::json RunInChild(const RunSpec& spec, const std::string& schema,
                          const std::vector<std::string>& child_command, double timeout_s) {
  int fds[2];
  OpenRecordPipe(fds);
  const pid_t pid = SpawnChild(spec, child_command, fds);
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

}  // namespace warmstart::sweep
