// The solves and cases tables against values computed by hand on small fixed records.
#include "reports/solves_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "reports/cases_table.h"

namespace warmstart::reports {
namespace {

using ::testing::HasSubstr;

// A problem: iterations, total ms, cost, accepted, lateral path offset (a straight path along x
// shifted sideways by `y`), fingerprint.
nlohmann::json Problem(int index, int iterations, double ms, double cost, bool accepted, double y,
                       const std::string& print = "") {
  nlohmann::json path = nlohmann::json::array();
  for (int i = 0; i < 11; ++i) path.push_back({i * 0.5, y, 2.0});
  return {{"index", index},
          {"sim_time_s", index * 1.0},
          {"fingerprint", print.empty() ? "p" + std::to_string(index) : print},
          {"iterations", iterations},
          {"total_ms", ms},
          {"total_cpu_ms", ms},
          {"init_ms", 0.0},
          {"opt_ms", ms},
          {"total_iterations", iterations},
          {"evaluations", 2 * iterations},
          {"attempts", 1},
          {"cost", {{"total", cost}}},
          {"accepted", accepted},
          {"path", path}};
}

nlohmann::json Record(const std::string& planner, const std::string& initializer,
                      std::vector<nlohmann::json> problems, nlohmann::json params = {}) {
  return {{"schema", "warmstart.solves/1"}, {"scene", "poles"}, {"world_seed", 1},
          {"run_seed", 7},     {"planner", planner},  {"initializer", initializer},
          {"planner_params", params.is_null() ? nlohmann::json::object() : params},
          {"problems", problems}};
}

TEST(SolvesTableTest, MeansAndPairedChangesByHand) {
  const std::vector<nlohmann::json> runs = {
      Record("U", "uniform", {Problem(0, 20, 0.2, 10, true, 0), Problem(1, 30, 0.4, 20, true, 0)}),
      Record("N", "neural", {Problem(0, 10, 0.1, 10, true, 0), Problem(1, 15, 0.2, 12, false, 0)}),
      Record("E", "multistart", {Problem(0, 40, 0.6, 8, true, 0), Problem(1, 40, 0.6, 12, true, 0)})};
  const auto problems = FlattenSolves(runs);
  ASSERT_EQ(problems.size(), 6u);
  const SolvesTable table = BuildSolvesTable(problems, {"U", "E"});
  // One scene: no pooled "all" cells; U is the reference, E the cost reference.
  ASSERT_EQ(table.cells.size(), 3u);
  EXPECT_TRUE(table.cells[0].is_reference);
  EXPECT_TRUE(table.cells[2].is_cost_reference);
  EXPECT_EQ(table.cells[1].planner, "N");
  EXPECT_DOUBLE_EQ(table.cells[1].iterations_mean, 12.5);
  const nlohmann::json j = SolvesJson(table);
  const auto& n = j["cells"][1];
  EXPECT_EQ(n["planner"], "N");
  EXPECT_EQ(n["accepted"], 1);
  EXPECT_DOUBLE_EQ(n["iterations_mean"], 12.5);
  EXPECT_DOUBLE_EQ(n["total_ms_mean"], 0.15000000000000002);
  // 12.5 / 25 - 1 = -0.5; 0.15 / 0.3 - 1 = -0.5; costs 11 vs 10 -> +10%.
  // Secondary, all problems: 12.5 / 25 - 1; primary, only problem 0 (N's problem 1 was not
  // accepted): 10 / 20 - 1.
  EXPECT_NEAR(n["iterations_vs_reference_all"]["relative_change"], -0.5, 1e-12);
  EXPECT_EQ(n["iterations_vs_reference_all"]["pairs"], 2);
  EXPECT_NEAR(n["iterations_vs_reference"]["relative_change"], -0.5, 1e-12);
  EXPECT_EQ(n["iterations_vs_reference"]["pairs"], 1);
  EXPECT_NEAR(n["time_vs_reference"]["relative_change"], -0.5, 1e-12);
  EXPECT_NEAR(n["cost_vs_cost_reference"]["relative_change"], 0.1, 1e-12);
  // Optimizer time over iterations: 0.15 ms / 12.5 = 12 us; over evaluations 6 us.
  EXPECT_NEAR(n["opt_us_per_iteration"], 12.0, 1e-9);
  EXPECT_NEAR(n["opt_us_per_evaluation"], 6.0, 1e-9);
  EXPECT_DOUBLE_EQ(n["evaluations_mean"], 25.0);
  const std::string md = SolvesMarkdown(table);
  // Both problems come from one source flight: one cluster, so the resamples of the mean all
  // draw {10, 15} together (the interval is the point); problem by problem it would be [10, 15].
  EXPECT_THAT(md, HasSubstr("| poles | N | 2 (1) | 0.500 | 12.50 [12.50, 12.50] (12.5) | "
                            "25.00 [25.00, 25.00] | 1.00 | 0.150 [0.150, 0.150] (0.150) |"));
  EXPECT_DOUBLE_EQ(n["iterations_bootstrap95"][0], 12.5);
  EXPECT_DOUBLE_EQ(n["iterations_bootstrap95"][1], 12.5);
  EXPECT_EQ(n["source_flights"], 1);
  EXPECT_EQ(n["iterations_vs_reference_all"]["clusters"], 1);
  EXPECT_DOUBLE_EQ(n["iterations_vs_reference_all"]["permutation_p"], 1.0);
  EXPECT_THAT(md, HasSubstr("| poles | N (both accepted, primary) | -50.0% [-50.0%, -50.0%]"));
  EXPECT_THAT(md, HasSubstr("| poles | N (all problems, secondary) | -50.0%"));
}

// Timed repeats (solves.timing) give a spread section; untimed records give none.
TEST(SolvesTableTest, TimedRepeatsReportTheirRunToRunSpread) {
  auto timed = [](nlohmann::json p, double min_ms, double max_ms) {
    p["repeats"] = 5;
    p["total_min_ms"] = min_ms;
    p["total_max_ms"] = max_ms;
    return p;
  };
  // U: spreads (0.22 - 0.18) / 0.2 = 0.2 and (0.42 - 0.38) / 0.4 = 0.1.
  const std::vector<nlohmann::json> runs = {
      Record("U", "uniform",
             {timed(Problem(0, 20, 0.2, 10, true, 0), 0.18, 0.22),
              timed(Problem(1, 30, 0.4, 20, true, 0), 0.38, 0.42)}),
      Record("N", "neural", {Problem(0, 10, 0.1, 10, true, 0), Problem(1, 15, 0.2, 12, true, 0)})};
  const auto problems = FlattenSolves(runs);
  const std::vector<TimingSpread> spreads = TimingSpreads(problems);
  ASSERT_EQ(spreads.size(), 1u);  // N has no repeats
  EXPECT_EQ(spreads[0].planner, "U");
  EXPECT_EQ(spreads[0].repeats, 5);
  EXPECT_NEAR(spreads[0].median_relative_spread, 0.15, 1e-12);
  EXPECT_NEAR(spreads[0].p90_relative_spread, 0.2, 1e-12);
  const SolvesTable table = BuildSolvesTable(problems, {"U", ""});
  ASSERT_EQ(table.timing_spreads.size(), 1u);
  EXPECT_THAT(SolvesMarkdown(table), HasSubstr("| U | 2 | 5 | 15.0% | 20.0% |"));
  EXPECT_EQ(SolvesJson(table)["timing_spread"][0]["repeats"], 5);
  const auto untimed = FlattenSolves({runs[1]});
  EXPECT_TRUE(TimingSpreads(untimed).empty());
  const SolvesTable untimed_table = BuildSolvesTable(untimed, {"", ""});
  EXPECT_EQ(SolvesMarkdown(untimed_table).find("Run-to-run"), std::string::npos);
  EXPECT_FALSE(SolvesJson(untimed_table).contains("timing_spread"));
}

TEST(SolvesTableTest, ProblemsThatDifferBetweenPlannersAreAnError) {
  const std::vector<nlohmann::json> runs = {
      Record("U", "uniform", {Problem(0, 20, 0.2, 10, true, 0, "aaaa")}),
      Record("N", "neural", {Problem(0, 10, 0.1, 10, true, 0, "bbbb")})};
  try {
    FlattenSolves(runs);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("poles|1|7|0 differs between planners"));
  }
  EXPECT_THROW(FlattenSolves({{{"schema", "warmstart.flight/1"}}}), InputError);
}

TEST(CasesTableTest, PicksDistinctOptimaAndSaysWhereOthersLand) {
  // Problem 0: all starts in one optimum (not a case). Problem 1: left ends 1 m to the side at a
  // higher cost, NEO lands with straight and right. Problem 2: distinct, smaller spread, and
  // right is rejected: ranked after problem 1.
  const std::vector<nlohmann::json> runs = {
      Record("straight", "multistart",
             {Problem(0, 20, 0.2, 5, true, 0), Problem(1, 20, 0.2, 5, true, 0),
              Problem(2, 20, 0.2, 6, true, 0)}),
      Record("left", "multistart",
             {Problem(0, 20, 0.2, 5, true, 0), Problem(1, 20, 0.3, 9, true, 1.0),
              Problem(2, 20, 0.2, 6, true, 0)}),
      Record("right", "multistart",
             {Problem(0, 20, 0.2, 5, true, 0), Problem(1, 20, 0.2, 5, true, 0.05),
              Problem(2, 20, 0.2, 600, false, -1.0)}),
      Record("NEO", "neural",
             {Problem(0, 10, 0.1, 5, true, 0), Problem(1, 10, 0.1, 5, true, 0.02),
              Problem(2, 10, 0.1, 6, true, 0)})};
  CasesOptions options;
  options.starts = {"straight", "left", "right"};
  options.cases = 3;
  const auto problems = FlattenSolves(runs);
  const nlohmann::json j = CasesJson(problems, options);
  EXPECT_EQ(j["eligible_problems"], 3);
  EXPECT_EQ(j["distinct_optima_problems"], 2);
  ASSERT_EQ(j["cases"].size(), 2u);
  EXPECT_EQ(j["cases"][0]["problem"], "poles|1|7|1");  // every start flyable: first
  EXPECT_NEAR(j["cases"][0]["cost_spread"], 0.8, 1e-12);
  EXPECT_EQ(j["cases"][0]["others"]["NEO"]["lands_in"], "straight = right");
  EXPECT_EQ(j["cases"][1]["problem"], "poles|1|7|2");
  EXPECT_EQ(j["reaches_best_start"]["NEO"], 3);
  const std::string md = CasesMarkdown(problems, options);
  EXPECT_THAT(md, HasSubstr("| Case 1 (poles seed 1, replan 1 at t = 1.0 s) | Trajectory cost | "
                            "**5.00** | 9.00 | **5.00** | 5.00 |"));
  EXPECT_THAT(md, HasSubstr("600.00 (rejected)"));
  options.starts = {"straight"};
  EXPECT_THROW(CasesJson(problems, options), InputError);
}

}  // namespace
}  // namespace warmstart::reports
