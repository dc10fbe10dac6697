#include "benchmarks/sweep/runs_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace warmstart::sweep {
namespace {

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

}  // namespace

DurableAppender::DurableAppender(const std::string& path) : path_(path) {
  fd_ = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd_ < 0) throw InputError(path + ": cannot open for appending: " + std::strerror(errno));
}

DurableAppender::~DurableAppender() {
  if (fd_ >= 0) close(fd_);
}

void DurableAppender::Append(const std::string& line) {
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

std::set<std::string> KeysAlreadyRecorded(bool resume, const std::string& runs_path,
                                          const std::string& config_hash, std::ostream& progress) {
  if (!resume && std::filesystem::exists(runs_path) &&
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

}  // namespace warmstart::sweep
