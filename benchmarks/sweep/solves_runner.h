#pragma once

// The "solves" experiment of a sweep: every planner solves the replanning problems recorded
// from one source flight (details below).

#include "benchmarks/sweep/sweep_config.h"
#include "benchmarks/sweep/sweep_runner.h"
#include "planning/registry.h"

namespace warmstart::sweep {

inline constexpr char kSolvesSchema[] = "warmstart.solves/1";

// The "solves" experiment: the replanning problems of one recorded flight, each solved once by
// the run's planner.
//
// For each run (scene, world seed, run seed, planner) the source flight is flown with
// config.solves.source_planner (the same flight for every planner of the sweep: it depends on
// the scene, seeds and the sweep's config sections only), and at every replan the observation
// is kept: depth image, pose, body velocity, start and target states, a copy of the online map,
// the previous trajectory. Then the run's planner solves every kept problem, in order, with the
// same observation, and the warmstart.solves/1 record lists per problem: iterations,
// evaluations, initializer / optimizer / total time (wall and thread-CPU ms), final cost terms,
// status, the map clearance of the result, the signed lateral offset of the guess and of the
// result from the start-target line (m, positive = left of the direction of travel), and the
// result sampled at 11 evenly spaced times. `fingerprint` identifies a problem across planners
// (a hash of start and target), so reports can pair them and check that they were the same.
//
// Checks the planners and config sections up front, like MakeFlightRunFunction.
RunFunction MakeSolvesRunFunction(const SweepConfig& config, const InitializerRegistry& registry);

// A copy of `record` without the fields that depend on the wall clock or the machine (every
// "*_ms" field, and the timing protocol's fault and context-switch counts): what must match
// between two runs of the same solves sweep.
nlohmann::json SolvesWithoutTimings(const nlohmann::json& record);

}  // namespace warmstart::sweep
