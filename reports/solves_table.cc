#include "reports/solves_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "common/error.h"
#include "common/summary_statistics.h"
#include "reports/number_format.h"
#include "reports/run_records.h"
#include "reports/statistics.h"

namespace warmstart::reports {
namespace {

constexpr char kAllScenes[] = "all";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double NumberAt(const nlohmann::json& object, const char* key) {
  auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : kNaN;
}

using Paired = PairedChange;

// Pairs `mine` with `theirs` by pair key over the values `get` returns finite for both; with
// `accepted_only`, only problems both solved acceptably.
template <typename Get>
Paired Compare(const std::vector<const SolvedProblem*>& mine,
               const std::vector<const SolvedProblem*>& theirs, Get get,
               bool accepted_only = false) {
  std::map<std::string, const SolvedProblem*> reference;
  for (const auto* p : theirs) {
    if (std::isfinite(get(*p))) reference[p->pair_key] = p;
  }
  std::vector<double> a, b;
  ClusterLabels clusters;
  for (const auto* p : mine) {
    const double v = get(*p);
    auto found = reference.find(p->pair_key);
    if (!std::isfinite(v) || found == reference.end()) continue;
    if (accepted_only && !(p->accepted && found->second->accepted)) continue;
    a.push_back(v);
    b.push_back(get(*found->second));
    clusters.push_back(p->source_flight);
  }
  return ComparePaired(a, b, clusters);
}

// The problems `planner` solved in `scene` (in every scene for "all").
std::vector<const SolvedProblem*> ProblemsOf(const std::vector<SolvedProblem>& problems,
                                             const std::string& scene, const std::string& planner) {
  std::vector<const SolvedProblem*> out;
  for (const auto& p : problems) {
    if (p.planner == planner && (scene == kAllScenes || p.scene == scene)) out.push_back(&p);
  }
  return out;
}

// The counts, means, medians and bootstrap intervals of the problems `mine`.
void SummariseProblems(const std::vector<const SolvedProblem*>& mine, SolvesCell* cell) {
  SolvesCell& c = *cell;
  std::vector<double> iterations, total, cpu, init, cost, total_iterations, evaluations, attempts,
      opt, gradient_norm, first_search, faults, switches;
  ClusterLabels clusters, cost_clusters;
  for (const auto* p : mine) {
    ++c.problems;
    clusters.push_back(p->source_flight);
    if (std::isfinite(p->minor_faults)) faults.push_back(p->minor_faults);
    if (std::isfinite(p->involuntary_switches)) switches.push_back(p->involuntary_switches);
    if (std::isfinite(p->initial_gradient_norm)) gradient_norm.push_back(p->initial_gradient_norm);
    if (std::isfinite(p->first_line_search_evaluations)) {
      first_search.push_back(p->first_line_search_evaluations);
    }
    c.accepted += p->accepted ? 1 : 0;
    if (!p->stop_reason.empty()) ++c.stop_reasons[p->stop_reason];
    iterations.push_back(p->iterations);
    total_iterations.push_back(p->total_iterations);
    evaluations.push_back(p->evaluations);
    attempts.push_back(p->attempts);
    opt.push_back(p->opt_ms);
    total.push_back(p->total_ms);
    cpu.push_back(p->total_cpu_ms);
    init.push_back(p->init_ms);
    if (std::isfinite(p->cost)) {
      cost.push_back(p->cost);
      cost_clusters.push_back(p->source_flight);
    }
  }
  c.source_flights = CountClusters(clusters);
  c.initial_gradient_norm_median = Median(gradient_norm);
  c.first_line_search_evaluations_mean = Mean(first_search);
  c.minor_faults_mean = Mean(faults);
  c.involuntary_switches_mean = Mean(switches);
  c.iterations_mean = Mean(iterations);
  c.iterations_median = Median(iterations);
  c.total_ms_mean = Mean(total);
  c.total_cpu_ms_mean = Mean(cpu);
  c.init_ms_mean = Mean(init);
  c.cost_mean = Mean(cost);
  c.total_iterations_mean = Mean(total_iterations);
  c.evaluations_mean = Mean(evaluations);
  c.attempts_mean = Mean(attempts);
  c.opt_ms_mean = Mean(opt);
  c.total_ms_median = Median(total);
  c.cost_median = Median(cost);
  c.iterations_ci = ClusterBootstrapMeanInterval(iterations, clusters);
  c.evaluations_ci = ClusterBootstrapMeanInterval(evaluations, clusters);
  c.total_ms_ci = ClusterBootstrapMeanInterval(total, clusters);
  c.init_ms_ci = ClusterBootstrapMeanInterval(init, clusters);
  c.opt_ms_ci = ClusterBootstrapMeanInterval(opt, clusters);
  c.cost_ci = ClusterBootstrapMeanInterval(cost, cost_clusters);
  // Pooled ratios: optimizer time over all problems / all iterations (evaluations).
  if (c.total_iterations_mean > 0)
    c.opt_us_per_iteration = 1000 * c.opt_ms_mean / c.total_iterations_mean;
  if (c.evaluations_mean > 0) c.opt_us_per_evaluation = 1000 * c.opt_ms_mean / c.evaluations_mean;
}

// The paired changes of `mine` against the reference and the cost reference (skipped for the
// references themselves and where they solved nothing).
void CompareWithReferences(const std::vector<const SolvedProblem*>& mine,
                           const std::vector<const SolvedProblem*>& reference,
                           const std::vector<const SolvedProblem*>& cost_reference,
                           SolvesCell* cell) {
  SolvesCell& c = *cell;
  if (!c.is_reference && !reference.empty()) {
    auto iterations_of = [](const SolvedProblem& p) { return p.iterations; };
    auto total_of = [](const SolvedProblem& p) { return p.total_ms; };
    auto opt_of = [](const SolvedProblem& p) { return p.opt_ms; };
    c.iterations_vs_reference = Compare(mine, reference, iterations_of, true);
    c.time_vs_reference = Compare(mine, reference, total_of, true);
    c.opt_time_vs_reference = Compare(mine, reference, opt_of, true);
    c.iterations_vs_reference_all = Compare(mine, reference, iterations_of);
    c.time_vs_reference_all = Compare(mine, reference, total_of);
    c.opt_time_vs_reference_all = Compare(mine, reference, opt_of);
    std::map<std::string, const SolvedProblem*> by_key;
    for (const auto* p : reference) by_key[p->pair_key] = p;
    std::vector<double> budgets;
    ClusterLabels clusters;
    for (const auto* p : mine) {
      const auto found = by_key.find(p->pair_key);
      if (found == by_key.end()) continue;
      const double budget = found->second->total_ms - p->opt_ms;
      if (!std::isfinite(budget)) continue;
      budgets.push_back(budget);
      clusters.push_back(p->source_flight);
    }
    c.break_even_ms = Mean(budgets);
    c.break_even_ci = ClusterBootstrapMeanInterval(budgets, clusters);
  }
  if (!c.is_cost_reference && !cost_reference.empty()) {
    c.cost_vs_cost_reference =
        Compare(mine, cost_reference, [](const SolvedProblem& p) { return p.cost; });
  }
}

std::vector<SolvesCell> BuildCells(const std::vector<SolvedProblem>& problems,
                                   const SolvesOptions& options) {
  std::vector<std::string> scenes, planners;
  for (const auto& p : problems) {
    AddOnce(&scenes, p.scene);
    AddOnce(&planners, p.planner);
  }
  if (scenes.size() > 1) scenes.push_back(kAllScenes);
  std::vector<SolvesCell> cells;
  for (const auto& scene : scenes) {
    const auto reference = ProblemsOf(problems, scene, options.reference);
    const auto cost_reference = ProblemsOf(problems, scene, options.cost_reference);
    for (const auto& planner : planners) {
      const auto mine = ProblemsOf(problems, scene, planner);
      if (mine.empty()) continue;
      SolvesCell c;
      c.scene = scene;
      c.planner = planner;
      SummariseProblems(mine, &c);
      c.is_reference = planner == options.reference;
      c.is_cost_reference = planner == options.cost_reference;
      CompareWithReferences(mine, reference, cost_reference, &c);
      cells.push_back(c);
    }
  }
  return cells;
}

nlohmann::json IntervalJson(const Interval& i) {
  return nlohmann::json::array({JsonNumber(i.low), JsonNumber(i.high)});
}

nlohmann::json PairedJson(const Paired& p) { return PairedChangeJson(p); }

// "-23.6% [-27.0%, -20.1%] (p=0.004; Wilcoxon p<0.001; 40 clusters, deff 2.10)"
std::string ChangeText(const Paired& p) {
  if (p.pairs == 0) return "-";
  return Percent(p.relative_change) + " [" + Percent(p.bootstrap.low) + ", " +
         Percent(p.bootstrap.high) + "] (" + PEquals(p.permutation_p) + "; Wilcoxon " +
         PEquals(p.wilcoxon_p) + "; " + ClustersText(p.clusters, p.design_effect) + ")";
}

// Problem `p` of solves record `r` (source flight `run`: scene, world seed, run seed).
SolvedProblem ProblemOf(const nlohmann::json& r, const nlohmann::json& p, const std::string& run) {
  const std::string scene = r.value("scene", "");
  const std::string config_hash = r.value("config_hash", "");
  SolvedProblem s;
  s.scene = scene;
  s.planner = r.value("planner", "");
  s.initializer = r.value("initializer", "");
  s.source_flight = run;
  s.pair_key = (config_hash.empty() ? "" : config_hash + "|") + run + "|" +
               std::to_string(p.value("index", 0));
  s.label = scene + " seed " + std::to_string(r.value("world_seed", 0ull)) + ", replan " +
            std::to_string(p.value("index", 0)) + " at t = " + Fixed(NumberAt(p, "sim_time_s"), 1) +
            " s";
  s.fingerprint = p.value("fingerprint", "");
  s.accepted = p.value("accepted", false);
  s.iterations = NumberAt(p, "iterations");
  s.total_ms = NumberAt(p, "total_ms");
  s.total_cpu_ms = NumberAt(p, "total_cpu_ms");
  s.init_ms = NumberAt(p, "init_ms");
  s.opt_ms = NumberAt(p, "opt_ms");
  s.total_iterations = NumberAt(p, "total_iterations");
  s.evaluations = NumberAt(p, "evaluations");
  s.attempts = NumberAt(p, "attempts");
  s.cost = p.contains("cost") ? NumberAt(p["cost"], "total") : kNaN;
  s.lateral_offset_m = NumberAt(p, "lateral_offset_m");
  s.guess_lateral_offset_m = NumberAt(p, "guess_lateral_offset_m");
  s.initial_gradient_norm = NumberAt(p, "initial_gradient_norm");
  s.first_line_search_evaluations = NumberAt(p, "first_line_search_evaluations");
  if (p.contains("stop_reason") && p["stop_reason"].is_string()) {
    s.stop_reason = p["stop_reason"].get<std::string>();
  }
  if (p.contains("path")) s.path = p["path"].get<std::vector<std::vector<double>>>();
  if (p.contains("repeats")) {
    s.repeats = p.value("repeats", 1);
    s.total_min_ms = NumberAt(p, "total_min_ms");
    s.total_max_ms = NumberAt(p, "total_max_ms");
    s.minor_faults = NumberAt(p, "minor_faults");
    s.involuntary_switches = NumberAt(p, "involuntary_switches");
  }
  return s;
}

}  // namespace

std::vector<SolvedProblem> FlattenSolves(const std::vector<nlohmann::json>& runs) {
  std::vector<SolvedProblem> out;
  std::map<std::string, std::string> fingerprints;
  for (const auto& r : runs) {
    if (r.value("schema", "") != "warmstart.solves/1") {
      throw InputError("solves tables: expected warmstart.solves/1 records (a sweep with "
                       "experiment \"solves\"), got \"" + r.value("schema", "") + "\"");
    }
    const std::string run = r.value("scene", "") + "|" +
                            std::to_string(r.value("world_seed", 0ull)) + "|" +
                            std::to_string(r.value("run_seed", 0ull));
    if (!r.contains("problems") || !r["problems"].is_array()) continue;  // an errored run
    for (const auto& p : r["problems"]) {
      SolvedProblem s = ProblemOf(r, p, run);
      auto [it, inserted] = fingerprints.emplace(s.pair_key, s.fingerprint);
      if (!inserted && it->second != s.fingerprint) {
        throw InputError("solves tables: problem " + s.pair_key + " differs between planners "
                         "(fingerprint " + it->second + " vs " + s.fingerprint +
                         "): the source flights were not the same");
      }
      out.push_back(std::move(s));
    }
  }
  if (out.empty()) throw InputError("solves tables: no solved problems in the records");
  return out;
}

std::vector<TimingSpread> TimingSpreads(const std::vector<SolvedProblem>& problems) {
  std::map<std::string, std::vector<double>> spreads;  // planner -> per-problem relative spread
  std::map<std::string, int> repeats;
  for (const auto& p : problems) {
    if (p.repeats <= 1 || !(p.total_ms > 0)) continue;
    spreads[p.planner].push_back((p.total_max_ms - p.total_min_ms) / p.total_ms);
    repeats[p.planner] = p.repeats;
  }
  std::vector<TimingSpread> out;
  for (auto& [planner, values] : spreads) {
    std::sort(values.begin(), values.end());
    TimingSpread t;
    t.planner = planner;
    t.problems = static_cast<int>(values.size());
    t.repeats = repeats[planner];
    t.median_relative_spread = MedianOr(values, kNaN);
    t.p90_relative_spread = values[std::min(values.size() - 1, values.size() * 9 / 10)];
    out.push_back(t);
  }
  return out;
}

SolvesTable BuildSolvesTable(const std::vector<SolvedProblem>& problems,
                             const SolvesOptions& options) {
  SolvesTable table;
  table.options = options;
  table.cells = BuildCells(problems, options);
  table.timing_spreads = TimingSpreads(problems);
  return table;
}

namespace {

// The timing-spread section of the solves Markdown; empty without timed repeats.
std::string TimingSpreadMarkdown(const std::vector<TimingSpread>& spreads) {
  if (spreads.empty()) return "";
  std::ostringstream s;
  s << "\n| Planner | Problems | Timed repeats | Run-to-run spread of total time, median | "
       "90th percentile |\n|---|---:|---:|---:|---:|\n";
  for (const auto& t : spreads) {
    s << "| " << t.planner << " | " << t.problems << " | " << t.repeats << " | "
      << Fixed(100 * t.median_relative_spread, 1) << "% | " << Fixed(100 * t.p90_relative_spread, 1)
      << "% |\n";
  }
  s << "\nSpread: per problem, (slowest - fastest) / median of the timed repeats' total wall "
       "time (solves.timing); a change in mean total time well inside it is not resolvable.\n";
  return s.str();
}

}  // namespace

std::string SolvesMarkdown(const SolvesTable& table) {
  const std::vector<SolvesCell>& cells = table.cells;
  const std::string& ref = table.options.reference;
  std::ostringstream s;
  auto ci = [](double mean, const Interval& i, int digits) {
    return Fixed(mean, digits) + " [" + Fixed(i.low, digits) + ", " + Fixed(i.high, digits) + "]";
  };
  s << "| Scene | Planner | Problems (source flights) | Accepted | Iterations [95% CI] (median) | Evaluations | "
       "Solves | Total time (ms) [95% CI] (median) | Initializer (ms) | Optimizer (ms) | "
       "us / iteration | us / evaluation | Cost [95% CI] (median) | vs "
    << table.options.cost_reference << " |\n";
  s << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& c : cells) {
    s << "| " << c.scene << " | " << c.planner << " | " << c.problems << " ("
      << c.source_flights << ") | "
      << Fixed(static_cast<double>(c.accepted) / std::max(1, c.problems), 3) << " | "
      << ci(c.iterations_mean, c.iterations_ci, 2) << " (" << Fixed(c.iterations_median, 1)
      << ") | " << ci(c.evaluations_mean, c.evaluations_ci, 2) << " | " << Fixed(c.attempts_mean, 2)
      << " | " << ci(c.total_ms_mean, c.total_ms_ci, 3) << " (" << Fixed(c.total_ms_median, 3)
      << ") | " << ci(c.init_ms_mean, c.init_ms_ci, 3) << " | " << ci(c.opt_ms_mean, c.opt_ms_ci, 3)
      << " | " << Fixed(c.opt_us_per_iteration, 2) << " | " << Fixed(c.opt_us_per_evaluation, 2)
      << " | " << ci(c.cost_mean, c.cost_ci, 2) << " (" << Fixed(c.cost_median, 2) << ") | "
      << (c.is_cost_reference ? "ref" : Percent(c.cost_vs_cost_reference.relative_change))
      << " |\n";
  }
  s << "\n| Scene | Planner | Iterations vs " << ref << " | Total time vs " << ref
    << " | Optimizer time vs " << ref << " | Pairs |\n|---|---|---:|---:|---:|---:|\n";
  for (const auto& c : cells) {
    if (c.is_reference) continue;
    s << "| " << c.scene << " | " << c.planner << " (both accepted, primary) | "
      << ChangeText(c.iterations_vs_reference) << " | " << ChangeText(c.time_vs_reference) << " | "
      << ChangeText(c.opt_time_vs_reference) << " | " << c.iterations_vs_reference.pairs << " |\n";
    s << "| " << c.scene << " | " << c.planner << " (all problems, secondary) | "
      << ChangeText(c.iterations_vs_reference_all) << " | " << ChangeText(c.time_vs_reference_all)
      << " | " << ChangeText(c.opt_time_vs_reference_all) << " | "
      << c.iterations_vs_reference_all.pairs << " |\n";
  }
  s << "\n| Scene | Planner | Stop reasons of the kept solves |\n|---|---|---|\n";
  for (const auto& c : cells) {
    s << "| " << c.scene << " | " << c.planner << " | "
      << CountsWithShares(c.stop_reasons, std::max(1, c.problems)) << " |\n";
  }
  s << "\nTimes are wall-clock per replanning problem (total = initializer + optimizer, every "
       "retry attempt included); us / iteration and us / evaluation are the optimizer time over "
       "all problems divided by all L-BFGS iterations (every start and attempt) and all cost "
       "evaluations. Iterations are the chosen start's, summed over retry attempts. Costs are "
       "the optimizer's final cost (for a planner that does not optimize, its guess's cost). "
       "Changes are paired over the same problems: mean(planner) / mean(reference) - 1, with "
       "the problems of one source flight as one cluster (resampled and permuted together): "
       "cluster bootstrap 95% interval, sign-flip permutation p of the clusters, Wilcoxon "
       "signed-rank p over the problems (a robustness check that ignores the clusters), the "
       "number of clusters and the design effect (deff); the primary rows pair the problems "
       "both planners solved acceptably, the secondary rows all problems. Intervals of the "
       "means also resample source flights.\n";
  s << TimingSpreadMarkdown(table.timing_spreads);
  return s.str();
}

