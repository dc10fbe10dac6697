#include <algorithm>
#include <fstream>
#include <iostream>

#include "apps/commands.h"
#include "common/error.h"
#include "reports/planning_table.h"
#include "reports/run_records.h"

namespace warmstart::apps {

void AddReportCommand(CLI::App* app, int* exit_code) {
  struct Options {
    std::vector<std::string> directories;
    std::string format = "markdown";
    std::string table = "planning";
    std::string reference;  // default: the planner whose initializer is uniform
    std::string output;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app->add_subcommand("report", "Tables from sweep directories (shards are merged)");
  cmd->add_option("directories", opt->directories, "sweep output directories")->required();
  cmd->add_option("--format", opt->format, "markdown | latex | json")
      ->check(CLI::IsMember({"markdown", "latex", "json"}));
  cmd->add_option("--table", opt->table, "planning | tracking | all")
      ->check(CLI::IsMember({"planning", "tracking", "all"}));
  cmd->add_option("--reference", opt->reference,
                  "planner label the others are compared with (default: the uniform one)");
  cmd->add_option("-o,--output", opt->output, "write here instead of stdout");
  cmd->callback([opt, exit_code] {
    auto runs = reports::LoadRuns(opt->directories);
    // Parallel jobs record in completion order: restore the sweep's order (scenes and planners
    // as configured) before building tables.
    std::stable_sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) {
      return a.value("sweep_index", 0) < b.value("sweep_index", 0);
    });
    if (runs.empty()) throw InputError(opt->directories.front() + "/runs.jsonl: no runs recorded");
    std::string reference = opt->reference;
    for (const auto& r : runs) {
      if (!reference.empty()) break;
      if (r.value("initializer", "") == "uniform") reference = r.value("planner", "");
    }
    if (reference.empty()) reference = runs.front().value("planner", "");
    std::string text;
    nlohmann::json json = nlohmann::json::object();
    const bool planning = opt->table == "planning" || opt->table == "all";
    const bool tracking = opt->table == "tracking" || opt->table == "all";
    if (planning) {
      const auto table = reports::BuildPlanningTable(runs, reference);
      if (opt->format == "markdown") text += reports::PlanningMarkdown(table);
      if (opt->format == "latex") text += reports::PlanningLatex(table);
      json["planning"] = reports::PlanningJson(table);
    }
    if (tracking) {
      if (opt->format == "markdown") text += (text.empty() ? "" : "\n") + reports::TrackingMarkdown(runs);
      if (opt->format == "latex") {
        throw InputError("--format latex: only the planning table has a LaTeX layout");
      }
      json["tracking"] = reports::TrackingJson(runs);
    }
    if (opt->format == "json") text = json.dump(2) + "\n";
    if (opt->output.empty()) {
      std::cout << text;
    } else {
      std::ofstream out(opt->output);
      if (!(out << text)) throw InputError(opt->output + ": cannot write");
    }
    *exit_code = 0;
  });
}

}  // namespace warmstart::apps
