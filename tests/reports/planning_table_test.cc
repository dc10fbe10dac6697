#include "reports/planning_table.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace warmstart::reports {
namespace {

using ::testing::HasSubstr;

nlohmann::json Flight(const std::string& scene, const std::string& planner, int run, bool success,
                      double cost, double time_ms, double iterations) {
  return {{"schema", "warmstart.flight/1"},
          {"key", scene + planner + std::to_string(run)},
          {"scene", scene},
          {"planner", planner},
          {"world_seed", 1},
          {"run_seed", run},
          {"success", success},
          {"trajectory_cost", cost},
          {"mean_replan_time_ms", time_ms},
          {"mean_iterations", iterations},
          {"trajectory_cost_paper_text", cost / 2},
          {"mean_evaluations", 2 * iterations},
          {"opt_time_per_iteration_ms", 0.01}};
}

// Two scenes, two planners, four paired runs each; "neural" needs 25% fewer iterations.
std::vector<nlohmann::json> FixedRuns() {
  std::vector<nlohmann::json> runs;
  for (const char* scene : {"poles", "forest"}) {
    for (int run = 0; run < 4; ++run) {
      const double base = 10 + run;
      runs.push_back(Flight(scene, "uniform", run, run != 3, 38 + run, 0.4 + 0.1 * run, base));
      runs.push_back(Flight(scene, "neural", run, true, 37 + run, 0.3 + 0.1 * run, 0.75 * base));
    }
  }
  return runs;
}

TEST(PlanningTableTest, StatisticsMatchHandComputedValues) {
  const PlanningTable table = BuildPlanningTable(FixedRuns(), "uniform");
  EXPECT_EQ(table.scenes, (std::vector<std::string>{"poles", "forest", "all"}));
  const PlanningCell* uniform = table.Find("poles", "uniform");
  ASSERT_NE(uniform, nullptr);
  EXPECT_EQ(uniform->flights, 4);
  EXPECT_EQ(uniform->successes, 3);
  EXPECT_DOUBLE_EQ(uniform->success_rate, 0.75);
  EXPECT_DOUBLE_EQ(uniform->cost.mean_successful, 39);        // (38 + 39 + 40) / 3
  EXPECT_DOUBLE_EQ(uniform->cost.mean_all, 39.5);
  EXPECT_DOUBLE_EQ(uniform->iterations.mean_successful, 11);  // (10 + 11 + 12) / 3
  EXPECT_DOUBLE_EQ(uniform->iterations.median_all, 11.5);
  EXPECT_FALSE(uniform->has_comparison);
  EXPECT_DOUBLE_EQ(uniform->iterations.median_successful, 11);
  EXPECT_DOUBLE_EQ(uniform->evaluations.mean_successful, 22);
  EXPECT_DOUBLE_EQ(uniform->opt_us_per_iteration.mean_successful, 10);  // 0.01 ms
  EXPECT_FALSE(uniform->has_comparison);
  const PlanningCell* neural = table.Find("poles", "neural");
  ASSERT_TRUE(neural->has_comparison);
  // Secondary: all 4 pairs. Primary: the 3 pairs both completed (uniform fails run 3).
  EXPECT_EQ(neural->iterations_vs_reference.all.pairs, 4);
  EXPECT_NEAR(neural->iterations_vs_reference.all.relative_change, -0.25, 1e-12);
  EXPECT_NEAR(neural->iterations_vs_reference.all.wilcoxon_p, 2.0 / 16, 1e-12);  // all lower
  EXPECT_EQ(neural->iterations_vs_reference.completed.pairs, 3);
  EXPECT_NEAR(neural->iterations_vs_reference.completed.relative_change, -0.25, 1e-12);
  EXPECT_NEAR(neural->iterations_vs_reference.completed.wilcoxon_p, 2.0 / 8, 1e-12);
  EXPECT_NEAR(neural->iterations_vs_reference.completed.bootstrap.low, -0.25, 1e-12);
  EXPECT_NEAR(neural->iterations_vs_reference.completed.bootstrap.high, -0.25, 1e-12);
  // Cost: neural 37+run vs uniform 38+run over runs 0..2: (37+38+39) / (38+39+40) - 1.
  EXPECT_NEAR(neural->cost_vs_reference.completed.relative_change, 114.0 / 117.0 - 1, 1e-12);
  // Holm over the two scenes: both p = 0.25, so both adjust to min(1, 2 x 0.25).
  EXPECT_NEAR(neural->iterations_vs_reference.completed.wilcoxon_p_holm, 0.5, 1e-12);
  // Success: only neural completed run 3 -> 1 discordant pair, McNemar p = 1.
  EXPECT_EQ(neural->success_vs_reference.only_planner, 1);
  EXPECT_EQ(neural->success_vs_reference.only_reference, 0);
  EXPECT_DOUBLE_EQ(neural->success_vs_reference.mcnemar_p, 1.0);
  const PlanningCell* all = table.Find("all", "neural");
  EXPECT_EQ(all->flights, 8);
  // 8 pairs whose differences come in 4 tied pairs: the normal approximation, variance
  // 8*9*17/24 - 4*6/48 = 50.5, W+ = 0 against a mean of 18.
  EXPECT_NEAR(all->iterations_vs_reference.all.wilcoxon_p,
              std::erfc((18 - 0.5) / std::sqrt(50.5) / std::sqrt(2.0)), 1e-12);
  EXPECT_TRUE(std::isnan(all->iterations_vs_reference.all.wilcoxon_p_holm));  // pooled: one test
  EXPECT_EQ(all->success_vs_reference.only_planner, 2);
}

// A planner that never optimizes (0 iterations, e.g. neural-raw) is not bolded as the best.
TEST(PlanningTableTest, ZeroIterationsAreNotTheBest) {
  std::vector<nlohmann::json> runs = FixedRuns();
  for (int run = 0; run < 4; ++run) {
    runs.push_back(Flight("poles", "neural-raw", run, true, 50, 0.1, 0.0));
  }
  const std::string md = PlanningMarkdown(BuildPlanningTable(runs, "uniform"));
  // uniform 11.00 over its 3 successes, neural 0.75 * 11.5 = 8.62, neural-raw 0.00.
  EXPECT_THAT(md, HasSubstr("| poles | Avg. Opt. Iterations | 11.00 | **8.62** | 0.00 |"));
}

TEST(PlanningTableTest, LatexIsBalancedBooktabsAndBoldsTheBest) {
  const std::string tex = PlanningLatex(BuildPlanningTable(FixedRuns(), "uniform"));
  int depth = 0;
  for (char c : tex) {
    depth += c == '{' ? 1 : c == '}' ? -1 : 0;
    ASSERT_GE(depth, 0);
  }
  EXPECT_EQ(depth, 0);
  EXPECT_THAT(tex, HasSubstr("\\toprule"));
  EXPECT_THAT(tex, HasSubstr("\\midrule"));
  EXPECT_THAT(tex, HasSubstr("\\bottomrule"));
  EXPECT_THAT(tex, HasSubstr("\\begin{tabular}{cccc}"));
  // poles: success uniform 0.75 vs neural 1.00 -> neural bold; iterations 8.25 (neural) bold.
  EXPECT_THAT(tex, HasSubstr("Success Rate & 0.75 & \\textbf{1.00}"));
  EXPECT_THAT(tex, HasSubstr("Avg. Opt. Iterations & 11.00 & \\textbf{8.62}"));
  // Every row of the tabular has the same number of columns.
  size_t pos = 0;
  while ((pos = tex.find("Avg.", pos)) != std::string::npos) {
    const size_t end = tex.find("\\\\", pos);
    EXPECT_EQ(std::count(tex.begin() + pos, tex.begin() + end, '&'), 2);
    pos = end;
  }
}

TEST(PlanningTableTest, MarkdownHasPairedChangesAndJsonHasEveryCell) {
  const PlanningTable table = BuildPlanningTable(FixedRuns(), "uniform");
  const std::string md = PlanningMarkdown(table);
  EXPECT_THAT(md, HasSubstr("| poles | Success Rate | 0.75 | **1.00** |"));
  // Every flight of a scene shares world seed 1: one cluster, whose 2 sign patterns give the
  // permutation p = 1, while the Wilcoxon test over the 4 (3) pairs, which ignores the
  // clusters, gives 0.125 (0.250). Pooled: 2 clusters (the scenes), p = 2/4.
  EXPECT_THAT(md, HasSubstr("| poles | Iterations vs uniform, all flights (secondary) | | "
                            "-25.0% [-25.0%, -25.0%] p=1.000, Holm p=1.000; Wilcoxon p=0.125 "
                            "(n=4, 1 clusters, deff -) |"));
  EXPECT_THAT(md, HasSubstr("| poles | Iterations vs uniform, both completed (primary) | | "
                            "-25.0% [-25.0%, -25.0%] p=1.000, Holm p=1.000; Wilcoxon p=0.250 "
                            "(n=3, 1 clusters, deff -) |"));
  EXPECT_THAT(md, HasSubstr("| all | Iterations vs uniform, all flights (secondary) | | "
                            "-25.0% [-25.0%, -25.0%] p=0.500; Wilcoxon p=0.014 (n=8, 2 clusters"));
  // Success 4/4 vs 3/4 in one cluster: Newcombe's 90% interval of +25 points is wide.
  EXPECT_THAT(md, HasSubstr("| poles | Success difference vs uniform [Newcombe 90%], within +-5 "
                            "points? | | 25.0 [-19.7, 64.4] not shown (1 clusters, deff -) |"));
  EXPECT_THAT(md, HasSubstr("| poles | Success vs uniform (McNemar exact) | | +1/-0 p=1.000, "
                            "Holm p=1.000 |"));
  EXPECT_THAT(md, HasSubstr("| poles | Success [Wilson 95%] | 3/4 ["));
  EXPECT_THAT(md, HasSubstr("metric \"reference\""));
  const auto j = PlanningJson(table);
  EXPECT_EQ(j["schema"], "warmstart.report/1");
  EXPECT_EQ(j["cells"].size(), 6u);
  EXPECT_DOUBLE_EQ(j["margins"]["success_points"], kSuccessMarginPoints);
  const auto& neural = j["cells"][1];
  EXPECT_EQ(neural["iterations_vs_reference"]["all"]["clusters"], 1);
  EXPECT_FALSE(neural["success_vs_reference"]["equivalent"].get<bool>());
  // Cost 38.5 vs 39: a non-inferiority test at +3% over one cluster cannot reach 5%.
  EXPECT_DOUBLE_EQ(neural["cost_vs_reference"]["all"]["margin_test"]["p"], 0.5);
}

TEST(PlanningTableTest, MetricChoosesTheCostKeyAndIsNamed) {
  const PlanningTable table = BuildPlanningTable(FixedRuns(), "uniform", "paper-text");
  EXPECT_DOUBLE_EQ(table.Find("poles", "uniform")->cost.mean_successful, 19.5);  // 39 / 2
  EXPECT_THAT(PlanningMarkdown(table), HasSubstr("metric \"paper-text\""));
  EXPECT_THAT(PlanningLatex(table), HasSubstr("paper-text"));
  EXPECT_EQ(PlanningJson(table)["metric"], "paper-text");
  EXPECT_THROW(BuildPlanningTable(FixedRuns(), "uniform", "fancy"), std::exception);
}

}  // namespace
}  // namespace warmstart::reports
