// The sweep command end to end on short real flights: an interrupted (SIGKILLed) sweep resumes
// to exactly the records of an uninterrupted one, and --jobs does not change results.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "benchmarks/sweep/solves_runner.h"
#include "common/fnv1a.h"
#include "sim/flight.h"
#include "sim/flight_record.h"

namespace {

// ctest runs each test in its own process: one directory per process.
const std::string kDir = ::testing::TempDir() + "/sweep_cli_test-" + std::to_string(getpid());

// A short course: goal 8 m away, two poles near the line.
void WriteInputs() {
  std::filesystem::create_directories(kDir);
  std::ofstream(kDir + "/short.world.json") << R"({
    "schema": "warmstart.world/1", "name": "short", "start": [0, 0, 2], "goal": [8, 0, 2],
    "bounds": {"min": [-3, -5, 0], "max": [11, 5, 6]},
    "obstacles": [{"type": "cylinder", "center": [3.5, 0.3, 2.5], "radius": 0.4, "height": 5},
                  {"type": "box", "center": [6, -0.6, 2.5], "size": [0.8, 0.8, 5], "yaw": 0.3}]})";
  std::ofstream(kDir + "/sweep.json") << R"({
    "schema": "warmstart.sweep/1", "name": "short", "scenes": [{"world_file": "short.world.json"}],
    "world_seeds": [1, 2, 3], "runs_per_cell": 1, "planners": ["uniform", "astar"],
    "flight": {"latency_model": "fixed", "position_noise_stddev_m": 0.02}})";
  std::ofstream(kDir + "/solves.json") << R"({
    "schema": "warmstart.sweep/1", "name": "short-solves", "experiment": "solves",
    "scenes": [{"world_file": "short.world.json"}], "world_seeds": [1, 2],
    "solves": {"source_planner": "uniform", "max_problems_per_flight": 4},
    "planners": ["uniform", "astar",
                 {"initializer": "multistart", "label": "left", "params": {"offsets_m": [0.6]}},
                 {"initializer": "multistart", "label": "right", "params": {"offsets_m": [-0.6]}}]})";
}

int RunCli(const std::string& args) {
  return std::system((std::string(WARMSTART_BINARY) + " " + args + " 2>/dev/null").c_str());
}

std::map<std::string, nlohmann::json> Records(const std::string& dir) {
  std::map<std::string, nlohmann::json> out;
  std::ifstream in(dir + "/runs.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    const auto record = nlohmann::json::parse(line);
    EXPECT_TRUE(out.emplace(record["key"], warmstart::sim::WithoutWallClockFields(record)).second)
        << "run recorded twice: " << record["key"];
  }
  return out;
}

// Runs the CLI with its stdout discarded and its stderr in `stderr_path`; its exit status.
int RunCliKeepingStderr(const std::string& args, const std::string& stderr_path) {
  return std::system((std::string(WARMSTART_BINARY) + " " + args + " >/dev/null 2>" +
                      stderr_path).c_str());
}

// A solves sweep's records by "world seed|planner", without timings, run keys, config and sweep
// name (what two runs of the same problems must share); `each_problem` sees (and may edit) every
// problem first.
std::map<std::string, nlohmann::json> SolvesResultsBySeedAndPlanner(
    const std::string& dir, const std::function<void(nlohmann::json&)>& each_problem) {
  std::map<std::string, nlohmann::json> out;
  std::ifstream in(dir + "/runs.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json record = nlohmann::json::parse(line);
    for (auto& p : record["problems"]) each_problem(p);
    nlohmann::json results = warmstart::sweep::SolvesWithoutTimings(record);
    for (const char* key : {"key", "config_hash", "config", "sweep"}) results.erase(key);
    out.emplace(std::to_string(record["world_seed"].get<int>()) + "|" +
                    record["planner"].get<std::string>(),
                results);
  }
  return out;
}

