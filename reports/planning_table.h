#pragma once

// The planning table of flight sweeps (warmstart.flight/1 records): per scene and planner,
// success, trajectory cost, replanning time and iterations (the paper's Table planning_results),
// with bootstrap intervals and paired comparisons against a reference planner; as Markdown,
// LaTeX and JSON. The tracking study of the same records is reports/tracking_table.h.

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reports/statistics.h"

namespace warmstart::reports {

// The flight-quality metric a table reports as "trajectory cost".
//   "reference":  the reference code's analysis (state every 0.1 s; length + speed penalty +
//                 100 x clearance penalty): the record's `trajectory_cost`.
//   "paper-text": the paper's text (state every 0.5 s; length + speed + clearance penalties
//                 with equal weights): `trajectory_cost_paper_text`.
// Throws InputError for another name.
const char* CostKeyOfMetric(const std::string& metric);
std::string DescribeMetric(const std::string& metric);  // one sentence, for captions

// The margins of the equivalence tests (TOST) the tables carry: a planner's success within
// +-5 points of the reference's, its trajectory cost at most 3% above (a one-sided,
// non-inferiority margin: lower cost is never a concern).
constexpr double kSuccessMarginPoints = 0.05;
constexpr double kCostUpperMargin = 0.03;

// A flight's cluster: the flights of one scene and world seed (all its run seeds) were drawn
// together. Resampling and permutation use these, not the flights.
std::string FlightCluster(const nlohmann::json& record);

// A per-flight metric summarised over a cell's flights: over the successful ones (as the paper)
// and over all of them; means with a cluster bootstrap 95% interval, and medians.
struct MetricSummary {
  double mean_successful = 0, median_successful = 0;
  Interval bootstrap_successful;  // 95% interval of mean_successful
  int count_successful = 0;       // successful flights with a finite value
  double mean_all = 0, median_all = 0;
  Interval bootstrap_all;
  int count_all = 0;
};

// Paired comparison of a planner against the reference planner over pairs of flights (same
// scene, world seed and run seed), clustered by FlightCluster: relative change of the mean,
// mean(planner) / mean(reference) - 1, its cluster bootstrap 95% interval, the sign-flip
// permutation p of the clusters, the Wilcoxon signed-rank p of the differences (robustness),
// clusters and design effect (ComparePaired); cost comparisons also carry the non-inferiority
// test at kCostUpperMargin.
struct PairedComparison : PairedChange {
  // Holm-adjusted across the scenes (NaN for the pooled row).
  double permutation_p_holm = std::numeric_limits<double>::quiet_NaN();
  double wilcoxon_p_holm = std::numeric_limits<double>::quiet_NaN();
};

// The per-flight value record[key] x scale summarised over `flights` (records without a finite
// value are left out).
MetricSummary SummariseFlights(const std::vector<const nlohmann::json*>& flights, const char* key,
                               double scale = 1.0);

// Primary: over the flights both planners completed (both successful). Secondary: over every
// pair of flights with a value, failures included.
struct MetricComparison {
  PairedComparison completed, all;
};

// Success against the reference over paired flights: the McNemar exact test (which treats the
// pairs as independent), and the equivalence test: the difference of the rates (planner -
// reference) with Newcombe's 90% interval on the effective number of pairs (the 2x2 counts over
// max(1, design effect of the paired differences)); equivalence within kSuccessMarginPoints is
// shown when that interval lies inside (-margin, +margin) (TOST at 5%) and there are at least 2
// clusters.
struct SuccessComparison {
  int pairs = 0, clusters = 0;
  int both = 0, neither = 0;
  int only_planner = 0, only_reference = 0;  // the discordant pairs
  double mcnemar_p = 1;
  double mcnemar_p_holm = 0;  // Holm-adjusted across the scenes (NaN for the pooled row)
  double difference = std::numeric_limits<double>::quiet_NaN();
  double design_effect = std::numeric_limits<double>::quiet_NaN();
  Interval newcombe90{std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::quiet_NaN()};
  bool equivalent = false;
};

struct PlanningCell {
  std::string scene, planner;
  int flights = 0, successes = 0;
  double success_rate = 0;
  Interval success_wilson;
  MetricSummary cost, replan_time_ms, iterations, total_iterations, evaluations, attempts,
      opt_us_per_iteration, opt_us_per_evaluation;
  // Iterations per solve, each retry attempt a solve (the reference's average_iter_num, which
  // the paper's iteration counts are): mean_iterations / mean_attempts of each flight.
  MetricSummary iterations_per_solve;
  // Replans per stop reason of the kept solve (optimizer::StopReason names), summed over the
  // cell's flights (records' `stop_reasons`; records from before it have none).
  std::map<std::string, int> stop_reasons;
  bool has_comparison = false;  // false for the reference itself
  SuccessComparison success_vs_reference;
  MetricComparison iterations_vs_reference, replan_time_vs_reference, cost_vs_reference;
};

// The scene of the rows pooled over all scenes.
inline constexpr char kAllScenes[] = "all";

struct PlanningTable {
  std::string reference;
  std::string metric = "reference";   // the trajectory-cost metric (CostKeyOfMetric)
  std::vector<std::string> scenes;    // in first-seen order, plus kAllScenes at the end
  std::vector<std::string> planners;  // in first-seen order
  std::vector<PlanningCell> cells;    // scene-major
  const PlanningCell* Find(const std::string& scene, const std::string& planner) const;
};

// Per scene and planner (and pooled over all scenes), from warmstart.flight/1 records. Holm's
// adjustment runs over the scene-level tests of one planner and one quantity (the 9 scenes of
// the paper: a family of 9 tests); the pooled "all" row is one test and is not adjusted.
PlanningTable BuildPlanningTable(const std::vector<nlohmann::json>& runs,
                                 const std::string& reference_planner,
                                 const std::string& metric = "reference");

std::string PlanningMarkdown(const PlanningTable& table);
// booktabs, the layout of the paper's Table planning_results, best value per metric in bold.
std::string PlanningLatex(const PlanningTable& table);
nlohmann::json PlanningJson(const PlanningTable& table);

}  // namespace warmstart::reports
