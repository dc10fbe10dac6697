#pragma once

// The paper's absolute numbers (/work/shared/paper's neo-planner.tex), once for every table
// that compares with them. scripts/paper_summary.py holds the same numbers for its claims.

#include <string>
#include <vector>

namespace warmstart::reports {

// One scene of the paper's Table "planning_results" (20 flights per planner and scene): the
// Baseline and NEO columns (Geo is not re-built here).
struct PaperPlanningScene {
  std::string scene;  // this project's scene name
  double baseline_success_rate, neo_success_rate;
  double baseline_trajectory_cost, neo_trajectory_cost;
  double baseline_replan_time_s, neo_replan_time_s;
  double baseline_iterations, neo_iterations;  // "Avg. Opt. Iterations"
};

// One scene of the paper's Table "tracking_err" (ten flights per scene, 0.8 s injected planning
// delay): average RMSE without (dTf = 0 s) and with (dTf = 1 s) the foreseeing horizon.
struct PaperTrackingScene {
  std::string scene;
  double position_rmse_without_m, velocity_rmse_without_mps;
  double position_rmse_with_m, velocity_rmse_with_mps;
};

// Scenes 1-9 in the paper's order: poles, forest, bricks, random-4 .. random-9.
const std::vector<PaperPlanningScene>& PaperPlanningScenes();
// Scenes 1-3: poles, forest, bricks.
const std::vector<PaperTrackingScene>& PaperTrackingScenes();

// The scene's entry, nullptr when the paper has none.
const PaperPlanningScene* FindPaperPlanningScene(const std::string& scene);
const PaperTrackingScene* FindPaperTrackingScene(const std::string& scene);

}  // namespace warmstart::reports