std::string TextOf(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

size_t LineCount(const std::string& path) {
  std::ifstream in(path);
  return std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
}

class SweepCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    WriteInputs();
    std::filesystem::remove_all(kDir + "/whole");
    const auto start = std::chrono::steady_clock::now();
    ASSERT_EQ(RunCli("sweep " + kDir + "/sweep.json --out " + kDir + "/whole"), 0);
    whole_sweep_ms_ = std::chrono::duration<double, std::milli>(
                          std::chrono::steady_clock::now() - start)
                          .count();
  }
  // Wall time of the uninterrupted one-job sweep on this machine, now: the scale of the kill
  // instants, so that a loaded machine or a sanitizer build still gets killed mid-sweep.
  static double whole_sweep_ms_;
};
double SweepCliTest::whole_sweep_ms_ = 0;

TEST_F(SweepCliTest, EveryRunOnceWithItsIdentity) {
  const auto records = Records(kDir + "/whole");
  ASSERT_EQ(records.size(), 6u);
  for (const auto& [key, r] : records) {
    EXPECT_EQ(r["schema"], "warmstart.flight/1");
    for (const char* field : {"scene", "world_seed", "run_seed", "planner", "success"}) {
      EXPECT_TRUE(r.contains(field)) << field;
    }
  }
}

TEST_F(SweepCliTest, TwoJobsGiveTheSameResults) {
  std::filesystem::remove_all(kDir + "/jobs2");
  ASSERT_EQ(RunCli("sweep " + kDir + "/sweep.json --out " + kDir + "/jobs2 --jobs 2"), 0);
  EXPECT_EQ(Records(kDir + "/jobs2"), Records(kDir + "/whole"));
}

// What a SIGKILL may leave in runs.jsonl: whole records, each once and each the record of the
// uninterrupted sweep, then at most one torn final line. A kill can end a large write() between
// page copies, so the last line may be the beginning of a record: not empty, starting with '{',
// no newline in it. Any other damage (a line in the middle that does not parse, a key twice)
// fails the test.
struct KilledRuns {
  std::map<std::string, nlohmann::json> records;
  size_t whole_bytes = 0;  // the file up to its last newline
  std::string torn;        // what follows it
};

KilledRuns ReadKilledRuns(const std::string& dir,
                          const std::map<std::string, nlohmann::json>& whole) {
  KilledRuns killed;
  const std::string text = TextOf(dir + "/runs.jsonl");
  size_t begin = 0;
  for (int line_number = 1;; ++line_number) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;
    const auto record = nlohmann::json::parse(text.substr(begin, end - begin), nullptr, false);
    EXPECT_FALSE(record.is_discarded())
        << dir << "/runs.jsonl:" << line_number << ": a line before the last does not parse";
    if (record.is_discarded()) return killed;
    const auto stripped = warmstart::sim::WithoutWallClockFields(record);
    const std::string key = record["key"];
    EXPECT_TRUE(killed.records.emplace(key, stripped).second) << "run recorded twice: " << key;
    const auto expected = whole.find(key);
    EXPECT_TRUE(expected != whole.end() && expected->second == stripped)
        << "run " << key << " differs from the uninterrupted sweep's";
    begin = end + 1;
  }
  killed.whole_bytes = begin;
  killed.torn = text.substr(begin);
  if (!killed.torn.empty()) {
    EXPECT_EQ(killed.torn.front(), '{') << "the torn final line is not a record's beginning";
  }
  return killed;
}

// A test-only padding (sweep_runner.cc's test hooks) makes every record line over 64 KiB: spaces
// before its closing brace, the same JSON value.
constexpr char kRecordPaddingBytes[] = "70000";
// An aimed kill: the sweep pauses inside its first append after this many bytes of the line.
constexpr size_t kTearBytes = 20000;