namespace {

nlohmann::json CellJson(const SolvesCell& c) {
  return {{"scene", c.scene},
          {"planner", c.planner},
          {"problems", c.problems},
          {"source_flights", c.source_flights},
          {"accepted", c.accepted},
          {"initial_gradient_norm_median", JsonNumber(c.initial_gradient_norm_median)},
          {"first_line_search_evaluations_mean",
           JsonNumber(c.first_line_search_evaluations_mean)},
          {"minor_faults_mean", JsonNumber(c.minor_faults_mean)},
          {"involuntary_switches_mean", JsonNumber(c.involuntary_switches_mean)},
          {"stop_reasons", c.stop_reasons},
          {"iterations_mean", JsonNumber(c.iterations_mean)},
          {"iterations_median", JsonNumber(c.iterations_median)},
          {"total_ms_mean", JsonNumber(c.total_ms_mean)},
          {"total_cpu_ms_mean", JsonNumber(c.total_cpu_ms_mean)},
          {"init_ms_mean", JsonNumber(c.init_ms_mean)},
          {"cost_mean", JsonNumber(c.cost_mean)},
          {"cost_median", JsonNumber(c.cost_median)},
          {"total_ms_median", JsonNumber(c.total_ms_median)},
          {"iterations_bootstrap95", IntervalJson(c.iterations_ci)},
          {"evaluations_bootstrap95", IntervalJson(c.evaluations_ci)},
          {"total_ms_bootstrap95", IntervalJson(c.total_ms_ci)},
          {"init_ms_bootstrap95", IntervalJson(c.init_ms_ci)},
          {"opt_ms_bootstrap95", IntervalJson(c.opt_ms_ci)},
          {"cost_bootstrap95", IntervalJson(c.cost_ci)},
          {"total_iterations_mean", JsonNumber(c.total_iterations_mean)},
          {"evaluations_mean", JsonNumber(c.evaluations_mean)},
          {"attempts_mean", JsonNumber(c.attempts_mean)},
          {"opt_ms_mean", JsonNumber(c.opt_ms_mean)},
          {"opt_us_per_iteration", JsonNumber(c.opt_us_per_iteration)},
          {"opt_us_per_evaluation", JsonNumber(c.opt_us_per_evaluation)},
          {"iterations_vs_reference", PairedJson(c.iterations_vs_reference)},
          {"time_vs_reference", PairedJson(c.time_vs_reference)},
          {"opt_time_vs_reference", PairedJson(c.opt_time_vs_reference)},
          {"iterations_vs_reference_all", PairedJson(c.iterations_vs_reference_all)},
          {"time_vs_reference_all", PairedJson(c.time_vs_reference_all)},
          {"opt_time_vs_reference_all", PairedJson(c.opt_time_vs_reference_all)},
          {"cost_vs_cost_reference", PairedJson(c.cost_vs_cost_reference)},
          {"break_even_ms", JsonNumber(c.break_even_ms)},
          {"break_even_bootstrap95", IntervalJson(c.break_even_ci)}};
}

}  // namespace

nlohmann::json SolvesJson(const SolvesTable& table) {
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : table.cells) cells.push_back(CellJson(c));
  nlohmann::json out = {{"reference", table.options.reference},
                        {"cost_reference", table.options.cost_reference},
                        {"cells", cells}};
  if (!table.timing_spreads.empty()) {
    nlohmann::json timing = nlohmann::json::array();
    for (const auto& t : table.timing_spreads) {
      timing.push_back({{"planner", t.planner},
                        {"problems", t.problems},
                        {"repeats", t.repeats},
                        {"median_relative_spread", JsonNumber(t.median_relative_spread)},
                        {"p90_relative_spread", JsonNumber(t.p90_relative_spread)}});
    }
    out["timing_spread"] = timing;
  }
  return out;
}

}  // namespace warmstart::reports
