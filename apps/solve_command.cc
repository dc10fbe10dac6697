#include <cmath>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "common/error.h"
#include "common/json_reader.h"
#include "mapping/esdf.h"
#include "mapping/mapping_config.h"
#include "mapping/occupancy_map.h"
#include "optimizer/config_json.h"
#include "planning/planner.h"
#include "sensors/depth_camera.h"
#include "sensors/view_integration.h"
#include "sim/flight.h"
#include "worlds/known_map.h"
#include "worlds/problem_file.h"

namespace warmstart::apps {
namespace {

// An initializer that returns the problem file's own initial guess.
class GivenGuessInitializer : public Initializer {
 public:
  explicit GivenGuessInitializer(InitialGuess guess) : guess_(std::move(guess)) {}
  InitResult Initialize(const Observation&, const Deadline&) const override {
    InitResult result;
    result.status = InitStatus::kOk;
    result.candidates = {guess_};
    return result;
  }

 private:
  InitialGuess guess_;
};

nlohmann::json GuessToJson(const InitialGuess& guess) {
  return {{"waypoints", ColumnsToJson(guess.waypoints)}, {"durations_s", ToJson(guess.durations_s)}};
}

nlohmann::json FiniteOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json SamplesToJson(const Trajectory& trajectory, double step_s) {
  nlohmann::json samples = nlohmann::json::array();
  if (trajectory.empty()) return samples;
  const int count = static_cast<int>(std::floor(trajectory.duration_s() / step_s + 1e-9));
  for (int k = 0; k <= count; ++k) {
    const double t = k * step_s;
    samples.push_back({{"t", t},
                       {"position", ToJson(trajectory.Evaluate(t, 0))},
                       {"velocity", ToJson(trajectory.Evaluate(t, 1))}});
  }
  return samples;
}

struct SolveOptions {
  std::string problem_file;
  std::string initializer;
  std::string params = "{}";
  std::string output;
  uint64_t seed = 0;
  double init_budget_ms = 0;
  double accept_min_clearance_m = sim::FlightConfig{}.accept_min_clearance_m;
  double accept_max_speed_ratio = 1.5;
  std::string retry;  // --retry: "paper", "reference" or "off"; empty: the problem's, else off
  bool json = false;
};

// The retry protocol of a solve: --retry, else the problem file's "retry", else off.
RetryPolicy RetryOf(const SolveOptions& opt, const worlds::ProblemFile& problem) {
  RetryPolicy retry;
  const bool from_flag = !opt.retry.empty();
  if (!from_flag && problem.retry.is_null()) return retry;
  const nlohmann::json given = {{"retry", from_flag ? nlohmann::json(opt.retry) : problem.retry}};
  JsonObjectReader reader(given, from_flag ? "--retry" : problem.source, "");
  sim::ReadRetry(&reader, &retry);
  return retry;
}

// The map the planner sees: the true world rasterised ("known"), or an online map built from
// one depth view at the drone pose ("depth").
struct SolveMap {
  std::shared_ptr<const MapView> map;
  std::string policy = "known";
  DepthImage depth;
  nlohmann::json depth_map_info;  // null for known maps
};

SolveMap BuildSolveMap(const worlds::ProblemFile& problem) {
  SolveMap out;
  if (problem.map_source == "known") {
    worlds::KnownMapConfig map_config;
    map_config.altitude_m = problem.start.position.z();
    map_config.dimension = problem.dimension;
    out.map = worlds::MakeKnownMap(problem.world, map_config);
    return out;
  }
  const sensors::DepthCamera camera(problem.world);
  mapping::OccupancyMap occupancy(sensors::MappingConfigForWorld(
      problem.world, problem.dimension, problem.start.position.z()));
  sensors::IntegratedView view = sensors::RenderAndIntegrate(camera, problem.pose, 0.0, &occupancy);
  out.depth = std::move(view.depth);
  const auto snapshot = occupancy.Snapshot();
  const mapping::CellCounts counts = mapping::CountCells(*snapshot);
  out.policy = std::string(snapshot->unknown_policy_name());
  out.depth_map_info = {{"mapping", mapping::ToJson(occupancy.config())},
                        {"hit_fraction", sensors::HitFraction(out.depth)},
                        {"occupied_cells", counts.occupied},
                        {"free_cells", counts.free},
                        {"unknown_cells", counts.unknown},
                        {"render_time_ms", view.render_ms},
                        {"integrate_time_ms", view.integrate_ms}};
  out.map = snapshot;
  return out;
}

Observation ObservationOf(const worlds::ProblemFile& problem, const SolveMap& map, uint64_t seed,
                          const optimizer::OptimizerConfig& config) {
  Observation obs;
  if (problem.map_source != "known") obs.depth = &map.depth;
  obs.T_world_body = problem.pose;
  obs.body_velocity = problem.pose.linear().transpose() * problem.velocity;
  obs.start = problem.start;
  obs.target = problem.target;
  obs.map = map.map.get();
  obs.piece_count = problem.pieces;
  obs.dimension = problem.dimension;
  obs.seed = seed;
  ApplyOptimizerSettings(config, &obs);
  return obs;
}

// --initializer (with --params), else the problem's own initial guess, else uniform.
struct ChosenInitializer {
  std::string name;
  std::unique_ptr<Initializer> initializer;
  nlohmann::json config = nlohmann::json::object();
  bool optimize = true;  // false for NN-only planners (InitializerInfo::optimize_candidates)
};

ChosenInitializer ChooseInitializer(const SolveOptions& opt, const worlds::ProblemFile& problem,
                                    const InitializerRegistry& registry) {
  ChosenInitializer chosen;
  chosen.name = opt.initializer;
  if (chosen.name.empty() && problem.initial_guess) {
    chosen.name = "initial_guess";
    chosen.initializer = std::make_unique<GivenGuessInitializer>(*problem.initial_guess);
    return chosen;
  }
  if (chosen.name.empty()) chosen.name = "uniform";
  nlohmann::json params;
  try {
    params = nlohmann::json::parse(opt.params);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("--params: expected a JSON object: ") + e.what());
  }
  chosen.initializer = registry.Make(chosen.name, params, "--params");
  chosen.optimize = registry.Info(chosen.name).optimize_candidates;
  chosen.config = params;
  return chosen;
}

// The warmstart.solve/1 record (docs/formats.md).
nlohmann::json SolveRecord(const SolveOptions& opt, const worlds::ProblemFile& problem,
                           const SolveMap& map, const ChosenInitializer& chosen,
                           const optimizer::OptimizerConfig& config, const RetryPolicy& planner_retry,
                           const PlanResult& result, const sim::FlightConfig& acceptance,
                           const sim::PlanVerdict& verdict) {
  nlohmann::json out;
  out["schema"] = "warmstart.solve/1";
  out["problem_file"] = problem.source;
  out["initializer"] = chosen.name;
  out["initializer_params"] = chosen.config;
  out["map_source"] = problem.map_source;
  out["map_policy"] = map.policy;
  if (!map.depth_map_info.is_null()) out["depth_map"] = map.depth_map_info;
  out["seed"] = opt.seed;
  out["init_status"] = ToString(result.init.status);
  out["init_message"] = result.init.message;
  out["init_metrics"] = result.init.metrics;
  out["used_fallback"] = result.used_fallback;
  out["optimized"] = chosen.optimize;
  out["ok"] = result.ok && verdict.accepted();
  out["accepted"] = verdict.accepted();
  out["rejection_reason"] = verdict.reject_reason;
  out["map_clearance_m"] = FiniteOrNull(verdict.min_map_clearance_m);
  out["max_speed_mps"] = verdict.max_speed_mps;
  out["max_acceleration_mps2"] = verdict.max_acceleration_mps2;
  out["acceptance"] = {{"min_clearance_m", acceptance.accept_min_clearance_m},
                       {"max_speed_ratio", acceptance.accept_max_speed_ratio}};
  out["init_time_ms"] = result.init_wall_ms;
  out["opt_time_ms"] = result.opt_wall_ms;
  out["total_time_ms"] = result.total_wall_ms;
  out["init_cpu_ms"] = result.init_cpu_ms;
  out["opt_cpu_ms"] = result.opt_cpu_ms;
  nlohmann::json candidates = nlohmann::json::array();
  for (size_t i = 0; i < result.optimization.candidates.size(); ++i) {
    const auto& c = result.optimization.candidates[i];
    nlohmann::json entry = optimizer::ToJson(c.stats);
    entry["initial_guess"] = GuessToJson(result.guesses[i]);
    if (c.stats.ok()) entry["solution"] = GuessToJson(c.solution);
    candidates.push_back(entry);
  }
  out["candidates"] = candidates;
  out["best_candidate"] = result.optimization.best_index;
  out["retry"] = WriteJson(planner_retry);
  nlohmann::json attempts = nlohmann::json::array();
  for (const AttemptStats& a : result.attempts) {
    attempts.push_back({{"iterations", a.iterations},
                        {"evaluations", a.evaluations},
                        {"stop_reason", a.stop_reason},
                        {"collision_cost", FiniteOrNull(a.collision_cost)}});
  }
  out["attempts"] = attempts;
  out["kept_attempt"] = result.kept_attempt;
  if (result.optimization.ok()) {
    const auto& best = result.optimization.best();
    out["status"] = optimizer::ToString(best.stats.status);
    out["stop_reason"] = optimizer::ToString(best.stats.stop_reason);
    out["iterations"] = best.stats.iterations;
    out["evaluations"] = best.stats.evaluations;
    out["cost"] = optimizer::ToJson(best.stats.final);
    out["initial_cost"] = optimizer::ToJson(best.stats.initial);
    out["initial_guess"] = GuessToJson(result.guesses[result.optimization.best_index]);
    out["solution"] = GuessToJson(best.solution);
  } else if (!chosen.optimize) {
    out["status"] = result.ok ? "not_optimized" : "invalid_guess";
    if (!result.guesses.empty()) {
      out["initial_guess"] = GuessToJson(result.guesses.front());
      out["solution"] = GuessToJson(result.guesses.front());
    }
  } else {
    out["status"] = result.optimization.candidates.empty()
                        ? "no_candidates"
                        : optimizer::ToString(result.optimization.candidates.front().stats.status);
  }
  out["samples"] = SamplesToJson(result.trajectory, 0.1);
  out["optimizer"] = optimizer::ToJson(config);
  return out;
}

// One line: status, iterations, cost, times, and why a solution was rejected.
void PrintSolveSummary(const nlohmann::json& out, const PlanResult& result,
                       const sim::FlightConfig& acceptance, const sim::PlanVerdict& verdict) {
  std::cout << "solve " << out["problem_file"].get<std::string>() << " with "
            << out["initializer"].get<std::string>() << ": " << out["status"].get<std::string>();
  if (result.optimization.ok()) {
    std::cout << " (" << out["stop_reason"].get<std::string>() << "), iterations "
              << out["iterations"] << ", cost " << out["cost"]["total"].get<double>();
    if (result.attempts.size() > 1) std::cout << ", " << result.attempts.size() << " attempts";
  }
  std::cout << ", init " << result.init_wall_ms << " ms, opt " << result.opt_wall_ms
            << " ms, total " << result.total_wall_ms << " ms"
            << (result.used_fallback ? " (fell back to uniform)" : "");
  if (!verdict.accepted()) {
    std::cout << "; REJECTED: " << verdict.reject_reason;
    if (verdict.reject_reason == "map_clearance") {
      std::cout << " (clearance " << verdict.min_map_clearance_m << " m < "
                << acceptance.accept_min_clearance_m << " m on the solve's map)";
    } else if (verdict.reject_reason == "limits") {
      std::cout << " (peak speed " << verdict.max_speed_mps << " m/s)";
    }
  }
  std::cout << "\n";
}

// Solves, judges, records and prints; returns the exit code (0 only for an accepted solution).
int RunSolve(const SolveOptions& opt, const InitializerRegistry& registry) {
  const worlds::ProblemFile problem = worlds::LoadProblemFile(opt.problem_file);
  const optimizer::OptimizerConfig config = optimizer::OptimizerConfigFromJson(
      JsonObjectReader(problem.optimizer_overrides, problem.source, "optimizer"), {});
  worlds::CheckGuessDurations(problem, config.time_map.min_s, config.time_map.max_s);
  const SolveMap map = BuildSolveMap(problem);
  const Observation obs = ObservationOf(problem, map, opt.seed, config);
  ChosenInitializer chosen = ChooseInitializer(opt, problem, registry);
  const RetryPolicy retry = RetryOf(opt, problem);
  const Planner planner(chosen.name, std::move(chosen.initializer),
                        optimizer::MincoOptimizer(config), chosen.optimize, retry);
  const Deadline deadline =
      opt.init_budget_ms > 0 ? Deadline::InMs(opt.init_budget_ms) : Deadline::Never();
  const PlanResult result = planner.Plan(obs, deadline);
  // The flights' own check, on the solve's own map.
  sim::FlightConfig acceptance;
  acceptance.optimizer = config;
  acceptance.accept_min_clearance_m = opt.accept_min_clearance_m;
  acceptance.accept_max_speed_ratio = opt.accept_max_speed_ratio;
  const sim::PlanVerdict verdict = sim::JudgePlan(result, *map.map, acceptance);
  const nlohmann::json out =
      SolveRecord(opt, problem, map, chosen, config, retry, result, acceptance, verdict);
  if (!opt.output.empty()) WriteJsonFile(opt.output, out);
  if (opt.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    PrintSolveSummary(out, result, acceptance, verdict);
  }
  return out["ok"].get<bool>() ? 0 : 1;
}

}  // namespace