// Starts `warmstart sweep --resume --jobs 2` on `out` with padded records; with `tear_marker`,
// its first append pauses after kTearBytes and creates that file.
// Throws when fork fails (a pid of -1 must never reach kill()).
pid_t StartResumingSweep(const std::string& out, const std::string& tear_marker) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    setenv("WARMSTART_TEST_RECORD_PADDING_BYTES", kRecordPaddingBytes, 1);
    if (!tear_marker.empty()) {
      setenv("WARMSTART_TEST_TEAR_APPEND_BYTES", std::to_string(kTearBytes).c_str(), 1);
      setenv("WARMSTART_TEST_TEAR_APPEND_MARKER", tear_marker.c_str(), 1);
    }
    const int null_fd = open("/dev/null", O_WRONLY);
    dup2(null_fd, STDERR_FILENO);
    close(null_fd);
    execl(WARMSTART_BINARY, WARMSTART_BINARY, "sweep", (kDir + "/sweep.json").c_str(), "--out",
          out.c_str(), "--resume", "--jobs", "2", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// True once `path` exists; false when `pid` exits first or 120 s pass.
bool WaitForFileOrExit(const std::string& path, pid_t pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(path)) return true;
    siginfo_t info{};
    if (waitid(P_PID, pid, &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) {
      return false;  // exited (not reaped: the caller waits for it)
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST_F(SweepCliTest, KilledSweepResumesWithoutLosingOrRepeatingARun) {
  const std::string out = kDir + "/killed";
  std::filesystem::remove_all(out);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0) << "fork: " << std::strerror(errno);
  if (pid == 0) {
    execl(WARMSTART_BINARY, WARMSTART_BINARY, "sweep", (kDir + "/sweep.json").c_str(), "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it after the second record, in the middle of the sweep.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (LineCount(out + "/runs.jsonl") < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the sweep finished (or crashed) before it could be killed";
  const size_t before = ReadKilledRuns(out, Records(kDir + "/whole")).records.size();
  EXPECT_GE(before, 2u);
  EXPECT_LT(before, 6u);
  EXPECT_NE(RunCli("sweep " + kDir + "/sweep.json --out " + out), 0);  // refuses without --resume
  ASSERT_EQ(RunCli("sweep " + kDir + "/sweep.json --out " + out + " --resume"), 0);
  EXPECT_EQ(Records(out), Records(kDir + "/whole"));
}

// 100 SIGKILLs, each followed by --resume with two jobs, on records padded past 64 KiB. Most land
// at instants drawn from a seeded generator, scaled to this machine's time for the uninterrupted
// sweep. The 10th and 11th of every ten (kills 9, 10, 19, 20, ...) are aimed at an append: a
// test hook pauses it after its first kTearBytes, so that the torn-record path is taken on every
// run. The first of a pair must leave exactly that torn line; the second, in the next resume,
// must leave exactly its own after the same whole records, which shows that the resume cut the
// first off before it appended anything (else the torn line would be two appends long). After
// each kill the file holds what a kill may leave (ReadKilledRuns) and keeps every record the
// previous kill left. Whenever a resumed sweep finishes, it must hold every run exactly once, with
// the records of the uninterrupted sweep; then it starts over from an empty directory, so that
// kills land in every stage of a sweep. A resume finishes by luck (a kill instant after its last
// run), and at the latest after 25 kills, when one resume is left to finish unkilled. This goes on
// until 100 kills have landed.
TEST_F(SweepCliTest, HundredKillsAtRandomInstantsLoseAndRepeatNothing) {
  // WARMSTART_SMALL_TESTS (scripts/sanitize.sh): 12 kills, for the slower sanitizer builds.
  const bool small = std::getenv("WARMSTART_SMALL_TESTS") != nullptr;
  const int wanted_kills = small ? 12 : 100;
  const std::string out = kDir + "/killed100";
  const std::string marker = kDir + "/killed100-tear";
  std::filesystem::remove_all(out);
  const auto whole = Records(kDir + "/whole");
  // The two-job resumes record their first runs after about 0.2 of the one-job sweep's time:
  // kills up to 0.3 of it land before, during and after the first appends.
  const double max_delay_ms = std::max(100.0, 0.3 * whole_sweep_ms_);
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> delay_fraction(0, 1);
  int kills = 0, completions = 0, aimed_tears = 0, cut_before_append = 0, random_tears = 0;
  KilledRuns last;  // what the previous kill left
  bool last_was_aimed_tear = false;
  int kills_at_last_completion = 0;
  for (int attempt = 0; kills < wanted_kills && attempt < 1000; ++attempt) {
    const bool aimed = kills % 10 == 9 || (kills % 10 == 0 && kills > 0);
    const bool left_to_finish = !aimed && kills - kills_at_last_completion >= 25;
    std::filesystem::remove(marker);
    const pid_t pid = StartResumingSweep(out, aimed ? marker : "");
    bool paused_in_append = false;
    if (aimed) {
      paused_in_append = WaitForFileOrExit(marker, pid);
    } else if (!left_to_finish) {
      std::this_thread::sleep_for(
          std::chrono::duration<double, std::milli>(max_delay_ms * delay_fraction(rng)));
    }
    if (!left_to_finish) kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) {
      ASSERT_EQ(WTERMSIG(status), SIGKILL) << "attempt " << attempt << " crashed";
      ++kills;
      KilledRuns now = ReadKilledRuns(out, whole);
      for (const auto& [key, record] : last.records) {
        EXPECT_EQ(now.records.count(key), 1u) << "run " << key << " was lost after " << kills
                                              << " kills";
      }
      if (paused_in_append) {
        ++aimed_tears;
        EXPECT_EQ(now.torn.size(), kTearBytes) << "an aimed kill, after " << kills << " kills";
        EXPECT_TRUE(nlohmann::json::parse(now.torn, nullptr, false).is_discarded())
            << "the torn line of an aimed kill parses";
        if (last_was_aimed_tear) {  // the resume cut the previous torn line before appending
          EXPECT_EQ(now.whole_bytes, last.whole_bytes) << "after " << kills << " kills";
          ++cut_before_append;
        }
      } else if (!now.torn.empty()) {
        ++random_tears;
      }
      last = std::move(now);
      last_was_aimed_tear = paused_in_append;
      continue;
    }
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "attempt " << attempt;
    EXPECT_EQ(Records(out), whole) << "after " << kills << " kills";
    ++completions;
    kills_at_last_completion = kills;
    last = KilledRuns();
    last_was_aimed_tear = false;
    std::filesystem::remove_all(out);
  }
  std::cout << kills << " kills (" << aimed_tears << " aimed inside an append, " << random_tears
            << " random ones that tore a line), " << completions
            << " completed sweeps; kill instants 0-" << max_delay_ms << " ms\n";
  EXPECT_EQ(kills, wanted_kills);
  EXPECT_GE(aimed_tears, 2);
  EXPECT_GE(cut_before_append, 1) << "no aimed kill followed another's torn line";
  ASSERT_EQ(RunCli("sweep " + kDir + "/sweep.json --out " + out + " --resume"), 0);
  EXPECT_EQ(Records(out), whole);
  // A resume is left to finish after every 25 kills without a completion, so at least one
  // completion per 25 kills before the last kill (3 for 100: at kills 25, 50, 75); more by luck,
  // fewer never. (The bound was wanted_kills / 25 = 4, which failed on a loaded machine, where no
  // kill instant falls after a resume's last run.)
  EXPECT_GE(completions, (wanted_kills - 1) / 25);
}

// A sweep killed while it appends a record leaves a torn final line; `report` reads the whole
// records before it and says so, and the next --resume cuts it off, says so, and redoes its run.
TEST_F(SweepCliTest, ATornFinalLineIsReportedThenCutOffByResume) {
  const std::string out = kDir + "/torn";
  const std::string marker = kDir + "/torn-tear";
  std::filesystem::remove_all(out);
  std::filesystem::remove(marker);
  const pid_t pid = StartResumingSweep(out, marker);
  const bool paused_in_append = WaitForFileOrExit(marker, pid);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_TRUE(paused_in_append) << "the sweep never paused inside an append";
  const auto whole = Records(kDir + "/whole");
  const KilledRuns killed = ReadKilledRuns(out, whole);
  EXPECT_TRUE(killed.records.empty());
  ASSERT_EQ(killed.torn.size(), kTearBytes);

  const std::string runs = out + "/runs.jsonl";
  const std::string notice =
      runs + ": 1 torn final line ignored (the run will be redone by --resume)";
  const std::string report_err = kDir + "/torn-report.err";
  // No whole record yet: the report refuses, after naming the torn line.
  EXPECT_NE(RunCliKeepingStderr("report " + out, report_err), 0);
  EXPECT_NE(TextOf(report_err).find(notice), std::string::npos) << TextOf(report_err);

  const std::string resume_err = kDir + "/torn-resume.err";
  ASSERT_EQ(RunCliKeepingStderr("sweep " + kDir + "/sweep.json --out " + out + " --resume",
                                resume_err),
            0);
  EXPECT_NE(TextOf(resume_err).find(runs + ": 1 torn final line cut off"), std::string::npos)
      << TextOf(resume_err);
  EXPECT_EQ(Records(out), whole);
}

// Broken plugins (tests/sweep/test_broken_plugin.cc) under --isolate: crashes and hangs become
// records, the sweep goes on; the runs that do finish equal the same runs in-process.
TEST(IsolatedSweepCliTest, CrashesAndHangsAreRecordedAndTheSweepGoesOn) {
  WriteInputs();
  const std::string kept = R"("uniform", "broken-throw", "broken-nan", "broken-wrong-size",
                 "broken-raw-wrong-size")";
  std::ofstream(kDir + "/broken.json") << R"({
    "schema": "warmstart.sweep/1", "name": "broken", "scenes": [{"world_file": "short.world.json"}],
    "world_seeds": [1], "planners": [)" + kept +
                                              R"(, "broken-segfault", "broken-abort",
                 {"initializer": "broken-oversleep", "params": {"sleep_s": 1000}}],
    "flight": {"latency_model": "fixed"}})";
  std::ofstream(kDir + "/survivors.json") << R"({
    "schema": "warmstart.sweep/1", "name": "broken", "scenes": [{"world_file": "short.world.json"}],
    "world_seeds": [1], "planners": [)" + kept + R"(], "flight": {"latency_model": "fixed"}})";
  const std::string plugin = std::string("--plugin ") + BROKEN_PLUGIN_PATH + " ";
  for (const char* dir : {"/isolated", "/in-process"}) std::filesystem::remove_all(kDir + dir);
  // Sanitizer builds (WARMSTART_SMALL_TESTS) fly several times slower.
  const bool small = std::getenv("WARMSTART_SMALL_TESTS") != nullptr;
  const std::string timeout = small ? "60" : "10";
  ASSERT_EQ(RunCli(plugin + "sweep " + kDir + "/broken.json --out " + kDir +
                   "/isolated --isolate --run-timeout " + timeout + " --jobs 2"),
            0);
  std::map<std::string, nlohmann::json> by_planner;
  {
    std::ifstream in(kDir + "/isolated/runs.jsonl");
    std::string line;
    while (std::getline(in, line)) {
      const auto r = nlohmann::json::parse(line);
      by_planner[r["planner"]] = r;
    }
  }
  ASSERT_EQ(by_planner.size(), 8u);
  EXPECT_TRUE(by_planner["uniform"]["success"].get<bool>());
  EXPECT_EQ(by_planner["broken-segfault"]["failure_reason"], "crashed");
