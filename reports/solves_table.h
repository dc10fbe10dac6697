#pragma once

// Tables of "solves" sweeps (warmstart.solves/1 records: the replanning problems of recorded
// flights, each solved by every planner; see benchmarks/sweep/solves_runner.h).

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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
std::string SolvesMarkdown(const std::vector<SolvedProblem>& problems, const SolvesOptions& options);
nlohmann::json SolvesJson(const std::vector<SolvedProblem>& problems, const SolvesOptions& options);

// The multimodality study (the paper's Table cost_of_cases): among the problems every `starts`
// planner returned a trajectory for (accepted or not: a start may end in a colliding optimum), those whose results lie in different local optima (two paths more than
// distinct_m apart at some sample), ranked by the spread of their costs ((max - min) / min);
// the first `cases` with the cost and time of each start, and for each other planner its cost,
// time and the start whose optimum it lands in (nearest path, mean distance; "none" when that
// is more than distinct_m). Ends with counts over all problems: how often each start is the
// cheapest, and how often each other planner reaches (within 1%) the cheapest of the starts.
struct CasesOptions {
  std::vector<std::string> starts;  // planner labels, e.g. straight, left, right
  int cases = 3;
  double distinct_m = 0.3;
};
std::string CasesMarkdown(const std::vector<SolvedProblem>& problems, const CasesOptions& options);
nlohmann::json CasesJson(const std::vector<SolvedProblem>& problems, const CasesOptions& options);

}  // namespace warmstart::reports