void AddSolveCommand(CLI::App* app, AppContext* context, int* exit_code) {
  auto opt = std::make_shared<SolveOptions>();
  auto* cmd = app->add_subcommand("solve", "Optimize one planning problem (warmstart.problem/1)");
  cmd->add_option("--problem", opt->problem_file, "problem file")->required();
  cmd->add_option("--initializer", opt->initializer,
                  "registered initializer (default: the problem's initial_guess, else uniform)");
  cmd->add_option("--params", opt->params, "initializer config as a JSON object");
  cmd->add_option("--seed", opt->seed, "seed for randomised initializers");
  cmd->add_option("--init-budget-ms", opt->init_budget_ms,
                  "initializer deadline in ms (0: none)");
  cmd->add_option("--accept-min-clearance", opt->accept_min_clearance_m,
                  "reject a solution whose clearance on the solve's map drops below this (m; the "
                  "flights' default)");
  cmd->add_option("--accept-max-speed-ratio", opt->accept_max_speed_ratio,
                  "reject a solution whose peak speed exceeds this times the optimizer's limit "
                  "(0: no such check)");
  cmd->add_option("--retry", opt->retry,
                  "the flights' retry protocol: paper, reference or off (default: the problem "
                  "file's \"retry\", else off)")
      ->check(CLI::IsMember({"paper", "reference", "off"}));
  cmd->add_flag("--json", opt->json, "print the warmstart.solve/1 JSON object");
  cmd->add_option("-o,--output", opt->output, "also write the JSON object to this file");
  cmd->callback([opt, context, exit_code] { *exit_code = RunSolve(*opt, context->registry); });
}

}  // namespace warmstart::apps