#if defined(WARMSTART_SANITIZED)  // AddressSanitizer catches the SIGSEGV, reports it and aborts
  EXPECT_EQ(by_planner["broken-segfault"]["signal"], SIGABRT);
#elif defined(WARMSTART_THREAD_SANITIZED)  // ThreadSanitizer reports it and exits with its code
  EXPECT_TRUE(by_planner["broken-segfault"].contains("signal") ||
              by_planner["broken-segfault"].contains("exit_code"))
      << by_planner["broken-segfault"].dump();
#else
  EXPECT_EQ(by_planner["broken-segfault"]["signal"], SIGSEGV);
  EXPECT_EQ(by_planner["broken-segfault"]["signal_name"], "SIGSEGV");
#endif
  EXPECT_EQ(by_planner["broken-abort"]["failure_reason"], "crashed");
  EXPECT_EQ(by_planner["broken-abort"]["signal"], SIGABRT);
  EXPECT_EQ(by_planner["broken-oversleep"]["failure_reason"], "timeout");
  EXPECT_EQ(by_planner["broken-oversleep"]["wall_timeout_s"], std::stod(timeout));
  // A throwing initializer falls back to the uniform guess; bad guesses are failed replans.
  EXPECT_TRUE(by_planner["broken-throw"]["replans"].get<int>() > 0);
  for (const char* name : {"broken-nan", "broken-wrong-size", "broken-raw-wrong-size"}) {
    EXPECT_EQ(by_planner[name]["failure_reason"], "planner_failure") << name;
    EXPECT_FALSE(by_planner[name].contains("error")) << name;
  }
  for (const auto& [name, r] : by_planner) EXPECT_EQ(r["schema"], "warmstart.flight/1") << name;

  // The survivors in-process give the same records as in their child processes.
  ASSERT_EQ(RunCli(plugin + "sweep " + kDir + "/survivors.json --out " + kDir + "/in-process"), 0);
  const auto in_process = Records(kDir + "/in-process");
  ASSERT_EQ(in_process.size(), 5u);
  auto result_only = [](nlohmann::json r) {  // the two sweeps differ in their planner lists
    for (const char* key : {"key", "config_hash", "sweep_index"}) r.erase(key);
    return r;
  };
  for (const auto& [key, r] : in_process) {
    EXPECT_EQ(result_only(r),
              result_only(warmstart::sim::WithoutWallClockFields(by_planner[r["planner"]])))
        << key;
  }
  // The report reads crashed and killed runs like any failed run.
  EXPECT_EQ(
      RunCli(plugin + "report " + kDir + "/isolated --table planning -o " + kDir + "/broken.md"),
      0);
}

