#pragma once

// `warmstart solve`: what the solve command's parts share (solve_command.cc solves one problem
// with one initializer; solve_comparison.cc with several; solve_svg.cc draws them): the options,
// the problem's map and observation, the chosen initializers and one solve's outcome.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "planning/planner.h"
#include "planning/registry.h"
#include "sim/flight.h"
#include "sim/plan_verdict.h"
#include "worlds/problem_file.h"

namespace warmstart::apps {

struct SolveOptions {
  std::string problem_file;
  std::string initializer;  // one name, or several separated by commas
  bool all = false;         // --all: every registered initializer
  std::string params = "{}";
  std::string output;
  uint64_t seed = 0;
  double init_budget_ms = 0;
  double accept_min_clearance_m = sim::FlightConfig{}.accept_min_clearance_m;
  double accept_max_speed_ratio = 1.5;
  std::string retry;  // --retry: "paper", "reference" or "off"; empty: the problem's, else off
  bool json = false;
  std::string svg;       // --svg: the map, each guess and each solution
  bool history = false;  // --history: each solve's cost and gradient norm per iteration
};

// The map the planner sees: the true world rasterised ("known"), or an online map built from
// one depth view at the drone pose ("depth").
struct SolveMap {
  std::shared_ptr<const MapView> map;
  std::string policy = "known";
  DepthImage depth;
  nlohmann::json depth_map_info;  // null for known maps
};

// --initializer (with --params), else the problem's own initial guess, else uniform.
struct ChosenInitializer {
  std::string name;
  std::unique_ptr<Initializer> initializer;
  nlohmann::json config = nlohmann::json::object();
  bool optimize = true;  // false for NN-only planners (InitializerInfo::optimize_candidates)
};

// --params parsed: a JSON value, else an InputError naming --params.
nlohmann::json ParseParams(const SolveOptions& opt);

// The registered initializer `name` with `params`, or "initial_guess": the problem's own guess.
ChosenInitializer MakeChosen(const std::string& name, const nlohmann::json& params,
                             const std::string& params_source, const worlds::ProblemFile& problem,
                             const InitializerRegistry& registry);

// What every solve of one problem shares: the map, the observation, the optimizer and the check.
struct SolveSetup {
  worlds::ProblemFile problem;
  optimizer::OptimizerConfig config;
  SolveMap map;
  Observation obs;
  RetryPolicy retry;
  sim::FlightConfig acceptance;
};

// The map, observation, optimizer config, retry protocol and acceptance check of `problem`
// (read from opt.problem_file by `solve`, or made by the Python package), as `solve` uses them.
SolveSetup PrepareSolve(const SolveOptions& opt, worlds::ProblemFile problem);

// One initializer's solve of the problem.
struct SolveRun {
  std::string name;
  PlanResult result;
  sim::PlanVerdict verdict;
  nlohmann::json record;  // warmstart.solve/1
};

// Solves the problem of `s` with `chosen`, judges the plan and makes its warmstart.solve/1 record.
SolveRun SolveWith(const SolveOptions& opt, const SolveSetup& s, ChosenInitializer chosen);

}  // namespace warmstart::apps
