// The sweep command end to end on short real flights: an interrupted (SIGKILLed) sweep resumes
// to exactly the records of an uninterrupted one, and --jobs does not change results.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "benchmarks/sweep/solves_runner.h"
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
  EXPECT_NE(text.find("| short.world | astar | 8 |"), std::string::npos) << text;
}

}  // namespace
