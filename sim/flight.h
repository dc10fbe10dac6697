#pragma once

// One simulated flight with online replanning (the paper's framework, see docs/sim.md):
//
//   sim clock, fixed dynamics step (RK4); set-points to the tracking controller at
//   control_rate_hz; a depth frame rendered from the TRUE world at camera_rate_hz and integrated
//   into the online map; every replan_interval_s at t_x: S_init = reference(t_x + dT_f), the local
//   target, an Observation (latest depth image, estimated pose and body velocity, map snapshot,
//   previous trajectory), Planner::Plan, and a splice that makes the new trajectory the
//   reference from t_x + dT_f on, or from t_x + latency when the plan came late.
//
// The first plan: the reference is a hover at the start; the first replan runs at t = 0 like
// every other one, with S_init = the hover reference at t = dT_f, so the vehicle hovers for
// dT_f before it moves (no special case for the first plan).
//
// Success: within goal_tolerance_m of the goal (horizontally) without a collision. Failures:
// collision (sphere of vehicle_radius_m against the true world, every step, or below the
// ground plane), timeout, planner_failure (planner_failure_limit consecutive failed replans),
// error (an exception inside the flight; its message is recorded).
//
// The plan acceptance rule: sim/plan_verdict.h. What a flight leaves behind: sim/flight_record.h
// (record, summary, trace) and sim/flight_svg.h (top view).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <map>
#include <string>
#include <vector>

#include "optimizer/cost.h"
#include "planning/planner.h"
#include "planning/registry.h"
#include "sim/flight_config.h"
#include "sim/local_target.h"
#include "worlds/world.h"

