#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/commands.h"
#include "apps/solve.h"
#include "apps/solve_comparison.h"
#include "apps/solve_svg.h"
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
#include "sim/plan_verdict.h"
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

ChosenInitializer ChooseInitializer(const SolveOptions& opt, const worlds::ProblemFile& problem,
                                    const InitializerRegistry& registry) {
  std::string name = opt.initializer;
  if (name.empty()) name = problem.initial_guess ? "initial_guess" : "uniform";
  if (name == "initial_guess" && problem.initial_guess) {
    return MakeChosen(name, {}, "--params", problem, registry);
  }
  return MakeChosen(name, ParseParams(opt), "--params", problem, registry);
}

// Each candidate's optimizer stats with its initial guess and solution.
nlohmann::json CandidatesToJson(const PlanResult& result) {
  nlohmann::json candidates = nlohmann::json::array();
  for (size_t i = 0; i < result.optimization.candidates.size(); ++i) {
    const auto& c = result.optimization.candidates[i];
    nlohmann::json entry = optimizer::ToJson(c.stats);
    entry["initial_guess"] = GuessToJson(result.guesses[i]);
    if (c.stats.ok()) entry["solution"] = GuessToJson(c.solution);
    candidates.push_back(entry);
  }
  return candidates;
}

// Each attempt of the retry protocol.
nlohmann::json AttemptsToJson(const PlanResult& result) {
  nlohmann::json attempts = nlohmann::json::array();
  for (const AttemptStats& a : result.attempts) {
    attempts.push_back({{"iterations", a.iterations},
                        {"evaluations", a.evaluations},
                        {"stop_reason", a.stop_reason},
                        {"collision_cost", FiniteOrNull(a.collision_cost)}});
  }
  return attempts;
}

// The kept solve: its status, stop reason, iterations, costs, initial guess and solution.
void AddKeptSolveFields(const PlanResult& result, const ChosenInitializer& chosen,
                        nlohmann::json* record) {
  nlohmann::json& out = *record;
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
  out["candidates"] = CandidatesToJson(result);
  out["best_candidate"] = result.optimization.best_index;
  out["retry"] = WriteJson(planner_retry);
  out["attempts"] = AttemptsToJson(result);
  out["kept_attempt"] = result.kept_attempt;
  AddKeptSolveFields(result, chosen, &out);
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

nlohmann::json HistoryToJson(const optimizer::IterationHistory& history) {
  std::vector<int> iteration(history.cost.size());
  for (size_t i = 0; i < iteration.size(); ++i) iteration[i] = static_cast<int>(i);
  return {
      {"iteration", iteration}, {"cost", history.cost}, {"gradient_norm", history.gradient_norm}};
}

// Solves, judges, records and prints. One initializer: the exit code is 0 only for an accepted
// solution. Several (RunSolveComparison): 0 when every one of them ran.
int RunSolve(const SolveOptions& opt, const InitializerRegistry& registry) {
  if (opt.all && !opt.initializer.empty()) {
    throw InputError("--all: give either --all or --initializer, not both");
  }
  const bool several = opt.all || opt.initializer.find(',') != std::string::npos;
  const SolveSetup setup = PrepareSolve(opt, worlds::LoadProblemFile(opt.problem_file));
  if (several) return RunSolveComparison(opt, setup, registry);
  const SolveRun run = SolveWith(opt, setup, ChooseInitializer(opt, setup.problem, registry));
  if (!opt.output.empty()) {
    WriteJsonFile(opt.output, run.record);
    std::cerr << "wrote " << opt.output << "\n";
  }
  if (!opt.svg.empty()) WriteSolveSvg(opt.svg, setup, {run});
  if (opt.json) {
    std::cout << run.record.dump(2) << "\n";
  } else {
    PrintSolveSummary(run.record, run.result, setup.acceptance, run.verdict);
  }
  return run.record["ok"].get<bool>() ? 0 : 1;
}

}  // namespace

nlohmann::json ParseParams(const SolveOptions& opt) {
  try {
    return nlohmann::json::parse(opt.params);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("--params: expected a JSON object: ") + e.what());
  }
}