// The shipped quick sweep, re-run, gives the records digested in tests/sweep/quick-sweep.digest
// (one line per run: its key and the FNV-1a 64 of its record without the wall-clock fields, as
// nlohmann::json dumps it). A refactor that changes no behaviour leaves every line as it is; a
// change that alters results shows here, and the digest is rewritten with
//   WARMSTART_WRITE_QUICK_DIGEST=tests/sweep/quick-sweep.digest ctest -R QuickSweep
// in the same change that regenerates reports/paper/.
TEST(QuickSweepTest, RecordsMatchTheCommittedDigest) {
#if defined(WARMSTART_SANITIZED) || defined(WARMSTART_THREAD_SANITIZED)
  GTEST_SKIP() << "27 flights under a sanitizer take minutes; the normal build checks this";
#endif
  const char* source_dir = std::getenv("WARMSTART_SOURCE_DIR");
  ASSERT_NE(source_dir, nullptr);
  const std::string source(source_dir);
  std::filesystem::remove_all(kDir + "/quick");
  ASSERT_EQ(RunCli("sweep " + source + "/benchmarks/configs/quick.json --out " + kDir +
                   "/quick --jobs 2"),
            0);
  std::map<std::string, std::string> rerun;  // key -> digest
  for (const auto& [key, record] : Records(kDir + "/quick")) {
    rerun[key] = warmstart::Hex16(warmstart::Fnv1a64(record.dump()));
  }
  if (const char* out = std::getenv("WARMSTART_WRITE_QUICK_DIGEST")) {
    std::ofstream digest(std::string(out[0] == '/' ? "" : source + "/") + out);
    for (const auto& [key, hash] : rerun) digest << key << " " << hash << "\n";
    GTEST_SKIP() << "wrote the digest to " << out;
  }
  std::map<std::string, std::string> committed;
  std::ifstream digest(source + "/tests/sweep/quick-sweep.digest");
  std::string key, hash;
  while (digest >> key >> hash) committed[key] = hash;
  ASSERT_EQ(committed.size(), 27u);  // 3 scenes x 3 world seeds x 3 planners
  EXPECT_EQ(rerun.size(), committed.size());
  for (const auto& [run, expected] : committed) {
    const auto it = rerun.find(run);
    ASSERT_NE(it, rerun.end()) << "run " << run << " is missing from the re-run";
    EXPECT_EQ(it->second, expected) << "run " << run << " gives another record than committed";
  }
}

