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

constexpr char kAllScenes[] = "all";

bool Succeeded(const nlohmann::json& r) { return r.value("success", false); }

std::string PairKey(const nlohmann::json& r) {
  return r.value("scene", "") + "|" + std::to_string(r.value("world_seed", 0ull)) + "|" +
         std::to_string(r.value("run_seed", 0ull));
}

// The flights' cluster labels.
ClusterLabels ClustersOf(const std::vector<const nlohmann::json*>& flights) {
  ClusterLabels out;
  for (const auto* r : flights) out.push_back(FlightCluster(*r));
  return out;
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

MetricSummary Summarise(const std::vector<const nlohmann::json*>& flights, const char* key,
                        double scale = 1.0) {
  return SummariseValue(flights,
                        [&](const nlohmann::json& r) { return scale * NumberOrNaN(r, key); });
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

// One row of the paper's table: label, value per planner, whether larger is better.
struct MetricRow {
  std::string label;
  std::function<double(const PlanningCell&)> value;
  int digits;
  bool larger_is_better;
  bool zero_competes = true;  // false: a 0 is not "best" (a planner that never optimizes)
};

std::vector<MetricRow> PaperRows() {
  return {
      {"Success Rate", [](const PlanningCell& c) { return c.success_rate; }, 2, true},
      {"Avg. Trajectory Cost", [](const PlanningCell& c) { return c.cost.mean_successful; }, 1,
       false},
      {"Avg. Replanning Time (ms)",
       [](const PlanningCell& c) { return c.replan_time_ms.mean_successful; }, 3, false},
      {"Avg. Opt. Iterations", [](const PlanningCell& c) { return c.iterations.mean_successful; },
       2, false, false},
  };
}

// Index of the best finite value (ties: all of them), for bolding.
std::vector<bool> Best(const std::vector<double>& values, const MetricRow& row) {
  const bool larger_is_better = row.larger_is_better;
  const int digits = row.digits;
  auto competes = [&](double v) { return std::isfinite(v) && (row.zero_competes || v != 0); };
  std::vector<bool> best(values.size(), false);
  double target = larger_is_better ? -INFINITY : INFINITY;
  for (double v : values) {
    if (!competes(v)) continue;
    target = larger_is_better ? std::max(target, v) : std::min(target, v);
  }
  for (size_t i = 0; i < values.size(); ++i) {
    best[i] = competes(values[i]) && Fixed(values[i], digits) == Fixed(target, digits);
  }
  return best;
}

std::string LatexEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '%' || c == '&' || c == '#') out += '\\';
    out += c;
  }
  return out;
}

// "mean [low, high] (med m)" over successful flights.
std::string MeanCiMedian(const MetricSummary& m, int digits) {
  if (m.count_successful == 0) return "-";
  return Fixed(m.mean_successful, digits) + " [" + Fixed(m.bootstrap_successful.low, digits) +
         ", " + Fixed(m.bootstrap_successful.high, digits) + "] (med " +
         Fixed(m.median_successful, digits) + ")";
}

std::string ChangeText(const PairedComparison& c, bool scene_level) {
  if (c.pairs == 0) return "- (n=0)";
  std::string text = Percent(c.relative_change) + " [" + Percent(c.bootstrap.low) + ", " +
                     Percent(c.bootstrap.high) + "] " + PEquals(c.permutation_p);
  if (scene_level) text += ", " + PEquals(c.permutation_p_holm, "Holm p");
  text += "; Wilcoxon " + PEquals(c.wilcoxon_p);
  return text + " (n=" + std::to_string(c.pairs) + ", " + ClustersText(c.clusters, c.design_effect) +
         ")";
}

void WriteMarkdownHeader(const PlanningTable& table, std::ostream& out) {
  out << "| Scene | Metric |";
  for (const auto& p : table.planners) out << " " << p << " |";
  out << "\n|---|---|";
  for (size_t i = 0; i < table.planners.size(); ++i) out << "---:|";
  out << "\n";
}

// One row with `text` of each planner's cell in `scene`: blank where it has no cell or the text
// is empty.
void WriteMarkdownRow(const PlanningTable& table, const std::string& scene,
                      const std::string& label,
                      const std::function<std::string(const PlanningCell&)>& text,
                      std::ostream& out) {
  out << "| " << scene << " | " << label << " |";
  for (const auto& p : table.planners) {
    const PlanningCell* c = table.Find(scene, p);
    const std::string cell = c ? text(*c) : std::string();
    out << (cell.empty() ? "" : " " + cell) << " |";
  }
  out << "\n";
}