SolveSetup PrepareSolve(const SolveOptions& opt, worlds::ProblemFile problem) {
  SolveSetup s;
  s.problem = std::move(problem);
  s.config = optimizer::OptimizerConfigFromJson(
      JsonObjectReader(s.problem.optimizer_overrides, s.problem.source, "optimizer"), {});
  worlds::CheckGuessDurations(s.problem, s.config.time_map.min_s, s.config.time_map.max_s);
  s.map = BuildSolveMap(s.problem);
  s.obs = ObservationOf(s.problem, s.map, opt.seed, s.config);
  s.retry = RetryOf(opt, s.problem);
  // The flights' own check, on the solve's own map.
  s.acceptance.optimizer = s.config;
  s.acceptance.accept_min_clearance_m = opt.accept_min_clearance_m;
  s.acceptance.accept_max_speed_ratio = opt.accept_max_speed_ratio;
  return s;
}

// The registered initializer `name` with `params`, or "initial_guess": the problem's own guess.
ChosenInitializer MakeChosen(const std::string& name, const nlohmann::json& params,
                             const std::string& params_source, const worlds::ProblemFile& problem,
                             const InitializerRegistry& registry) {
  ChosenInitializer chosen;
  chosen.name = name;
  if (name == "initial_guess" && problem.initial_guess && !registry.Contains(name)) {
    chosen.initializer = std::make_unique<GivenGuessInitializer>(*problem.initial_guess);
    return chosen;
  }
  chosen.initializer = registry.Make(name, params, params_source);
  chosen.optimize = registry.Info(name).optimize_candidates;
  chosen.config = params;
  return chosen;
}

SolveRun SolveWith(const SolveOptions& opt, const SolveSetup& s, ChosenInitializer chosen) {
  optimizer::MincoOptimizer minco(s.config);
  minco.RecordHistory(opt.history);
  const Planner planner(chosen.name, std::move(chosen.initializer), std::move(minco),
                        chosen.optimize, s.retry);
  const Deadline deadline =
      opt.init_budget_ms > 0 ? Deadline::InMs(opt.init_budget_ms) : Deadline::Never();
  SolveRun run;
  run.name = chosen.name;
  run.result = planner.Plan(s.obs, deadline);
  run.verdict = sim::JudgePlan(run.result, *s.map.map, s.acceptance);
  run.record = SolveRecord(opt, s.problem, s.map, chosen, s.config, s.retry, run.result,
                           s.acceptance, run.verdict);
  if (opt.history) {
    // The kept solve's history beside its iterations, and each candidate's in its entry.
    const auto& candidates = run.result.optimization.candidates;
    for (size_t i = 0; i < candidates.size(); ++i) {
      run.record["candidates"][i]["history"] = HistoryToJson(candidates[i].stats.history);
    }
    if (run.result.optimization.ok()) {
      run.record["history"] = HistoryToJson(run.result.optimization.best().stats.history);
    }
  }
  return run;
}


void AddSolveCommand(CLI::App* app, AppContext* context, int* exit_code) {
  auto opt = std::make_shared<SolveOptions>();
  auto* cmd = app->add_subcommand("solve", "Optimize one planning problem (warmstart.problem/1)");
  cmd->add_option("--problem", opt->problem_file, "problem file")->required();
  cmd->add_option("--initializer", opt->initializer,
                  "registered initializer (default: the problem's initial_guess, else uniform); "
                  "several, separated by commas, are compared in one table");
  cmd->add_flag("--all", opt->all,
                "compare every registered initializer (plugins included), skipping those that "
                "cannot run here");
  cmd->add_option("--params", opt->params,
                  "initializer config as a JSON object (several initializers: an object keyed by "
                  "initializer name)");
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
  cmd->add_flag("--json", opt->json,
                "print the warmstart.solve/1 JSON object (several initializers: one "
                "warmstart.solve-comparison/1 object)");
  cmd->add_option("-o,--output", opt->output, "also write the JSON object to this file");
  cmd->add_option("--svg", opt->svg,
                  "write a top view: the map, each initial guess (dashed) and solution (solid)");
  cmd->add_flag("--history", opt->history,
                "record each solve's cost and gradient norm per iteration in the JSON");
  cmd->callback([opt, context, exit_code] { *exit_code = RunSolve(*opt, context->registry); });
}

}  // namespace warmstart::apps
