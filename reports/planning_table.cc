#include "reports/planning_table.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "reports/number_format.h"
#include "reports/run_records.h"

namespace warmstart::reports {
namespace {

constexpr char kAllScenes[] = "all";

void AddOnce(std::vector<std::string>* list, const std::string& value) {
  if (std::find(list->begin(), list->end(), value) == list->end()) list->push_back(value);
}

bool Succeeded(const nlohmann::json& r) { return r.value("success", false); }

std::string PairKey(const nlohmann::json& r) {
  return r.value("scene", "") + "|" + std::to_string(r.value("world_seed", 0ull)) + "|" +
         std::to_string(r.value("run_seed", 0ull));
}

MetricSummary Summarise(const std::vector<const nlohmann::json*>& flights, const char* key) {
  std::vector<double> all, successful;
  for (const auto* r : flights) {
    const double v = NumberOrNaN(*r, key);
    if (!std::isfinite(v)) continue;
    all.push_back(v);
    if (Succeeded(*r)) successful.push_back(v);
  }
  MetricSummary s;
  s.mean_successful = Mean(successful);
  s.mean_all = Mean(all);
  s.median_all = Median(all);
  s.bootstrap_all = BootstrapMeanInterval(all);
  s.count_all = static_cast<int>(all.size());
  return s;
}

PairedComparison Compare(const std::vector<const nlohmann::json*>& flights,
                         const std::vector<const nlohmann::json*>& reference, const char* key) {
  std::map<std::string, double> ref_values;
  for (const auto* r : reference) {
    const double v = NumberOrNaN(*r, key);
    if (std::isfinite(v)) ref_values[PairKey(*r)] = v;
  }
  std::vector<double> mine, theirs, differences;
  for (const auto* r : flights) {
    const double v = NumberOrNaN(*r, key);
    auto it = ref_values.find(PairKey(*r));
    if (!std::isfinite(v) || it == ref_values.end()) continue;
    mine.push_back(v);
    theirs.push_back(it->second);
    differences.push_back(v - it->second);
  }
  PairedComparison c;
  c.pairs = static_cast<int>(mine.size());
  if (c.pairs > 0 && Mean(theirs) != 0) c.relative_change = Mean(mine) / Mean(theirs) - 1;
  c.wilcoxon_p = WilcoxonSignedRankP(differences);
  return c;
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

}  // namespace

const PlanningCell* PlanningTable::Find(const std::string& scene,
                                        const std::string& planner) const {
  for (const auto& c : cells) {
    if (c.scene == scene && c.planner == planner) return &c;
  }
  return nullptr;
}

PlanningTable BuildPlanningTable(const std::vector<nlohmann::json>& runs,
                                 const std::string& reference_planner) {
  PlanningTable table;
  table.reference = reference_planner;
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
      cell.cost = Summarise(flights, "trajectory_cost");
      cell.replan_time_ms = Summarise(flights, "mean_replan_time_ms");
      cell.iterations = Summarise(flights, "mean_iterations");
      const auto ref = groups.find({scene, reference_planner});
      if (planner != reference_planner && ref != groups.end()) {
        cell.has_comparison = true;
        cell.iterations_vs_reference = Compare(flights, ref->second, "mean_iterations");
        cell.replan_time_vs_reference = Compare(flights, ref->second, "mean_replan_time_ms");
      }
      table.cells.push_back(cell);
    }
  }
  return table;
}

