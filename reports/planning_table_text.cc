// The planning table as Markdown and LaTeX (reports/planning_table.h declares them).
#include <cmath>
#include <functional>
#include <sstream>
#include <vector>

#include "reports/number_format.h"
#include "reports/planning_table.h"

namespace warmstart::reports {
namespace {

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

}  // namespace warmstart::reports
