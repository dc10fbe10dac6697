#include <algorithm>
#include <fstream>
#include <iostream>

#include "apps/commands.h"
#include "common/error.h"
#include "reports/planning_table.h"
#include "reports/run_records.h"
#include "reports/solves_table.h"

namespace warmstart::apps {

namespace {

struct ReportOptions {
  std::vector<std::string> directories;
  std::string format = "markdown";
  std::string table = "planning";
  std::string reference;  // default: the planner whose initializer is uniform
  std::string cost_reference;  // default: the multistart expert
  std::string metric = "reference";  // trajectory-cost metric of the planning table
  std::vector<std::string> starts;  // default: multistart planners with one offset
  int cases = 3;
  std::string output;
};

// The records of every directory, in the sweep's order.
std::vector<nlohmann::json> LoadSortedRuns(const std::vector<std::string>& directories) {
  auto runs = reports::LoadRuns(directories);
  reports::SortBySweepIndex(&runs);
  if (runs.empty()) throw InputError(directories.front() + "/runs.jsonl: no runs recorded");
  return runs;
}

// The solves and cases tables of a solves sweep: appends the text, sets the JSON entries.
void SolvesTables(const ReportOptions& opt, const std::vector<nlohmann::json>& runs,
                  const std::string& reference, std::string* text, nlohmann::json* json) {
  const std::string& t = opt.table;
  if (t == "planning" || t == "tracking") {
    throw InputError(opt.directories.front() + ": --table " + t +
                     ": these are solves records; use --table solves or cases");
  }
  if (opt.format == "latex") throw InputError("--format latex: only the planning table has a LaTeX layout");
  const auto problems = reports::FlattenSolves(runs);
  const reports::MultistartRoles defaults = reports::MultistartRolesOf(runs);
  const std::string cost_reference =
      opt.cost_reference.empty() ? defaults.cost_reference : opt.cost_reference;
  const std::vector<std::string> starts = opt.starts.empty() ? defaults.starts : opt.starts;
  if (t == "solves" || t == "all") {
    reports::SolvesOptions options{reference, cost_reference};
    if (opt.format == "markdown") *text += reports::SolvesMarkdown(problems, options);
    (*json)["solves"] = reports::SolvesJson(problems, options);
  }
  if (t == "cases" || (t == "all" && starts.size() >= 2)) {
    reports::CasesOptions options;
    options.starts = starts;
    options.cases = opt.cases;
    if (opt.format == "markdown") {
      *text += (text->empty() ? "" : "\n") + reports::CasesMarkdown(problems, options);
    }
    (*json)["cases"] = reports::CasesJson(problems, options);
  }
}

// The planning and tracking tables of a flight sweep.
void FlightTables(const ReportOptions& opt, const std::vector<nlohmann::json>& runs,
                  const std::string& reference, std::string* text, nlohmann::json* json) {
  if (opt.table == "solves" || opt.table == "cases") {
    throw InputError(opt.directories.front() + ": --table " + opt.table +
                     ": these are flight records; the table needs a sweep with experiment "
                     "\"solves\"");
  }
  const bool planning = opt.table == "planning" || opt.table == "all";
  const bool tracking = opt.table == "tracking" || opt.table == "all";
  if (planning) {
    const auto table = reports::BuildPlanningTable(runs, reference, opt.metric);
    if (opt.format == "markdown") *text += reports::PlanningMarkdown(table);
    if (opt.format == "latex") *text += reports::PlanningLatex(table);
    (*json)["planning"] = reports::PlanningJson(table);
  }
  if (tracking) {
    if (opt.format == "markdown") {
      *text += (text->empty() ? "" : "\n") + reports::TrackingMarkdown(runs);
    }
    if (opt.format == "latex") {
      throw InputError("--format latex: only the planning table has a LaTeX layout");
    }
    (*json)["tracking"] = reports::TrackingJson(runs);
  }
}

void RunReport(const ReportOptions& opt) {
  const auto runs = LoadSortedRuns(opt.directories);
  const std::string reference =
      opt.reference.empty() ? reports::DefaultReferencePlanner(runs) : opt.reference;
  std::string text;
  nlohmann::json json = nlohmann::json::object();
  if (runs.front().value("schema", "") == "warmstart.solves/1") {
    SolvesTables(opt, runs, reference, &text, &json);
  } else {
    FlightTables(opt, runs, reference, &text, &json);
  }
  if (opt.format == "json") text = json.dump(2) + "\n";
  if (opt.output.empty()) {
    std::cout << text;
  } else {
    std::ofstream out(opt.output);
    if (!(out << text)) throw InputError(opt.output + ": cannot write");
  }
}

}  // namespace

void AddReportCommand(CLI::App* app, int* exit_code) {
  auto opt = std::make_shared<ReportOptions>();
  auto* cmd = app->add_subcommand("report", "Tables from sweep directories (shards are merged)");
  cmd->add_option("directories", opt->directories, "sweep output directories")->required();
  cmd->add_option("--format", opt->format, "markdown | latex | json")
      ->check(CLI::IsMember({"markdown", "latex", "json"}));
  cmd->add_option("--table", opt->table,
                  "planning | tracking (flight sweeps), solves | cases (solves sweeps), all")
      ->check(CLI::IsMember({"planning", "tracking", "solves", "cases", "all"}));
  cmd->add_option("--reference", opt->reference,
                  "planner label the others are compared with (default: the uniform one)");
  cmd->add_option("--metric", opt->metric,
                  "planning: the trajectory-cost metric, reference (the reference code's "
                  "analysis: every 0.1 s, clearance x100) | paper-text (every 0.5 s, equal "
                  "weights)")
      ->check(CLI::IsMember({"reference", "paper-text"}))
      ->capture_default_str();
  cmd->add_option("--cost-reference", opt->cost_reference,
                  "solves: planner label whose final cost the others are compared with "
                  "(default: the multistart expert)");
  cmd->add_option("--starts", opt->starts,
                  "cases: the start planners (default: multistart planners with one offset)")
      ->delimiter(',');
  cmd->add_option("--cases", opt->cases, "cases: how many cases to show")->capture_default_str();
  cmd->add_option("-o,--output", opt->output, "write here instead of stdout");
  cmd->callback([opt, exit_code] {
    RunReport(*opt);
    *exit_code = 0;
  });
}

}  // namespace warmstart::apps