std::string PlanningMarkdown(const PlanningTable& table) {
  std::ostringstream out;
  out << "| Scene | Metric |";
  for (const auto& p : table.planners) out << " " << p << " |";
  out << "\n|---|---|";
  for (size_t i = 0; i < table.planners.size(); ++i) out << "---:|";
  out << "\n";
  for (const auto& scene : table.scenes) {
    for (const auto& row : PaperRows()) {
      std::vector<double> values;
      for (const auto& p : table.planners) {
        const PlanningCell* c = table.Find(scene, p);
        values.push_back(c ? row.value(*c) : NAN);
      }
      const auto best = Best(values, row);
      out << "| " << scene << " | " << row.label << " |";
      for (size_t i = 0; i < values.size(); ++i) {
        const std::string text = Fixed(values[i], row.digits);
        out << " " << (best[i] ? "**" + text + "**" : text) << " |";
      }
      out << "\n";
    }
    // Paired changes against the reference, with Wilcoxon p-values.
    for (const auto& [label, which] :
         std::vector<std::pair<std::string, int>>{{"Iterations vs " + table.reference, 0},
                                                  {"Replan time vs " + table.reference, 1}}) {
      out << "| " << scene << " | " << label << " |";
      for (const auto& p : table.planners) {
        const PlanningCell* c = table.Find(scene, p);
        if (!c || !c->has_comparison) {
          out << " |";
          continue;
        }
        const auto& cmp = which == 0 ? c->iterations_vs_reference : c->replan_time_vs_reference;
        out << " " << Percent(cmp.relative_change) << " (p=" << Fixed(cmp.wilcoxon_p, 3) << ") |";
      }
      out << "\n";
    }
  }
  out << "\nSuccess rate over all flights; cost, replanning time and iterations are means over "
         "successful flights (as the paper). Changes are paired against "
      << table.reference
      << " over all flights both planners flew (same scene, world seed, run seed); p from the "
         "Wilcoxon signed-rank test.\n";
  return out.str();
}

std::string PlanningLatex(const PlanningTable& table) {
  std::ostringstream out;
  const size_t k = table.planners.size();
  out << "\\begin{table}[t]\n\\centering\n\\caption{Planning results}\n"
         "\\label{planning_results}\n\\begin{tabular}{cc"
      << std::string(k, 'c') << "}\n\\toprule\n"
      << "\\multirow{2}{*}{\\textbf{Scene ID}} & \\multirow{2}{*}{\\textbf{Metric}} & "
         "\\multicolumn{" << k << "}{c}{\\textbf{Planning Algorithms}} \\\\ \\cmidrule{3-"
      << 2 + k << "}\n & ";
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
  auto metric = [](const MetricSummary& m) {
    return nlohmann::json{{"mean_successful", JsonNumber(m.mean_successful)},
                          {"mean_all", JsonNumber(m.mean_all)},
                          {"median_all", JsonNumber(m.median_all)},
                          {"bootstrap95_all",
                           {JsonNumber(m.bootstrap_all.low), JsonNumber(m.bootstrap_all.high)}},
                          {"count_all", m.count_all}};
  };
  auto paired = [](const PairedComparison& c) {
    return nlohmann::json{
        {"pairs", c.pairs}, {"relative_change", c.relative_change}, {"wilcoxon_p", c.wilcoxon_p}};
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
                            {"iterations", metric(c.iterations)}};
    if (c.has_comparison) {
      entry["iterations_vs_reference"] = paired(c.iterations_vs_reference);
      entry["replan_time_vs_reference"] = paired(c.replan_time_vs_reference);
    }
    cells.push_back(entry);
  }
  return {{"schema", "warmstart.report/1"},
          {"table", "planning"},
          {"reference", table.reference},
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
      cells.push_back({{"scene", s},
                       {"planner", p},
                       {"flights", it->second.size()},
                       {"successes", successes},
                       {"tracking_rmse_position_m", position.mean_all},
                       {"tracking_rmse_velocity_mps", velocity.mean_all},
                       {"late_splices", late.mean_all}});
    }
  }
  return {{"schema", "warmstart.report/1"}, {"table", "tracking"}, {"cells", cells}};
}

std::string TrackingMarkdown(const std::vector<nlohmann::json>& runs) {
  const nlohmann::json j = TrackingJson(runs);
  std::ostringstream out;
  out << "| Scene | Planner | Flights | Success | Position RMSE (m) | Velocity RMSE (m/s) | "
         "Late splices |\n|---|---|---:|---:|---:|---:|---:|\n";
  auto num = [](const nlohmann::json& v, int digits) {
    return v.is_number() ? Fixed(v.get<double>(), digits) : std::string("-");
  };
  for (const auto& c : j["cells"]) {
    out << "| " << c["scene"].get<std::string>() << " | " << c["planner"].get<std::string>()
        << " | " << c["flights"] << " | " << c["successes"] << " | "
        << num(c["tracking_rmse_position_m"], 3) << " | " << num(c["tracking_rmse_velocity_mps"], 3)
        << " | " << num(c["late_splices"], 1) << " |\n";
  }
  out << "\nMeans over all flights of each flight's RMSE (desired vs actual, every 0.1 s).\n";
  return out.str();
}

}  // namespace warmstart::reports
