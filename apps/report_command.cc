#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/commands.h"
#include "common/error.h"
#include "reports/calibration_table.h"
#include "reports/cases_table.h"
#include "reports/ompl_benchmark.h"
#include "reports/planning_table.h"
#include "reports/protocol_check.h"
#include "reports/run_records.h"
#include "reports/runs_csv.h"
#include "reports/solves_table.h"
#include "reports/tracking_table.h"

namespace warmstart::apps {

namespace {

struct ReportOptions {
  std::vector<std::string> directories;
  std::string format = "markdown";
  std::string table = "planning";
  std::string reference;  // default: the uniform planner (calibration: Baseline)
  std::string candidate = "NEO";               // calibration: compared with the reference
  std::string tracking_without = "NEO dTf=0";  // calibration: latency sweep, dTf = 0 s
  std::string tracking_with = "NEO dTf=1";     // calibration: latency sweep, dTf = 1 s
  std::string cost_reference;  // default: the multistart expert
  std::string metric = "reference";  // trajectory-cost metric (planning, calibration)
  std::vector<std::string> starts;  // default: multistart planners with one offset
  int cases = 3;
  std::string output;
  bool allow_mixed = false;
};

// The records of every directory, in the sweep's order; a torn final line is named on stderr.
// Directories run under different rules are refused (InputError) unless `allow_mixed`; then
// `mixed` gets the differing keys for the caption. The calibration table is not checked: it
// sets flight profiles side by side on purpose, each in its own column.
struct LoadedRuns {
  std::vector<nlohmann::json> runs;
  std::vector<reports::DirectoryRules> rules;
  std::vector<reports::RuleDifference> mixed;  // empty: one set of rules
};
LoadedRuns LoadSortedRuns(const ReportOptions& opt) {
  const std::vector<std::string>& directories = opt.directories;
  std::vector<std::string> notices;
  std::vector<size_t> directory_of_run;
  LoadedRuns loaded;
  loaded.runs = reports::LoadRuns(directories, &notices, &directory_of_run);
  for (const auto& notice : notices) std::cerr << notice << "\n";
  if (loaded.runs.empty()) throw InputError(directories.front() + "/runs.jsonl: no runs recorded");
  if (directories.size() > 1 && opt.table != "calibration") {
    for (size_t d = 0; d < directories.size(); ++d) {
      std::vector<const nlohmann::json*> runs;
      for (size_t i = 0; i < loaded.runs.size(); ++i) {
        if (directory_of_run[i] == d) runs.push_back(&loaded.runs[i]);
      }
      loaded.rules.push_back(reports::RulesOfDirectory(directories[d], runs));
    }
    loaded.mixed = reports::DifferingRules(loaded.rules);
    if (!loaded.mixed.empty() && !opt.allow_mixed) {
      throw InputError("report: " + reports::MixedRulesMessage(loaded.mixed));
    }
    if (!loaded.mixed.empty()) {
      std::cerr << "report: --allow-mixed: comparing records run under different rules ("
                << loaded.mixed.size() << " keys differ)\n";
    }
  }
  reports::SortBySweepIndex(&loaded.runs);
  return loaded;
}

// The solves and cases tables of a solves sweep: appends the text, sets the JSON entries.
void SolvesTables(const ReportOptions& opt, const std::vector<nlohmann::json>& runs,
                  const std::string& reference, std::string* text, nlohmann::json* json) {
  const std::string& t = opt.table;
  if (t == "planning" || t == "tracking" || t == "calibration") {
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
    const auto table = reports::BuildSolvesTable(problems, {reference, cost_reference});
    if (opt.format == "markdown") *text += reports::SolvesMarkdown(table);
    (*json)["solves"] = reports::SolvesJson(table);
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

// The paper's numbers beside the records', per flight profile.
void CalibrationReport(const ReportOptions& opt, const std::vector<nlohmann::json>& runs,
                       std::string* text, nlohmann::json* json) {
  reports::CalibrationOptions options;
  if (!opt.reference.empty()) options.reference = opt.reference;
  options.candidate = opt.candidate;
  options.tracking_without = opt.tracking_without;
  options.tracking_with = opt.tracking_with;
  options.metric = opt.metric;
  options.directories = opt.directories;
  const auto table = reports::BuildCalibrationTable(runs, options);
  if (opt.format == "markdown") *text += reports::CalibrationMarkdown(table);
  (*json)["calibration"] = reports::CalibrationJson(table);
}

// The planning and tracking tables of a flight sweep.
void FlightTables(const ReportOptions& opt, const std::vector<nlohmann::json>& runs,
                  const std::string& reference, std::string* text, nlohmann::json* json) {
  if (opt.table == "solves" || opt.table == "cases") {
    throw InputError(opt.directories.front() + ": --table " + opt.table +
                     ": these are flight records; the table needs a sweep with experiment "
                     "\"solves\"");
  }
  if (opt.table == "calibration") return CalibrationReport(opt, runs, text, json);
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

void WriteText(const std::string& text, const std::string& output) {
  if (output.empty()) {
    std::cout << text;
    return;
  }
  std::ofstream out(output);
  if (!(out << text)) throw InputError(output + ": cannot write");
  std::cerr << "wrote " << output << "\n";
}

// Runs a program (argv[0] looked up on PATH) and waits: its exit status, 127 when it cannot
// start, 128 + the signal when one ended it.
int RunProgram(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

// --format planner-arena | ompl-log: the sweep in OMPL's benchmark formats.
void WriteOmplBenchmark(const ReportOptions& opt, const std::vector<nlohmann::json>& runs) {
  const auto data = reports::BuildBenchmarkExport(runs, WarmstartVersion());
  if (opt.format == "planner-arena") {
    if (opt.output.empty()) throw InputError("--format planner-arena: needs -o FILE.db");
    reports::WritePlannerArenaDatabase(data, opt.output);
    std::cerr << "wrote " << opt.output << ": " << data.experiments.size()
              << " experiments (one per scene)\n";
    return;
  }
  // One log per experiment, as OMPL writes them: -o FILE for one scene, FILE's stem + "-" +
  // scene + its extension for each of several.
  const std::filesystem::path out(opt.output);
  for (const auto& e : data.experiments) {
    const std::string text = reports::OmplBenchmarkLog(data, e);
    if (opt.output.empty() || data.experiments.size() == 1) {
      WriteText(text, opt.output);
      continue;
    }
    const std::string scene = e.name.substr(e.name.rfind('.') + 1);
    const std::filesystem::path file =
        out.parent_path() / (out.stem().string() + "-" + scene + out.extension().string());
    WriteText(text, file.string());
  }
}

// The folder of the report scripts: $WARMSTART_SCRIPTS_DIR, else the installed
// <prefix>/share/warmstart/scripts beside this binary (`exe`, empty when unknown), else the
// source tree's scripts/.
std::string ScriptsDirectory(const std::filesystem::path& exe) {
  if (const char* env = std::getenv("WARMSTART_SCRIPTS_DIR"); env != nullptr && *env) return env;
  if (!exe.empty()) {
    const auto installed = exe.parent_path().parent_path() / "share" / "warmstart" / "scripts";
    if (std::filesystem::exists(installed / "html_report.py")) return installed.string();
  }
  return std::string(WARMSTART_SOURCE_DIR) + "/scripts";
}

// --format html: scripts/html_report.py (python3-plotly) writes the page; the worlds of its top
// views are regenerated by this binary.
void WriteHtml(const ReportOptions& opt) {
  if (opt.output.empty()) throw InputError("--format html: needs -o FILE.html");
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string script =
      ScriptsDirectory(ec ? std::filesystem::path() : self) + "/html_report.py";
  if (!std::filesystem::exists(script)) {
    throw InputError("--format html: " + script + " not found (set WARMSTART_SCRIPTS_DIR)");
  }
  const char* python_env = std::getenv("PYTHON");
  const std::string python = python_env != nullptr && *python_env          ? python_env
                             : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                           : "python3";
  std::vector<std::string> args = {python, script};
  args.insert(args.end(), opt.directories.begin(), opt.directories.end());
  args.insert(args.end(), {"-o", opt.output});
  if (!ec) args.insert(args.end(), {"--warmstart", self.string()});
  if (opt.allow_mixed) args.push_back("--allow-mixed");
  const int status = RunProgram(args);
  if (status != 0) {
    throw std::runtime_error("--format html: " + script + " exited with status " +
                             std::to_string(status));
  }
}

void RunReport(const ReportOptions& opt) {
  if (opt.table == "calibration" && opt.format != "markdown" && opt.format != "json") {
    throw InputError("--format " + opt.format +
                     ": the calibration table has a markdown and a json layout only");
  }
  const LoadedRuns loaded = LoadSortedRuns(opt);
  const auto& runs = loaded.runs;
  if (opt.format == "html") return WriteHtml(opt);
  if (opt.format == "csv") return WriteText(reports::RunsCsv(runs), opt.output);
  if (opt.format == "planner-arena" || opt.format == "ompl-log") {
    return WriteOmplBenchmark(opt, runs);
  }
  const std::string reference =
      opt.reference.empty() ? reports::DefaultReferencePlanner(runs) : opt.reference;
  std::string text;
  nlohmann::json json = nlohmann::json::object();
  if (runs.front().value("schema", "") == "warmstart.solves/1") {
    SolvesTables(opt, runs, reference, &text, &json);
  } else {
    FlightTables(opt, runs, reference, &text, &json);
  }
  if (!loaded.mixed.empty()) {
    const std::string caption = reports::MixedRulesCaption(loaded.rules, loaded.mixed);
    if (opt.format == "markdown") text = caption + text;
    if (opt.format == "latex") {
      std::string commented;
      std::istringstream lines(caption);
      for (std::string line; std::getline(lines, line);) commented += "% " + line + "\n";
      text = commented + text;
    }
    json["mixed_rules"] = reports::MixedRulesJson(loaded.rules, loaded.mixed);
  }
  if (opt.format == "json") text = json.dump(2) + "\n";
  WriteText(text, opt.output);
}

}  // namespace

void AddReportCommand(CLI::App* app, int* exit_code) {
  auto opt = std::make_shared<ReportOptions>();
  auto* cmd = app->add_subcommand("report", "Tables from sweep directories (shards are merged)");
  cmd->add_option("directories", opt->directories, "sweep output directories")->required();
  cmd->add_option("--format", opt->format,
                  "markdown | latex | json (the tables); csv (every record flat: one row per "
                  "flight, or per solved problem); planner-arena (an OMPL benchmark SQLite "
                  "database, needs -o FILE.db); ompl-log (OMPL's benchmark log, one per scene: "
                  "-o FILE.log, FILE-<scene>.log for several); html (one self-contained page: "
                  "tables, box plots, success, every flight's top view; needs -o FILE.html and "
                  "python3-plotly). --table is unused by the last four")
      ->check(
          CLI::IsMember({"markdown", "latex", "json", "csv", "planner-arena", "ompl-log", "html"}));
  cmd->add_option("--table", opt->table,
                  "planning | tracking | calibration (flight sweeps; calibration: the paper's "
                  "numbers beside these, per scene and flight profile, with bands and "
                  "verdicts; markdown or json), solves | cases (solves sweeps), all (not "
                  "calibration)")
      ->check(CLI::IsMember({"planning", "tracking", "calibration", "solves", "cases", "all"}));
  cmd->add_option("--reference", opt->reference,
                  "planner label the others are compared with (default: the uniform one; "
                  "calibration: Baseline)");
  cmd->add_option("--candidate", opt->candidate,
                  "calibration: the planner label compared with --reference (the paper's NEO)")
      ->capture_default_str();
  cmd->add_option("--tracking-without", opt->tracking_without,
                  "calibration: the latency sweep's planner label without the foreseeing "
                  "horizon (dTf = 0 s)")
      ->capture_default_str();
  cmd->add_option("--tracking-with", opt->tracking_with,
                  "calibration: the latency sweep's planner label with it (dTf = 1 s)")
      ->capture_default_str();
  cmd->add_option("--metric", opt->metric,
                  "planning, calibration: the trajectory-cost metric, reference (the reference "
                  "code's analysis: every 0.1 s, clearance x100) | paper-text (every 0.5 s, "
                  "equal weights)")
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
  cmd->add_flag("--allow-mixed", opt->allow_mixed,
                "compare directories run under different rules (flight, vehicle, controller, "
                "camera, map, optimizer, profile, preset, world generator, solves settings); "
                "refused by default, and the report then lists the differing keys per planner. "
                "The calibration table sets profiles side by side and is never refused");
  cmd->callback([opt, exit_code] {
    RunReport(*opt);
    *exit_code = 0;
  });
}

}  // namespace warmstart::apps