// A solves sweep: every planner solves the same recorded problems (same fingerprints), --jobs 2
// gives the same records apart from timings, and the solves and cases tables read them.
TEST(SolvesSweepCliTest, PlannersSolveTheSameProblemsAndJobsDoNotMatter) {
  WriteInputs();
  auto load = [](const std::string& dir) {
    std::map<std::string, nlohmann::json> out;
    std::ifstream in(dir + "/runs.jsonl");
    std::string line;
    while (std::getline(in, line)) {
      const auto record = nlohmann::json::parse(line);
      out.emplace(record["key"], warmstart::sweep::SolvesWithoutTimings(record));
    }
    return out;
  };
  for (const char* dir : {"/solves1", "/solves2"}) std::filesystem::remove_all(kDir + dir);
  ASSERT_EQ(RunCli("sweep " + kDir + "/solves.json --out " + kDir + "/solves1"), 0);
  ASSERT_EQ(RunCli("sweep " + kDir + "/solves.json --out " + kDir + "/solves2 --jobs 2"), 0);
  const auto one = load(kDir + "/solves1");
  ASSERT_EQ(one.size(), 8u);  // 2 worlds x 4 planners
  EXPECT_EQ(load(kDir + "/solves2"), one);
  // Each run in a child process of its own gives the same records.
  std::filesystem::remove_all(kDir + "/solves-isolated");
  ASSERT_EQ(RunCli("sweep " + kDir + "/solves.json --out " + kDir +
                   "/solves-isolated --jobs 2 --isolate --run-timeout 120"),
            0);
  EXPECT_EQ(load(kDir + "/solves-isolated"), one);
  std::map<std::string, std::set<std::string>> fingerprints;  // world seed|index -> prints
  for (const auto& [key, r] : one) {
    EXPECT_EQ(r["schema"], "warmstart.solves/1");
    EXPECT_EQ(r["problem_count"], 4);
    ASSERT_EQ(r["problems"].size(), 4u);
    for (const auto& p : r["problems"]) {
      fingerprints[std::to_string(r["world_seed"].get<int>()) + "|" +
                   std::to_string(p["index"].get<int>())]
          .insert(p["fingerprint"].get<std::string>());
      EXPECT_TRUE(p.contains("iterations"));
      EXPECT_FALSE(p.contains("total_ms"));  // stripped: a timing
    }
  }
  ASSERT_EQ(fingerprints.size(), 8u);
  for (const auto& [problem, prints] : fingerprints) EXPECT_EQ(prints.size(), 1u) << problem;
  EXPECT_EQ(RunCli("report " + kDir + "/solves1 --table solves -o " + kDir + "/solves.md"), 0);
  EXPECT_EQ(RunCli("report " + kDir + "/solves1 --table cases -o " + kDir + "/cases.md"), 0);
  EXPECT_NE(RunCli("report " + kDir + "/solves1 --table planning"), 0);
  std::ifstream md(kDir + "/solves.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| short.world | astar | 8 (2) |"), std::string::npos) << text;
}

