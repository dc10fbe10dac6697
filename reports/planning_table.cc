#include "reports/planning_table.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include "common/error.h"
#include "reports/number_format.h"
#include "reports/run_records.h"

namespace warmstart::reports {
namespace {

bool Succeeded(const nlohmann::json& r) { return r.value("success", false); }

std::string PairKey(const nlohmann::json& r) {
  return r.value("scene", "") + "|" + std::to_string(r.value("world_seed", 0ull)) + "|" +
         std::to_string(r.value("run_seed", 0ull));
}

std::map<std::string, int> SumStopReasons(const std::vector<const nlohmann::json*>& flights) {
  std::map<std::string, int> counts;
  for (const nlohmann::json* r : flights) {
    const auto it = r->find("stop_reasons");
    if (it == r->end() || !it->is_object()) continue;
    for (const auto& [reason, n] : it->items()) {
      if (n.is_number_integer()) counts[reason] += n.get<int>();
    }
  }
  return counts;
}

// A per-flight value summarised over the flights: `value` of a record, NaN when it has none.
MetricSummary SummariseValue(const std::vector<const nlohmann::json*>& flights,
                             const std::function<double(const nlohmann::json&)>& value) {
  std::vector<double> all, successful;
  ClusterLabels all_clusters, successful_clusters;
  for (const auto* r : flights) {
    const double v = value(*r);
    if (!std::isfinite(v)) continue;
    all.push_back(v);
    all_clusters.push_back(FlightCluster(*r));
    if (Succeeded(*r)) {
      successful.push_back(v);
      successful_clusters.push_back(all_clusters.back());
    }
  }
  MetricSummary s;
  s.mean_successful = Mean(successful);
  s.median_successful = Median(successful);
  s.bootstrap_successful = ClusterBootstrapMeanInterval(successful, successful_clusters);
  s.count_successful = static_cast<int>(successful.size());
  s.mean_all = Mean(all);
  s.median_all = Median(all);
  s.bootstrap_all = ClusterBootstrapMeanInterval(all, all_clusters);
  s.count_all = static_cast<int>(all.size());
  return s;
}

// The reference implementation's average_iter_num: L-BFGS iterations per solve (every retry
// attempt one solve), sum of iterations / sum of solves over the flight's replans.
double IterationsPerSolve(const nlohmann::json& r) {
  const double attempts = NumberOrNaN(r, "mean_attempts");
  return attempts > 0 ? NumberOrNaN(r, "mean_iterations") / attempts : NAN;
}

// The reference's flights by pair key.
std::map<std::string, const nlohmann::json*> ByPair(
    const std::vector<const nlohmann::json*>& runs) {
  std::map<std::string, const nlohmann::json*> out;
  for (const auto* r : runs) out[PairKey(*r)] = r;
  return out;
}

PairedComparison ComparePairs(const std::vector<double>& mine, const std::vector<double>& theirs,
                              const ClusterLabels& clusters, double upper_margin) {
  PairedComparison c;
  static_cast<PairedChange&>(c) = ComparePaired(mine, theirs, clusters, upper_margin);
  return c;
}

// `upper_margin`: the non-inferiority margin to test (NaN: none).
MetricComparison Compare(const std::vector<const nlohmann::json*>& flights,
                         const std::map<std::string, const nlohmann::json*>& reference,
                         const char* key, double upper_margin = NAN) {
  std::vector<double> mine_all, theirs_all, mine_done, theirs_done;
  ClusterLabels clusters_all, clusters_done;
  for (const auto* r : flights) {
    auto it = reference.find(PairKey(*r));
    if (it == reference.end()) continue;
    const double v = NumberOrNaN(*r, key), w = NumberOrNaN(*it->second, key);
    if (!std::isfinite(v) || !std::isfinite(w)) continue;
    mine_all.push_back(v);
    theirs_all.push_back(w);
    clusters_all.push_back(FlightCluster(*r));
    if (Succeeded(*r) && Succeeded(*it->second)) {
      mine_done.push_back(v);
      theirs_done.push_back(w);
      clusters_done.push_back(clusters_all.back());
    }
  }
  return {ComparePairs(mine_done, theirs_done, clusters_done, upper_margin),
          ComparePairs(mine_all, theirs_all, clusters_all, upper_margin)};
}

SuccessComparison CompareSuccess(const std::vector<const nlohmann::json*>& flights,
                                 const std::map<std::string, const nlohmann::json*>& reference) {
  SuccessComparison c;
  std::vector<double> differences;
  ClusterLabels clusters;
  for (const auto* r : flights) {
    auto it = reference.find(PairKey(*r));
    if (it == reference.end()) continue;
    ++c.pairs;
    const bool mine = Succeeded(*r), theirs = Succeeded(*it->second);
    c.both += mine && theirs;
    c.neither += !mine && !theirs;
    c.only_planner += mine && !theirs;
    c.only_reference += theirs && !mine;
    differences.push_back(static_cast<double>(mine) - static_cast<double>(theirs));
    clusters.push_back(FlightCluster(*r));
  }
  c.mcnemar_p = McNemarExactP(c.only_planner, c.only_reference);
  c.mcnemar_p_holm = std::numeric_limits<double>::quiet_NaN();
  if (c.pairs == 0) return c;
  c.clusters = CountClusters(clusters);
  c.difference = Mean(differences);
  c.design_effect = MeanDesignEffect(differences, clusters);
  // NaN (no variation, or one cluster) and values below 1 leave the counts as they are.
  const double shrink = std::isfinite(c.design_effect) ? std::max(1.0, c.design_effect) : 1.0;
  c.newcombe90 = NewcombePairedDifference(c.both / shrink, c.only_planner / shrink,
                                          c.only_reference / shrink, c.neither / shrink, 1.644854);
  // One cluster is one unit whatever its size: no equivalence can be shown from it.
  c.equivalent = c.clusters >= 2 && c.newcombe90.low > -kSuccessMarginPoints &&
                 c.newcombe90.high < kSuccessMarginPoints;
  return c;
}

// Holm over the scene-level cells of each planner, for each test: success (McNemar) and the
// primary and secondary permutation and Wilcoxon tests of every compared metric.
void AdjustAcrossScenes(PlanningTable* table) {
  for (const auto& planner : table->planners) {
    std::vector<PlanningCell*> family;
    for (auto& c : table->cells) {
      if (c.planner == planner && c.scene != kAllScenes && c.has_comparison) family.push_back(&c);
    }
    auto adjust = [&](const std::function<double*(PlanningCell&)>& raw,
                      const std::function<double*(PlanningCell&)>& adjusted) {
      std::vector<double> p;
      for (auto* c : family) p.push_back(*raw(*c));
      const std::vector<double> holm = HolmAdjust(p);
      for (size_t i = 0; i < family.size(); ++i) *adjusted(*family[i]) = holm[i];
    };
    adjust([](PlanningCell& c) { return &c.success_vs_reference.mcnemar_p; },
           [](PlanningCell& c) { return &c.success_vs_reference.mcnemar_p_holm; });
    for (auto which : {&MetricComparison::completed, &MetricComparison::all}) {
      for (auto metric :
           {&PlanningCell::iterations_vs_reference, &PlanningCell::replan_time_vs_reference,
            &PlanningCell::cost_vs_reference}) {
        adjust([&](PlanningCell& c) { return &(c.*metric.*which).permutation_p; },
               [&](PlanningCell& c) { return &(c.*metric.*which).permutation_p_holm; });
        adjust([&](PlanningCell& c) { return &(c.*metric.*which).wilcoxon_p; },
               [&](PlanningCell& c) { return &(c.*metric.*which).wilcoxon_p_holm; });
      }
    }
  }
}

}  // namespace

MetricSummary SummariseFlights(const std::vector<const nlohmann::json*>& flights, const char* key,
                               double scale) {
  return SummariseValue(flights,
                        [&](const nlohmann::json& r) { return scale * NumberOrNaN(r, key); });
}

std::string FlightCluster(const nlohmann::json& record) {
  return record.value("scene", "") + "|" + std::to_string(record.value("world_seed", 0ull));
}

const char* CostKeyOfMetric(const std::string& metric) {
  if (metric == "reference") return "trajectory_cost";
  if (metric == "paper-text") return "trajectory_cost_paper_text";
  throw InputError("--metric: expected \"reference\" or \"paper-text\", got \"" + metric + "\"");
}

std::string DescribeMetric(const std::string& metric) {
  CostKeyOfMetric(metric);
  return metric == "reference"
             ? "trajectory cost: metric \"reference\" (the reference code's analysis: the flown "
               "state every 0.1 s, path length + speed penalty + 100 x clearance penalty)"
             : "trajectory cost: metric \"paper-text\" (the paper's text: the flown state every "
               "0.5 s, path length + speed penalty + clearance penalty, equal weights)";
}

const PlanningCell* PlanningTable::Find(const std::string& scene,
                                        const std::string& planner) const {
  for (const auto& c : cells) {
    if (c.scene == scene && c.planner == planner) return &c;
  }
  return nullptr;
}

PlanningTable BuildPlanningTable(const std::vector<nlohmann::json>& runs,
                                 const std::string& reference_planner, const std::string& metric) {
  PlanningTable table;
  table.reference = reference_planner;
  table.metric = metric;
  const char* cost_key = CostKeyOfMetric(metric);
  std::map<std::pair<std::string, std::string>, std::vector<const nlohmann::json*>> groups;
  for (const auto& r : runs) {
    const std::string scene = r.value("scene", "?"), planner = r.value("planner", "?");
    AddOnce(&table.scenes, scene);
    AddOnce(&table.planners, planner);
    groups[{scene, planner}].push_back(&r);
    groups[{kAllScenes, planner}].push_back(&r);
  }
  table.scenes.push_back(kAllScenes);
  for (const auto& scene : table.scenes) {
    for (const auto& planner : table.planners) {
      const auto it = groups.find({scene, planner});
      if (it == groups.end()) continue;
      const auto& flights = it->second;
      PlanningCell cell;
      cell.scene = scene;
      cell.planner = planner;
      cell.flights = static_cast<int>(flights.size());
      for (const auto* r : flights) cell.successes += Succeeded(*r) ? 1 : 0;
      cell.success_rate = static_cast<double>(cell.successes) / cell.flights;
      cell.success_wilson = WilsonInterval(cell.successes, cell.flights);
      cell.cost = SummariseFlights(flights, cost_key);
      cell.replan_time_ms = SummariseFlights(flights, "mean_replan_time_ms");
      cell.iterations = SummariseFlights(flights, "mean_iterations");
      cell.iterations_per_solve = SummariseValue(flights, IterationsPerSolve);
      cell.total_iterations = SummariseFlights(flights, "mean_total_iterations");
      cell.evaluations = SummariseFlights(flights, "mean_evaluations");
      cell.attempts = SummariseFlights(flights, "mean_attempts");
      cell.opt_us_per_iteration = SummariseFlights(flights, "opt_time_per_iteration_ms", 1000.0);
      cell.opt_us_per_evaluation = SummariseFlights(flights, "opt_time_per_evaluation_ms", 1000.0);
      cell.stop_reasons = SumStopReasons(flights);
      const auto ref = groups.find({scene, reference_planner});
      if (planner != reference_planner && ref != groups.end()) {
        cell.has_comparison = true;
        const auto by_pair = ByPair(ref->second);
        cell.success_vs_reference = CompareSuccess(flights, by_pair);
        cell.iterations_vs_reference = Compare(flights, by_pair, "mean_iterations");
        cell.replan_time_vs_reference = Compare(flights, by_pair, "mean_replan_time_ms");
        cell.cost_vs_reference = Compare(flights, by_pair, cost_key, kCostUpperMargin);
      }
      table.cells.push_back(cell);
    }
  }
  AdjustAcrossScenes(&table);
  return table;
}

namespace {

nlohmann::json IntervalJson(const Interval& i) {
  return nlohmann::json::array({JsonNumber(i.low), JsonNumber(i.high)});
}

nlohmann::json MetricSummaryJson(const MetricSummary& m) {
  return nlohmann::json{{"mean_successful", JsonNumber(m.mean_successful)},
                        {"median_successful", JsonNumber(m.median_successful)},
                        {"bootstrap95_successful", IntervalJson(m.bootstrap_successful)},
                        {"count_successful", m.count_successful},
                        {"mean_all", JsonNumber(m.mean_all)},
                        {"median_all", JsonNumber(m.median_all)},
                        {"bootstrap95_all", IntervalJson(m.bootstrap_all)},
                        {"count_all", m.count_all}};
}

nlohmann::json PairedComparisonJson(const PairedComparison& c) {
  nlohmann::json j = PairedChangeJson(c);
  j["permutation_p_holm"] = JsonNumber(c.permutation_p_holm);
  j["wilcoxon_p_holm"] = JsonNumber(c.wilcoxon_p_holm);
  return j;
}

nlohmann::json MetricComparisonJson(const MetricComparison& c) {
  return nlohmann::json{{"completed", PairedComparisonJson(c.completed)},
                        {"all", PairedComparisonJson(c.all)}};
}

nlohmann::json SuccessComparisonJson(const SuccessComparison& s) {
  return {{"pairs", s.pairs},
          {"clusters", s.clusters},
          {"only_planner", s.only_planner},
          {"only_reference", s.only_reference},
          {"mcnemar_p", JsonNumber(s.mcnemar_p)},
          {"mcnemar_p_holm", JsonNumber(s.mcnemar_p_holm)},
          {"difference", JsonNumber(s.difference)},
          {"design_effect", JsonNumber(s.design_effect)},
          {"newcombe90", IntervalJson(s.newcombe90)},
          {"margin_points", kSuccessMarginPoints},
          {"equivalent", s.equivalent}};
}

}  // namespace

nlohmann::json PlanningJson(const PlanningTable& table) {
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : table.cells) {
    nlohmann::json entry = {{"scene", c.scene},
                            {"planner", c.planner},
                            {"flights", c.flights},
                            {"successes", c.successes},
                            {"success_rate", c.success_rate},
                            {"success_wilson95", {c.success_wilson.low, c.success_wilson.high}},
                            {"trajectory_cost", MetricSummaryJson(c.cost)},
                            {"replan_time_ms", MetricSummaryJson(c.replan_time_ms)},
                            {"iterations", MetricSummaryJson(c.iterations)},
                            {"iterations_per_solve", MetricSummaryJson(c.iterations_per_solve)},
                            {"total_iterations", MetricSummaryJson(c.total_iterations)},
                            {"evaluations", MetricSummaryJson(c.evaluations)},
                            {"attempts", MetricSummaryJson(c.attempts)},
                            {"opt_us_per_iteration", MetricSummaryJson(c.opt_us_per_iteration)},
                            {"opt_us_per_evaluation", MetricSummaryJson(c.opt_us_per_evaluation)},
                            {"stop_reasons", c.stop_reasons}};
    if (c.has_comparison) {
      entry["success_vs_reference"] = SuccessComparisonJson(c.success_vs_reference);
      entry["iterations_vs_reference"] = MetricComparisonJson(c.iterations_vs_reference);
      entry["replan_time_vs_reference"] = MetricComparisonJson(c.replan_time_vs_reference);
      entry["cost_vs_reference"] = MetricComparisonJson(c.cost_vs_reference);
    }
    cells.push_back(entry);
  }
  return {{"schema", "warmstart.report/1"},
          {"table", "planning"},
          {"reference", table.reference},
          {"metric", table.metric},
          {"metric_description", DescribeMetric(table.metric)},
          {"margins", {{"success_points", kSuccessMarginPoints}, {"cost_upper", kCostUpperMargin}}},
          {"scenes", table.scenes},
          {"planners", table.planners},
          {"cells", cells}};
}

}  // namespace warmstart::reports
