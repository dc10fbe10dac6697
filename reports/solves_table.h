#pragma once

// The solves table of "solves" sweeps (warmstart.solves/1 records: the replanning problems of
// recorded flights, each solved by every planner; see benchmarks/sweep/solves_runner.h): the
// records flattened into problems, and per scene and planner their means and paired changes.
// The multimodality study of the same problems is reports/cases_table.h.

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reports/statistics.h"

namespace warmstart::reports {

// One problem as solved by one planner, flattened out of the records.
struct SolvedProblem {
  std::string scene, planner, initializer, pair_key, fingerprint;
  // The source flight the problem came from (scene, world seed, run seed): its problems were
  // drawn together, so they are one cluster. pair_key adds the record's config hash (independent
  // runs of one study, as separate sweeps, pool without pairing across runs) and the index.
  std::string source_flight;
  std::string label;  // "poles seed 3, replan 7 at t = 7.0 s"
  bool accepted = false;
  double iterations = 0, total_ms = 0, total_cpu_ms = 0, init_ms = 0, cost = 0;  // cost: NaN if none
  double total_iterations = 0, evaluations = 0, attempts = 0, opt_ms = 0;
  double lateral_offset_m = 0, guess_lateral_offset_m = 0;
  // The kept solve's gradient norm at its initial guess and its first line search's trial
  // points (cost evaluations); NaN when it did not optimize (or older records).
  double initial_gradient_norm = 0, first_line_search_evaluations = 0;
  std::string stop_reason;  // optimizer::StopReason of the kept solve; "" when none (or older)
  std::vector<std::vector<double>> path;  // the result sampled at evenly spaced times
  // Under the timing protocol (solves.timing): timed repeats, and the least and greatest total
  // wall time among them (total_ms is then their median). 1 and NaN without it.
  int repeats = 1;
  // Under the timing protocol: the thread's minor page faults and involuntary context switches
  // per timed solve (getrusage); NaN without it.
  double minor_faults = std::numeric_limits<double>::quiet_NaN();
  double involuntary_switches = std::numeric_limits<double>::quiet_NaN();
  double total_min_ms = std::numeric_limits<double>::quiet_NaN();
  double total_max_ms = std::numeric_limits<double>::quiet_NaN();
};

// The run-to-run spread of one planner's timed repeats: per problem (max - min) / median of the
// total wall time, summarised over the problems by its median and 90th percentile. A difference
// in mean total time well below that spread cannot be read from the data. Planners without
// repeats are absent.
struct TimingSpread {
  std::string planner;
  int problems = 0, repeats = 0;
  double median_relative_spread = 0, p90_relative_spread = 0;
};
std::vector<TimingSpread> TimingSpreads(const std::vector<SolvedProblem>& problems);

// Every problem of every record. A problem solved by two planners under the same pair key
// (config hash, scene, seeds, index) must have the same fingerprint: else an InputError (not
// the same problem: the source flights differed).
std::vector<SolvedProblem> FlattenSolves(const std::vector<nlohmann::json>& runs);

// Per scene (and "all") and planner: problems, accepted share, mean and median iterations,
// cost evaluations, retry attempts, mean total time (wall and CPU, initializer included),
// initializer and optimizer time, optimizer time per iteration and per evaluation, mean final
// cost, the cost gap to `cost_reference` over the problems both solved (mean of ours / mean of
// theirs - 1), and the paired change of iterations, total time and optimizer time against
// `reference`: primary over the problems both planners solved acceptably, secondary over all,
// each clustered by source flight (ComparePaired: cluster bootstrap 95% interval, sign-flip
// permutation p, Wilcoxon p as a robustness check, clusters, design effect). Empty reference
// names skip those columns. The JSON also carries, per cell, the median gradient norm at the
// guess and the mean trial points of the first line search, the source flights (clusters),
// the timing protocol's fault and switch counts, and the break-even initializer budget.
struct SolvesOptions {
  std::string reference;       // e.g. the uniform planner's label
  std::string cost_reference;  // e.g. the multistart expert's label
};

// One scene (or "all") and planner of the solves table.
struct SolvesCell {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string scene, planner;
  int problems = 0, accepted = 0;
  double iterations_mean = kNaN, iterations_median = kNaN;
  double total_ms_mean = kNaN, total_cpu_ms_mean = kNaN, init_ms_mean = kNaN, cost_mean = kNaN;
  double total_iterations_mean = kNaN, evaluations_mean = kNaN, attempts_mean = kNaN;
  double opt_ms_mean = kNaN, opt_us_per_iteration = kNaN, opt_us_per_evaluation = kNaN;
  double total_ms_median = kNaN, cost_median = kNaN;
  double initial_gradient_norm_median = kNaN, first_line_search_evaluations_mean = kNaN;
  double minor_faults_mean = kNaN, involuntary_switches_mean = kNaN;  // timing protocol only
  int source_flights = 0;
  // Cluster (source flight) bootstrap 95% intervals of the means.
  Interval iterations_ci{kNaN, kNaN}, evaluations_ci{kNaN, kNaN}, total_ms_ci{kNaN, kNaN},
      init_ms_ci{kNaN, kNaN}, opt_ms_ci{kNaN, kNaN}, cost_ci{kNaN, kNaN};
  // Primary (problems both solved acceptably) and secondary (all problems) paired changes.
  PairedChange iterations_vs_reference, time_vs_reference, opt_time_vs_reference;
  PairedChange iterations_vs_reference_all, time_vs_reference_all, opt_time_vs_reference_all;
  PairedChange cost_vs_cost_reference;
  // The break-even initializer budget against the reference: per problem both have (accepted
  // or not), the reference's total time minus this planner's optimizer time (ms), its mean
  // with a cluster (source flight) bootstrap 95% interval: an initializer faster than that
  // would break even.
  double break_even_ms = kNaN;
  Interval break_even_ci{kNaN, kNaN};
  std::map<std::string, int> stop_reasons;  // problems per stop reason of the kept solve
  bool is_reference = false, is_cost_reference = false;
};

struct SolvesTable {
  SolvesOptions options;
  std::vector<SolvesCell> cells;  // scene-major; scenes and planners in first-seen order
  std::vector<TimingSpread> timing_spreads;  // empty without timed repeats
};

SolvesTable BuildSolvesTable(const std::vector<SolvedProblem>& problems,
                             const SolvesOptions& options);
std::string SolvesMarkdown(const SolvesTable& table);
nlohmann::json SolvesJson(const SolvesTable& table);

}  // namespace warmstart::reports