// The timing protocol (solves.timing): warm-up and repeated solves on one pinned CPU give the
// same results as one solve each, record the median times with their spread, and need --jobs 1.
TEST(SolvesSweepCliTest, RepeatedPinnedTimingKeepsTheResults) {
  WriteInputs();
  nlohmann::json config = nlohmann::json::parse(std::ifstream(kDir + "/solves.json"));
  config["planners"] = {"uniform", "astar"};
  std::ofstream(kDir + "/untimed.json") << config.dump();
  config["solves"]["timing"] = {{"repeats", 3}, {"warmup", 1}, {"pin_cpu", 0}};
  std::ofstream(kDir + "/timed.json") << config.dump();
  for (const char* dir : {"/untimed", "/timed"}) std::filesystem::remove_all(kDir + dir);
  ASSERT_EQ(RunCli("sweep " + kDir + "/untimed.json --out " + kDir + "/untimed"), 0);
  EXPECT_NE(RunCli("sweep " + kDir + "/timed.json --out " + kDir + "/timed --jobs 2"), 0);
  ASSERT_EQ(RunCli("sweep " + kDir + "/timed.json --out " + kDir + "/timed --jobs 1"), 0);
  // Results by (world seed, planner): the timed sweep has its own config hash and run keys.
  auto load = [](const std::string& dir, bool timed) {
    return SolvesResultsBySeedAndPlanner(dir, [&](nlohmann::json& p) {
      if (timed) {
        EXPECT_EQ(p["repeats"], 3);
        EXPECT_EQ(p["repeats_identical"], true);
        EXPECT_LE(p["total_min_ms"].get<double>(), p["total_ms"].get<double>());
        EXPECT_LE(p["total_ms"].get<double>(), p["total_max_ms"].get<double>());
        for (const char* key : {"repeats", "repeats_identical"}) p.erase(key);
      } else {
        EXPECT_FALSE(p.contains("repeats"));
      }
    });
  };
  const auto untimed = load(kDir + "/untimed", false);
  ASSERT_EQ(untimed.size(), 4u);  // 2 worlds x 2 planners
  EXPECT_EQ(load(kDir + "/timed", true), untimed);
}