// The paper's rows, the best value of each in bold.
void WritePaperRows(const PlanningTable& table, const std::string& scene, std::ostream& out) {
  for (const auto& paper_row : PaperRows()) {
    std::vector<double> values;
    for (const auto& p : table.planners) {
      const PlanningCell* c = table.Find(scene, p);
      values.push_back(c ? paper_row.value(*c) : NAN);
    }
    const auto best = Best(values, paper_row);
    out << "| " << scene << " | " << paper_row.label << " |";
    for (size_t i = 0; i < values.size(); ++i) {
      const std::string text = Fixed(values[i], paper_row.digits);
      out << " " << (best[i] ? "**" + text + "**" : text) << " |";
    }
    out << "\n";
  }
}

void WriteSuccessRows(const PlanningTable& table, const std::string& scene, bool scene_level,
                      std::ostream& out) {
  WriteMarkdownRow(
      table, scene, "Success [Wilson 95%]",
      [](const PlanningCell& c) {
        return std::to_string(c.successes) + "/" + std::to_string(c.flights) + " [" +
               Fixed(c.success_wilson.low, 2) + ", " + Fixed(c.success_wilson.high, 2) + "]";
      },
      out);
  WriteMarkdownRow(
      table, scene, "Success vs " + table.reference + " (McNemar exact)",
      [&](const PlanningCell& c) {
        if (!c.has_comparison) return std::string();
        const auto& s = c.success_vs_reference;
        std::string text = "+" + std::to_string(s.only_planner) + "/-" +
                           std::to_string(s.only_reference) + " " + PEquals(s.mcnemar_p);
        if (scene_level) text += ", " + PEquals(s.mcnemar_p_holm, "Holm p");
        return text;
      },
      out);
  WriteMarkdownRow(
      table, scene,
      "Success difference vs " + table.reference + " [Newcombe 90%], within +-" +
          Fixed(100 * kSuccessMarginPoints, 0) + " points?",
      [&](const PlanningCell& c) {
        if (!c.has_comparison || c.success_vs_reference.pairs == 0) return std::string();
        const auto& s = c.success_vs_reference;
        return Fixed(100 * s.difference, 1) + " [" + Fixed(100 * s.newcombe90.low, 1) + ", " +
               Fixed(100 * s.newcombe90.high, 1) + "] " + (s.equivalent ? "yes" : "not shown") +
               " (" + ClustersText(s.clusters, s.design_effect) + ")";
      },
      out);
}

void WriteSummaryRows(const PlanningTable& table, const std::string& scene, std::ostream& out) {
  struct SummaryRow {
    const char* label;
    MetricSummary PlanningCell::*metric;
    int digits;
  };
  for (const SummaryRow& r : std::vector<SummaryRow>{
           {"Cost", &PlanningCell::cost, 1},
           {"Replanning time (ms)", &PlanningCell::replan_time_ms, 3},
           {"Iterations (chosen start, summed over attempts)", &PlanningCell::iterations, 2},
           {"Iterations per solve (the reference's average_iter_num)",
            &PlanningCell::iterations_per_solve, 2},
           {"Iterations (all starts and attempts)", &PlanningCell::total_iterations, 2},
           {"Cost evaluations per replan", &PlanningCell::evaluations, 2},
           {"Solves per replan (retry attempts)", &PlanningCell::attempts, 2},
           {"Optimizer us per iteration", &PlanningCell::opt_us_per_iteration, 2},
           {"Optimizer us per evaluation", &PlanningCell::opt_us_per_evaluation, 2}}) {
    WriteMarkdownRow(
        table, scene, std::string(r.label) + " [95% CI] (median)",
        [&](const PlanningCell& c) { return MeanCiMedian(c.*r.metric, r.digits); }, out);
  }
}

// "gradient 40 (77%), relative_cost 12 (23%)": shares of the cell's replans with a reason.
void WriteStopReasonRow(const PlanningTable& table, const std::string& scene, std::ostream& out) {
  WriteMarkdownRow(
      table, scene, "Stop reasons of the kept solves (replans)",
      [](const PlanningCell& c) {
        int total = 0;
        for (const auto& [reason, n] : c.stop_reasons) total += n;
        return CountsWithShares(c.stop_reasons, total);
      },
      out);
}

