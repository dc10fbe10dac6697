#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/statistics.h"

namespace warmstart::reports {

// A metric summarised over a cell's flights: over the successful ones (as the paper) and over
// all of them.
struct MetricSummary {
  double mean_successful = 0, mean_all = 0, median_all = 0;
  Interval bootstrap_all;  // 95% interval of mean_all
  int count_all = 0;       // flights with a finite value
};

// Paired comparison of a planner against the reference planner over the flights both flew
// (same scene, world seed and run seed).
struct PairedComparison {
  int pairs = 0;
  double relative_change = 0;  // mean(planner) / mean(reference) - 1 over the pairs
  double wilcoxon_p = 1;
};

struct PlanningCell {
  std::string scene, planner;
  int flights = 0, successes = 0;
  double success_rate = 0;
  Interval success_wilson;
  MetricSummary cost, replan_time_ms, iterations;
  bool has_comparison = false;  // false for the reference itself
  PairedComparison iterations_vs_reference, replan_time_vs_reference;
};

struct PlanningTable {
  std::string reference;
  std::vector<std::string> scenes;    // in first-seen order, plus "all" at the end
  std::vector<std::string> planners;  // in first-seen order
  std::vector<PlanningCell> cells;    // scene-major
  const PlanningCell* Find(const std::string& scene, const std::string& planner) const;
};

// Per scene and planner (and over all scenes), from warmstart.flight/1 records.
PlanningTable BuildPlanningTable(const std::vector<nlohmann::json>& runs,
                                 const std::string& reference_planner);

std::string PlanningMarkdown(const PlanningTable& table);
// booktabs, the layout of the paper's Table planning_results, best value per metric in bold.
std::string PlanningLatex(const PlanningTable& table);
nlohmann::json PlanningJson(const PlanningTable& table);

// The tracking study: position and velocity RMSE and late splices per scene and planner.
std::string TrackingMarkdown(const std::vector<nlohmann::json>& runs);
nlohmann::json TrackingJson(const std::vector<nlohmann::json>& runs);

}  // namespace warmstart::reports