// The cold regime (solves.timing.evict_cache_kib): the caches are filled with other data before
// every solve, which changes no result; the records carry each solve's fault and context-switch
// counts; the pooled report of two such runs (two sweeps) pairs problems within each run and
// counts the source flights, not the runs, as clusters. A negative size is refused by name.
TEST(SolvesSweepCliTest, ColdTimingEvictsCachesAndKeepsTheResults) {
  WriteInputs();
  nlohmann::json config = nlohmann::json::parse(std::ifstream(kDir + "/solves.json"));
  config["planners"] = {"uniform", "astar"};
  std::ofstream(kDir + "/warm.json") << config.dump();
  config["solves"]["timing"] = {
      {"repeats", 1}, {"warmup", 0}, {"pin_cpu", -1}, {"evict_cache_kib", 1024}};
  std::ofstream(kDir + "/cold1.json") << config.dump();
  config["name"] = config.value("name", "solves") + "-again";
  std::ofstream(kDir + "/cold2.json") << config.dump();
  for (const char* dir : {"/warm", "/cold1", "/cold2"}) std::filesystem::remove_all(kDir + dir);
  ASSERT_EQ(RunCli("sweep " + kDir + "/warm.json --out " + kDir + "/warm"), 0);
  ASSERT_EQ(RunCli("sweep " + kDir + "/cold1.json --out " + kDir + "/cold1 --jobs 2"), 0);
  ASSERT_EQ(RunCli("sweep " + kDir + "/cold2.json --out " + kDir + "/cold2 --jobs 2"), 0);
  auto load = [](const std::string& dir, bool cold) {
    return SolvesResultsBySeedAndPlanner(dir, [&](nlohmann::json& p) {
      EXPECT_EQ(p.contains("minor_faults"), cold);
      EXPECT_EQ(p.contains("involuntary_switches"), cold);
      if (cold) p.erase("repeats"), p.erase("repeats_identical");
    });
  };
  const auto warm = load(kDir + "/warm", false);
  ASSERT_EQ(warm.size(), 4u);
  EXPECT_EQ(load(kDir + "/cold1", true), warm);
  const std::string pooled = kDir + "/cold-pooled.json";
  ASSERT_EQ(RunCli("report " + kDir + "/cold1 " + kDir + "/cold2 --table solves --format json -o " +
                   pooled),
            0);
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(pooled))["solves"];
  for (const auto& c : report["cells"]) {
    if (c["planner"] != "astar") continue;
    EXPECT_EQ(c["problems"], 16);       // 2 runs x 2 flights x 4 problems
    EXPECT_EQ(c["source_flights"], 2);  // the runs share their source flights
    EXPECT_EQ(c["iterations_vs_reference"]["pairs"], 16);
    EXPECT_EQ(c["iterations_vs_reference"]["clusters"], 2);
    EXPECT_TRUE(c["minor_faults_mean"].is_number());
    EXPECT_TRUE(c["break_even_ms"].is_number());
  }
  config["solves"]["timing"]["evict_cache_kib"] = -1;
  std::ofstream(kDir + "/bad-cold.json") << config.dump();
  EXPECT_NE(RunCliKeepingStderr("sweep " + kDir + "/bad-cold.json --out " + kDir + "/bad-cold",
                                kDir + "/bad-cold.err"),
            0);
  const std::string err = TextOf(kDir + "/bad-cold.err");
  EXPECT_NE(err.find("evict_cache_kib"), std::string::npos) << err;
}

}  // namespace
