#include "reports/run_records.h"

#include <filesystem>
#include <fstream>
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/support/error_of.h"

namespace warmstart::reports {
namespace {

using ::testing::HasSubstr;

std::string MakeDir(const std::string& name, const std::string& runs) {
  const std::string dir = ::testing::TempDir() + "/" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + name;
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/runs.jsonl") << runs;
  return dir;
}

using testing::ErrorOf;

// A complete flight record line with `key`, every metric 1, and `patch` applied.
std::string FlightLine(const std::string& key, const nlohmann::json& patch = {}) {
  nlohmann::json r = {{"schema", "warmstart.flight/1"},
                      {"key", key},
                      {"success", true},
                      {"failure_reason", ""},
                      {"scene", "poles"},
                      {"planner", "p"},
                      {"world_seed", 1},
                      {"run_seed", 2}};
  for (const char* k :
       {"trajectory_cost", "trajectory_cost_paper_text", "replans", "mean_replan_time_ms",
        "median_replan_time_ms", "mean_iterations", "median_iterations", "mean_total_iterations",
        "mean_evaluations", "mean_attempts", "retried_replans", "mean_init_time_ms",
        "mean_opt_time_ms", "opt_time_per_iteration_ms", "opt_time_per_evaluation_ms",
        "tracking_rmse_position_m", "tracking_rmse_velocity_mps", "late_splices"}) {
    r[k] = 1.0;
  }
  for (auto it = patch.begin(); it != patch.end(); ++it) {
    if (it.value().is_string() && it.value() == "<erase>") {
      r.erase(it.key());
    } else {
      r[it.key()] = it.value();
    }
  }
  return r.dump() + "\n";
}

TEST(RunRecordsTest, MergesShardsAndSkipsATornLastLine) {
  const auto a =
      MakeDir("a", FlightLine("k1") + R"({"schema":"warmstart.flight/1","key":"k2","suc)");
  const auto b = MakeDir("b", FlightLine("k3", {{"success", false}}));
  std::vector<std::string> notices;
  const auto runs = LoadRuns({a, b}, &notices);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1]["key"], "k3");
  EXPECT_EQ(notices, std::vector<std::string>{
                         a + "/runs.jsonl: 1 torn final line ignored (the run will be redone by "
                             "--resume)"});
  notices.clear();
  EXPECT_EQ(LoadRuns({b}, &notices).size(), 1u);
  EXPECT_TRUE(notices.empty());
}

// A line torn by a kill and then followed by more records (appends that did not cut it off
// first) is not a final line: it is an error naming the file and line.
TEST(RunRecordsTest, ATornLineInTheMiddleIsAnErrorNamingTheLine) {
  const std::string torn = R"({"schema":"warmstart.flight/1","key":"k2","suc)";
  const auto dir = MakeDir("middle", FlightLine("k1") + torn + FlightLine("k3"));
  EXPECT_THAT(ErrorOf([&] { LoadRuns({dir}); }), HasSubstr("runs.jsonl:2: not a JSON object"));
}

TEST(RunRecordsTest, MalformedMixedAndDuplicateLinesNameTheLine) {
  const auto bad = MakeDir("bad", FlightLine("k1") + "not json\n");
  EXPECT_THAT(ErrorOf([&] { LoadRuns({bad}); }), HasSubstr("runs.jsonl:2: not a JSON object"));
  const auto mixed =
      MakeDir("mixed", FlightLine("k1") + FlightLine("k2", {{"schema", "warmstart.solves/1"}}));
  EXPECT_THAT(ErrorOf([&] { LoadRuns({mixed}); }),
              HasSubstr("runs.jsonl:2: schema: expected \"warmstart.flight/1\""));
  const auto dup = MakeDir("dup", FlightLine("k1") + FlightLine("k1"));
  EXPECT_THAT(ErrorOf([&] { LoadRuns({dup}); }), HasSubstr("runs.jsonl:2: key: run \"k1\""));
  const auto unknown = MakeDir("unknown", R"({"schema":"warmstart.flight/9","key":"k1"})" "\n");
  EXPECT_THAT(ErrorOf([&] { LoadRuns({unknown}); }), HasSubstr("runs.jsonl:1: schema"));
  EXPECT_THAT(ErrorOf([&] { LoadRuns({"/nonexistent"}); }), HasSubstr("cannot open"));
}

TEST(RunRecordsTest, MissingRenamedOrMistypedKeysNameFileLineAndKey) {
  const auto renamed =
      MakeDir("renamed", FlightLine("k1") +
                             FlightLine("k2", {{"mean_iterations", "<erase>"}, {"mean_iters", 3}}));
  EXPECT_THAT(ErrorOf([&] { LoadRuns({renamed}); }),
              HasSubstr("runs.jsonl:2: mean_iterations: required key is missing"));
  const auto typed = MakeDir("typed", FlightLine("k1", {{"trajectory_cost", "cheap"}}));
  EXPECT_THAT(ErrorOf([&] { LoadRuns({typed}); }),
              HasSubstr("runs.jsonl:1: trajectory_cost: expected a number or null, got \"cheap\""));
  const auto no_scene = MakeDir("noscene", FlightLine("k1", {{"scene", "<erase>"}}));
  EXPECT_THAT(ErrorOf([&] { LoadRuns({no_scene}); }), HasSubstr("runs.jsonl:1: scene:"));
  // null stands for a value that was not finite; a run that threw needs only its identity.
  const auto ok = MakeDir("ok", FlightLine("k1", {{"opt_time_per_iteration_ms", nullptr}}) +
                                    FlightLine("k2", {{"failure_reason", "error"},
                                                      {"error", "boom"},
                                                      {"trajectory_cost", "<erase>"}}));
  EXPECT_EQ(LoadRuns({ok}).size(), 2u);
  const auto solves = MakeDir(
      "solves", R"({"schema":"warmstart.solves/1","key":"k1","success":true,"failure_reason":"",)"
                R"("scene":"s","planner":"p","world_seed":1,"run_seed":1,"problems":[{"index":0}]})"
                "\n");
  EXPECT_THAT(ErrorOf([&] { LoadRuns({solves}); }),
              HasSubstr("runs.jsonl:1: problems[0].iterations: required key is missing"));
}

}  // namespace
}  // namespace warmstart::reports