namespace warmstart::sim {

enum class FailureReason { kNone, kCollision, kTimeout, kPlannerFailure, kError };
// "", "collision", "timeout", "planner_failure", "error".
const char* ToString(FailureReason reason);

// What one replanning cycle did.
struct ReplanRecord {
  int index = 0;
  double sim_time_s = 0;    // t_x
  State start;              // S_init
  LocalTarget target;       // S_target and how it was chosen
  std::string initializer;  // the planner's name
  std::string init_status;  // InitStatus
  std::string init_message;
  int candidates = 0;        // guesses optimized
  int attempts = 0;          // solves made (retry protocol); 0 when the planner does not optimize
  int iterations = 0;        // L-BFGS iterations of the chosen candidate, summed over attempts
  int total_iterations = 0;  // over all candidates and attempts
  int evaluations = 0;       // cost evaluations over all candidates and attempts
  double init_wall_ms = 0, init_cpu_ms = 0;
  double opt_wall_ms = 0, opt_cpu_ms = 0;
  double total_wall_ms = 0, total_cpu_ms = 0;
  optimizer::CostTerms cost;       // of the chosen candidate (zero when none)
  std::string status;              // SolveStatus of the chosen candidate, or "no_trajectory"
  std::string stop_reason;         // optimizer::StopReason of the chosen candidate (else the
                                   // first candidate's); empty when nothing was optimized
  bool fell_back = false;          // the planner replaced a failed initializer by uniform
  bool accepted = false;           // spliced into the reference
  std::string reject_reason;       // "", "planner_failed", "non_finite", "map_clearance"
  double min_map_clearance_m = 0;  // along the planned trajectory (map, not the true world)
  double latency_s = 0;            // when the plan became usable, after t_x
  double activation_s = 0;         // sim time it took over (accepted plans)
  bool late_splice = false;        // latency > dT_f
  double jump_position_m = 0;      // |reference jump| at the splice (0 for a C2 splice)
  double jump_velocity_mps = 0;
  double jump_acceleration_mps2 = 0;
};

struct LateSplice {
  int replan_index = 0;
  double sim_time_s = 0;  // t_x
  double latency_s = 0;
  double activation_s = 0;     // t_x + latency
  double jump_position_m = 0;  // |new reference - old reference| at activation
  double jump_velocity_mps = 0;
};

// Wall-clock milliseconds spent per part of the simulation.
struct TimingBreakdown {
  double setup_ms = 0;     // collision world, ray-tracing scene, map allocation
  double dynamics_ms = 0;  // controller and RK4 steps
  double rendering_ms = 0;
  double mapping_ms = 0;
  double mapping_raycast_ms = 0, mapping_esdf_ms = 0, mapping_publish_ms = 0;  // its parts
  double planning_ms = 0;  // Planner::Plan, target selection, plan checks
  double checks_ms = 0;    // collision checks and metric sampling
  double total_ms = 0;
};

struct FlightResult {
  bool success = false;
  FailureReason failure = FailureReason::kNone;
  std::string message;                // details of the failure (the exception for kError)
  double flight_time_s = 0;           // sim time at the end
  double path_length_m = 0;           // of the flown path sampled every sample_interval_s
  double trajectory_cost = 0;         // flight-quality metric "reference" (the reference code's
                                      // analysis: every 0.1 s, clearance penalty weighted 100)
  double trajectory_cost_paper_text = 0;  // metric "paper-text": every 0.5 s, equal weights
  double cost_speed_penalty = 0;      // its speed term
  double cost_clearance_penalty = 0;  // its weighted clearance term
  double min_clearance_m = 0;         // smallest true clearance of the vehicle centre
  int replans = 0;
  int failed_replans = 0;
  double mean_replan_time_ms = 0, median_replan_time_ms = 0;  // wall, total planner time
  double mean_replan_cpu_ms = 0, median_replan_cpu_ms = 0;
  double mean_iterations = 0, median_iterations = 0;   // chosen candidate, summed over attempts
  double mean_total_iterations = 0;                    // all candidates and attempts
  double mean_evaluations = 0;                         // all candidates and attempts
  double mean_attempts = 0;                            // solves per replan (retry protocol)
  int retried_replans = 0;                             // replans that needed more than one solve
  std::map<std::string, int> stop_reasons;             // replans per stop reason of the kept solve
  double mean_init_time_ms = 0, mean_opt_time_ms = 0;  // wall, per replan
  // Optimizer wall time over all replans divided by all iterations / evaluations (NaN: none).
  double opt_time_per_iteration_ms = 0, opt_time_per_evaluation_ms = 0;
  double tracking_rmse_position_m = 0;
  double tracking_rmse_velocity_mps = 0;
  std::vector<LateSplice> late_splices;
  TimingBreakdown timing;
  // InitializerInfo::time_includes of the planner's initializer (Fly sets it; empty: none).
  std::string init_time_includes;
  Eigen::Vector3d final_position_m = Eigen::Vector3d::Zero();
  std::vector<ReplanRecord> replan_log;
};

// Identification of a flight, copied into its record.
struct FlightInfo {
  std::string scene;  // scene name or world file
  uint64_t world_seed = 0;
  uint64_t run_seed = 0;  // seeds initializers, estimate noise and depth noise
  std::string planner;    // initializer name
  nlohmann::json planner_params = nlohmann::json::object();
};

// Optional detail for plots: sampled states, every planned trajectory, every initial guess.
struct FlightTrace {
  struct Sample {
    double t_s = 0;
    Eigen::Vector3d position_m, velocity_mps, desired_position_m, desired_velocity_mps;
    double yaw_rad = 0;
  };
  struct Plan {
    int replan_index = 0;
    double sim_time_s = 0, origin_s = 0;
    bool accepted = false;
    std::vector<Eigen::Vector3d> trajectory;            // sampled every sample_interval_s
    std::vector<std::vector<Eigen::Vector3d>> guesses;  // each initial guess, sampled
  };
  std::vector<Sample> samples;
  std::vector<Plan> plans;
};

// Flies `planner` through `world`. Never throws: an exception becomes failure kError. The
// planner's optimizer (its config sets v_max and the time bounds) is the one used; pass a planner
// built from config.optimizer (MakeFlightPlanner) for a record whose config is what ran.
//
// `on_replan`, when set, is called after every replan with the observation the planner saw and
// its result (dataset recording of expert flights uses it).
using ReplanCallback = std::function<void(const Observation& obs, const PlanResult& plan)>;
FlightResult RunFlight(const worlds::World& world, const Planner& planner,
                       const FlightConfig& config, uint64_t run_seed, FlightTrace* trace = nullptr,
                       const ReplanCallback& on_replan = {});

// The planner a flight uses: the named initializer with `params`, and config.optimizer. Errors
// in `params` name `source` and `params_path` (InitializerRegistry::Make).
Planner MakeFlightPlanner(const InitializerRegistry& registry, const std::string& initializer,
                          const nlohmann::json& params, const FlightConfig& config,
                          const std::string& source = "--params",
                          const std::string& params_path = "");

// Builds the planner and flies; an error building the planner (bad params) is an InputError,
// thrown before the flight.
FlightResult Fly(const worlds::World& world, const InitializerRegistry& registry,
                 const FlightInfo& info, const FlightConfig& config, FlightTrace* trace = nullptr,
                 const ReplanCallback& on_replan = {});

}  // namespace warmstart::sim