// The paired changes against the reference: the primary rows, then the secondary rows.
void WriteChangeRows(const PlanningTable& table, const std::string& scene, bool scene_level,
                     std::ostream& out) {
  const std::string& ref = table.reference;
  const std::vector<std::pair<std::string, MetricComparison PlanningCell::*>> changes = {
      {"Iterations", &PlanningCell::iterations_vs_reference},
      {"Replanning time", &PlanningCell::replan_time_vs_reference},
      {"Cost", &PlanningCell::cost_vs_reference}};
  const std::pair<const char*, PairedComparison MetricComparison::*> scopes[] = {
      {", both completed (primary)", &MetricComparison::completed},
      {", all flights (secondary)", &MetricComparison::all}};
  for (const auto& [suffix, scope] : scopes) {
    for (const auto& [label, get] : changes) {
      // A structured binding cannot be captured in C++17 (clang rejects it): capture copies.
      WriteMarkdownRow(
          table, scene, label + " vs " + ref + suffix,
          [&, get = get, scope = scope](const PlanningCell& c) {
            return c.has_comparison ? ChangeText((c.*get).*scope, scene_level) : std::string();
          },
          out);
    }
  }
}

void WriteMarkdownNotes(const PlanningTable& table, std::ostream& out) {
  const std::string& ref = table.reference;
  out << "\nSuccess rate over all flights; cost (" << DescribeMetric(table.metric)
      << "), replanning time (the planner's wall time per replan, inference included) and "
         "iterations are means over successful flights (as the paper), with bootstrap 95% "
         "intervals and medians. Iterations are the chosen start's L-BFGS iterations summed over "
         "the retry attempts of a replan; \"all starts and attempts\" adds every start of a "
         "multi-start planner. Changes are against "
      << ref
      << " over paired flights (same scene, world seed, run seed): relative change of the mean, "
         "cluster bootstrap 95% interval and sign-flip permutation p of the clusters (the "
         "flights of one scene and world seed, every run seed, are one cluster: they are "
         "resampled and permuted together), Wilcoxon signed-rank p over the pairs as a "
         "robustness check that ignores the clusters, n pairs, the number of clusters and the "
         "design effect (deff: the variance of the change with clusters as the units over the "
         "same with pairs as the units). The primary rows pair only "
         "flights both planners completed; the secondary rows pair all flights, failures "
         "included. Success is compared by McNemar's exact test on the paired outcomes (+k/-l: "
         "pairs only this planner / only "
      << ref
      << " completed); the success difference's Newcombe 90% interval uses the pairs over the "
         "design effect, and equivalence within +-"
      << Fixed(100 * kSuccessMarginPoints, 0)
      << " points is shown when it lies inside the margins (TOST at 5%); the cost rows' JSON "
         "carries the non-inferiority test at +"
      << Fixed(100 * kCostUpperMargin, 0)
      << "% (`margin_test`). Holm p adjusts each planner's scene-level tests of one quantity "
         "across the scenes; the pooled row \"all\" is a single test.\n";
}

}  // namespace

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
      cell.cost = Summarise(flights, cost_key);
      cell.replan_time_ms = Summarise(flights, "mean_replan_time_ms");
      cell.iterations = Summarise(flights, "mean_iterations");
      cell.iterations_per_solve = SummariseValue(flights, IterationsPerSolve);
      cell.total_iterations = Summarise(flights, "mean_total_iterations");
      cell.evaluations = Summarise(flights, "mean_evaluations");
      cell.attempts = Summarise(flights, "mean_attempts");
      cell.opt_us_per_iteration = Summarise(flights, "opt_time_per_iteration_ms", 1000.0);
      cell.opt_us_per_evaluation = Summarise(flights, "opt_time_per_evaluation_ms", 1000.0);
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

std::string PlanningMarkdown(const PlanningTable& table) {
  std::ostringstream out;
  WriteMarkdownHeader(table, out);
  for (const auto& scene : table.scenes) {
    const bool scene_level = scene != kAllScenes;
    WritePaperRows(table, scene, out);
    WriteSuccessRows(table, scene, scene_level, out);
    WriteSummaryRows(table, scene, out);
    WriteStopReasonRow(table, scene, out);
    WriteChangeRows(table, scene, scene_level, out);
  }
  WriteMarkdownNotes(table, out);
  return out.str();
}

