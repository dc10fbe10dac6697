// The sweep command end to end on short real flights: an interrupted (SIGKILLed) sweep resumes
// to exactly the records of an uninterrupted one, and --jobs does not change results.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sim/flight.h"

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

size_t LineCount(const std::string& path) {
  std::ifstream in(path);
  return std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
}

class SweepCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    WriteInputs();
    std::filesystem::remove_all(kDir + "/whole");
    ASSERT_EQ(RunCli("sweep " + kDir + "/sweep.json --out " + kDir + "/whole"), 0);
  }
};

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

TEST_F(SweepCliTest, KilledSweepResumesWithoutLosingOrRepeatingARun) {
  const std::string out = kDir + "/killed";
  std::filesystem::remove_all(out);
  const pid_t pid = fork();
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
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed";
  const size_t before = Records(out).size();
  EXPECT_GE(before, 2u);
  EXPECT_LT(before, 6u);
  EXPECT_NE(RunCli("sweep " + kDir + "/sweep.json --out " + out), 0);  // refuses without --resume
  ASSERT_EQ(RunCli("sweep " + kDir + "/sweep.json --out " + out + " --resume"), 0);
  EXPECT_EQ(Records(out), Records(kDir + "/whole"));
}

}  // namespace
