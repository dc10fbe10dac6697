#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "apps/commands.h"
#include "benchmarks/stress/stress.h"
#include "benchmarks/sweep/flight_runner.h"
#include "benchmarks/sweep/sweep_runner.h"
#include "common/error.h"
#include "worlds/scene_generator.h"

namespace warmstart::apps {
namespace {

struct StressCliOptions {
  stress::StressOptions run;
  std::string initializers;  // comma-separated, empty: all available
  int flights = 0;
  std::string flights_out;
  double run_timeout_s = 300;
  bool json = false;
};

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// At least `flights` flights: every scene x every initializer x enough world seeds, in isolated
// child processes with the sweep's failure capture. Returns counts by outcome.
nlohmann::json StressFlights(const StressCliOptions& opt, const AppContext& context,
                             const std::vector<std::string>& initializers) {
  std::vector<std::string> scenes;
  for (const auto& s : worlds::SceneNames()) scenes.push_back(s.name);
  const int per_seed = static_cast<int>(scenes.size() * initializers.size());
  const int seeds = (opt.flights + per_seed - 1) / per_seed;
  nlohmann::json world_seeds = nlohmann::json::array();
  for (int k = 0; k < seeds; ++k) world_seeds.push_back(opt.run.seed * 1000 + k + 1);
  const nlohmann::json sweep_json = {{"schema", "warmstart.sweep/1"},
                                     {"name", "stress-flights"},
                                     {"scenes", scenes},
                                     {"world_seeds", world_seeds},
                                     {"planners", initializers},
                                     {"flight", {{"latency_model", "fixed"}}}};
  const sweep::SweepConfig config = sweep::SweepConfigFromJson(sweep_json, "stress --flights");
  sweep::SweepOptions options;
  options.out_dir = opt.flights_out;
  options.jobs = opt.run.jobs;
  options.isolate = true;
  options.run_timeout_s = opt.run_timeout_s;
  options.child_command = context.arguments;
  options.resume = true;
  options.force_plain_progress = true;
  std::ostringstream progress;  // one line per flight: not printed
  const sweep::SweepSummary summary = sweep::RunSweep(
      config, options, sweep::MakeFlightRunFunction(config, context.registry), progress);
  std::map<std::string, std::map<std::string, int>> outcomes;  // planner -> outcome -> count
  int non_finite = 0, crashed = 0;
  std::ifstream in(opt.flights_out + "/runs.jsonl");
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json r = nlohmann::json::parse(line);
    const std::string outcome =
        r.value("success", false) ? "success" : r.value("failure_reason", "unknown");
    ++outcomes[r.value("planner", "?")][outcome];
    if (outcome == "crashed" || (outcome == "timeout" && r.contains("wall_timeout_s"))) ++crashed;
    for (const char* key : {"trajectory_cost", "mean_iterations", "path_length_m"}) {
      if (r.contains(key) && r[key].is_number() && !std::isfinite(r[key].get<double>())) {
        ++non_finite;
      }
    }
  }
  return {{"flights", summary.total},
          {"ran", summary.ran},
          {"already_recorded", summary.skipped},
          {"runner_errors", summary.errors},
          {"crashed_or_killed", crashed},
          {"non_finite", non_finite},
          {"outcomes", outcomes},
          {"out", opt.flights_out},
          {"wall_s", summary.wall_s}};
}

}  // namespace

void AddStressCommand(CLI::App* app, AppContext* context, int* exit_code) {
  auto opt = std::make_shared<StressCliOptions>();
  auto* cmd = app->add_subcommand(
      "stress", "Random and degenerate problems through every initializer; fails on any crash, "
                "non-finite output or unexplained result");
  cmd->add_option("--problems", opt->run.problems, "problems to draw");
  cmd->add_option("--seed", opt->run.seed, "seed of the worlds and problems");
  cmd->add_option("--jobs", opt->run.jobs, "worker threads (flights: child processes)");
  cmd->add_option("--initializers", opt->initializers,
                  "comma-separated initializers (default: every available one)");
  cmd->add_option("--accept-max-speed-ratio", opt->run.accept_max_speed_ratio,
                  "the judge's speed limit ratio, as in `solve`");
  cmd->add_option("--flights", opt->flights,
                  "also fly at least this many flights (every scene x initializer, isolated)");
  cmd->add_option("--flights-out", opt->flights_out,
                  "where the flights' runs.jsonl goes (default: a temporary directory)");
  cmd->add_option("--run-timeout", opt->run_timeout_s, "wall seconds a flight may take");
  cmd->add_flag("--json", opt->json, "print warmstart.stress/1 JSON");
  cmd->callback([opt, context, exit_code] {
    if (opt->run.problems < 0) throw InputError("--problems: expected an integer >= 0");
    if (opt->run.jobs < 1) throw InputError("--jobs: expected an integer >= 1");
    opt->run.initializers = SplitCommas(opt->initializers);
    for (const auto& name : opt->run.initializers) context->registry.Info(name);  // known?
    // A flight's child process (sweep --isolate) re-runs this command: straight to its flight.
    const bool child = sweep::IsIsolatedRunChild();
    if (child) opt->run.problems = 0;
    const stress::StressReport report = stress::RunStress(context->registry, opt->run);
    nlohmann::json out = stress::ToJson(report);
    bool clean = report.clean();
    if (opt->flights > 0) {
      std::vector<std::string> names;
      for (const auto& [name, counts] : report.by_initializer) names.push_back(name);
      if (opt->flights_out.empty()) {
        opt->flights_out = (std::filesystem::temp_directory_path() /
                            ("warmstart-stress-flights-" + std::to_string(opt->run.seed)))
                               .string();
        if (!child) std::filesystem::remove_all(opt->flights_out);
      }
      out["flights"] = StressFlights(*opt, *context, names);
      clean = clean && out["flights"]["crashed_or_killed"] == 0 &&
              out["flights"]["non_finite"] == 0 && out["flights"]["runner_errors"] == 0;
      out["clean"] = clean;
    }
    if (opt->json) {
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << stress::FormatReport(report);
      if (out.contains("flights")) {
        std::cout << "flights: " << out["flights"]["ran"] << " flown ("
                  << out["flights"]["flights"] << " in all) in " << out["flights"]["wall_s"]
                  << " s, " << out["flights"]["crashed_or_killed"] << " crashed or killed, "
                  << out["flights"]["non_finite"] << " non-finite; outcomes "
                  << out["flights"]["outcomes"].dump() << "\n";
      }
    }
    *exit_code = clean ? 0 : 1;
  });
}

}  // namespace warmstart::apps