std::string PlanningLatex(const PlanningTable& table) {
  std::ostringstream out;
  const size_t k = table.planners.size();
  out << "\\begin{table}[t]\n\\centering\n\\caption{Planning results. Success rate over all "
         "flights; cost, replanning time and iterations are means over successful flights. "
      << LatexEscape(DescribeMetric(table.metric))
      << ".}\n"
         "\\label{planning_results}\n\\begin{tabular}{cc"
      << std::string(k, 'c') << "}\n\\toprule\n"
      << "\\multirow{2}{*}{\\textbf{Scene ID}} & \\multirow{2}{*}{\\textbf{Metric}} & "
         "\\multicolumn{"
      << k << "}{c}{\\textbf{Planning Algorithms}} \\\\ \\cmidrule{3-" << 2 + k << "}\n & ";
  for (const auto& p : table.planners) out << " & " << LatexEscape(p);
  out << " \\\\ \\midrule\n";
  for (size_t s = 0; s < table.scenes.size(); ++s) {
    const auto& scene = table.scenes[s];
    const auto rows = PaperRows();
    for (size_t r = 0; r < rows.size(); ++r) {
      const auto& row = rows[r];
      std::vector<double> values;
      for (const auto& p : table.planners) {
        const PlanningCell* c = table.Find(scene, p);
        values.push_back(c ? row.value(*c) : NAN);
      }
      const auto best = Best(values, row);
      out << (r == 0 ? "\\multirow{4}{*}{" + LatexEscape(scene) + "}" : std::string()) << " & "
          << row.label;
      for (size_t i = 0; i < values.size(); ++i) {
        const std::string text = Fixed(values[i], row.digits);
        out << " & " << (best[i] ? "\\textbf{" + text + "}" : text);
      }
      out << " \\\\";
      if (r + 1 == rows.size()) out << (s + 1 == table.scenes.size() ? "" : " \\midrule");
      out << "\n";
    }
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return out.str();
}

nlohmann::json PlanningJson(const PlanningTable& table) {
  auto interval = [](const Interval& i) {
    return nlohmann::json::array({JsonNumber(i.low), JsonNumber(i.high)});
  };
  auto metric = [&](const MetricSummary& m) {
    return nlohmann::json{{"mean_successful", JsonNumber(m.mean_successful)},
                          {"median_successful", JsonNumber(m.median_successful)},
                          {"bootstrap95_successful", interval(m.bootstrap_successful)},
                          {"count_successful", m.count_successful},
                          {"mean_all", JsonNumber(m.mean_all)},
                          {"median_all", JsonNumber(m.median_all)},
                          {"bootstrap95_all", interval(m.bootstrap_all)},
                          {"count_all", m.count_all}};
  };
  auto paired = [&](const PairedComparison& c) {
    nlohmann::json j = PairedChangeJson(c);
    j["permutation_p_holm"] = JsonNumber(c.permutation_p_holm);
    j["wilcoxon_p_holm"] = JsonNumber(c.wilcoxon_p_holm);
    return j;
  };
  auto compared = [&](const MetricComparison& c) {
    return nlohmann::json{{"completed", paired(c.completed)}, {"all", paired(c.all)}};
  };
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : table.cells) {
    nlohmann::json entry = {{"scene", c.scene},
                            {"planner", c.planner},
                            {"flights", c.flights},
                            {"successes", c.successes},
                            {"success_rate", c.success_rate},
                            {"success_wilson95", {c.success_wilson.low, c.success_wilson.high}},
                            {"trajectory_cost", metric(c.cost)},
                            {"replan_time_ms", metric(c.replan_time_ms)},
                            {"iterations", metric(c.iterations)},
                            {"iterations_per_solve", metric(c.iterations_per_solve)},
                            {"total_iterations", metric(c.total_iterations)},
                            {"evaluations", metric(c.evaluations)},
                            {"attempts", metric(c.attempts)},
                            {"opt_us_per_iteration", metric(c.opt_us_per_iteration)},
                            {"opt_us_per_evaluation", metric(c.opt_us_per_evaluation)},
                            {"stop_reasons", c.stop_reasons}};
    if (c.has_comparison) {
      const auto& s = c.success_vs_reference;
      entry["success_vs_reference"] = {{"pairs", s.pairs},
                                       {"clusters", s.clusters},
                                       {"only_planner", s.only_planner},
                                       {"only_reference", s.only_reference},
                                       {"mcnemar_p", JsonNumber(s.mcnemar_p)},
                                       {"mcnemar_p_holm", JsonNumber(s.mcnemar_p_holm)},
                                       {"difference", JsonNumber(s.difference)},
                                       {"design_effect", JsonNumber(s.design_effect)},
                                       {"newcombe90", interval(s.newcombe90)},
                                       {"margin_points", kSuccessMarginPoints},
                                       {"equivalent", s.equivalent}};
      entry["iterations_vs_reference"] = compared(c.iterations_vs_reference);
      entry["replan_time_vs_reference"] = compared(c.replan_time_vs_reference);
      entry["cost_vs_reference"] = compared(c.cost_vs_reference);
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

nlohmann::json TrackingJson(const std::vector<nlohmann::json>& runs) {
  std::vector<std::string> scenes, planners;
  std::map<std::pair<std::string, std::string>, std::vector<const nlohmann::json*>> groups;
  for (const auto& r : runs) {
    AddOnce(&scenes, r.value("scene", "?"));
    AddOnce(&planners, r.value("planner", "?"));
    groups[{r.value("scene", "?"), r.value("planner", "?")}].push_back(&r);
  }
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& s : scenes) {
    for (const auto& p : planners) {
      auto it = groups.find({s, p});
      if (it == groups.end()) continue;
      const auto position = Summarise(it->second, "tracking_rmse_position_m");
      const auto velocity = Summarise(it->second, "tracking_rmse_velocity_mps");
      const auto late = Summarise(it->second, "late_splices");
      int successes = 0;
      for (const auto* r : it->second) successes += Succeeded(*r) ? 1 : 0;
      cells.push_back(
          {{"scene", s},
           {"planner", p},
           {"flights", it->second.size()},
           {"clusters", CountClusters(ClustersOf(it->second))},
           {"successes", successes},
           {"tracking_rmse_position_m", JsonNumber(position.mean_all)},
           {"tracking_rmse_velocity_mps", JsonNumber(velocity.mean_all)},
           {"late_splices", JsonNumber(late.mean_all)},
           {"tracking_rmse_position_m_median", JsonNumber(position.median_all)},
           {"tracking_rmse_velocity_mps_median", JsonNumber(velocity.median_all)},
           {"late_splices_median", JsonNumber(late.median_all)},
           {"tracking_rmse_position_m_bootstrap95",
            {JsonNumber(position.bootstrap_all.low), JsonNumber(position.bootstrap_all.high)}},
           {"tracking_rmse_velocity_mps_bootstrap95",
            {JsonNumber(velocity.bootstrap_all.low), JsonNumber(velocity.bootstrap_all.high)}},
           {"late_splices_bootstrap95",
            {JsonNumber(late.bootstrap_all.low), JsonNumber(late.bootstrap_all.high)}}});
    }
  }
  return {{"schema", "warmstart.report/1"}, {"table", "tracking"}, {"cells", cells}};
}

std::string TrackingMarkdown(const std::vector<nlohmann::json>& runs) {
  const nlohmann::json j = TrackingJson(runs);
  std::ostringstream out;
  out << "| Scene | Planner | Flights (clusters) | Success | Position RMSE (m) | Velocity RMSE "
         "(m/s) | Late splices |\n|---|---|---:|---:|---:|---:|---:|\n";
  auto num = [](const nlohmann::json& v, int digits) {
    return v.is_number() ? Fixed(v.get<double>(), digits) : std::string("-");
  };
  auto cell = [&](const nlohmann::json& c, const std::string& key, int digits) {
    return num(c[key], digits) + " [" + num(c[key + "_bootstrap95"][0], digits) + ", " +
           num(c[key + "_bootstrap95"][1], digits) + "] (med " + num(c[key + "_median"], digits) +
           ")";
  };
  for (const auto& c : j["cells"]) {
    out << "| " << c["scene"].get<std::string>() << " | " << c["planner"].get<std::string>()
        << " | " << c["flights"] << " (" << c["clusters"] << ") | " << c["successes"] << " | "
        << cell(c, "tracking_rmse_position_m", 3) << " | "
        << cell(c, "tracking_rmse_velocity_mps", 3) << " | " << cell(c, "late_splices", 1)
        << " |\n";
  }
  out << "\nMeans over all flights of each flight's RMSE (desired vs actual, every 0.1 s), with "
         "cluster bootstrap 95% intervals (a cluster: the flights of one world seed, all its run "
         "seeds) and medians; nothing is paired.\n";
  return out.str();
}

}  // namespace warmstart::reports
