#pragma once

// The "flights" experiment of a sweep: the world and flight config of each run, the up-front
// checks of every scene and planner, and the run function that flies one run with sim::Fly.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "benchmarks/sweep/sweep_config.h"
#include "benchmarks/sweep/sweep_runner.h"
#include "planning/registry.h"
#include "sim/flight_config.h"
#include "worlds/scene_generator.h"

namespace warmstart::sweep {

// The world of one run, made anew: the generator with the run's world seed, or the world file
// read (warmstart.world/1 JSON, or a .world / .sdf file imported with the scene's model_path;
// its import warnings are appended to `warnings` when that is not null).
worlds::World GenerateOrLoadWorld(const RunSpec& spec, const std::string& source,
                                  std::vector<std::string>* warnings = nullptr);

// The worlds of a sweep's world-file scenes, by scene label, loaded once.
using SceneWorlds = std::map<std::string, worlds::World>;

// Loads the world of every scene (generators for the first world seed), so that a bad scene
// fails before any run, and returns those of the world-file scenes: the runs take them from
// there, so a file is read (and an SDFormat world imported) once, never by two runs at a time.
// The import warnings of each world file go to stderr once, naming the file.
std::shared_ptr<const SceneWorlds> CheckSceneWorlds(const SweepConfig& config);

// The world of a run: a world-file scene's copied from `loaded`, else GenerateOrLoadWorld.
worlds::World LoadedOrGeneratedWorld(const RunSpec& spec, const std::string& source,
                                     const SceneWorlds& loaded);

// The flight config of a run: the sweep's config sections, then the planner's overrides.
sim::FlightConfig FlightConfigOfRun(const SweepConfig& config, const PlannerSpec& planner);

// Checks one planner entry: its initializer is registered, its overrides and params are valid;
// returns its flight config (FlightConfigOfRun), so that the runs need not resolve it again.
// Errors name the sweep file and the entry's key path ("planners[1].params.resolution").
sim::FlightConfig CheckPlanner(const SweepConfig& config, const InitializerRegistry& registry,
                               const PlannerSpec& planner);

// The flight config of each of a sweep's planners, by planner label (unique in a sweep).
using PlannerFlightConfigs = std::map<std::string, sim::FlightConfig>;

// CheckPlanner of every planner of the sweep, in order; their flight configs.
std::shared_ptr<const PlannerFlightConfigs> CheckPlanners(const SweepConfig& config,
                                                          const InitializerRegistry& registry);

// Checks every scene, planner and config section of the sweep up front (so that a typo fails
// before hours of flights, not in the middle), then returns the function that flies one run
// with sim::Fly and returns its warmstart.flight/1 record. The registry must outlive it.
RunFunction MakeFlightRunFunction(const SweepConfig& config, const InitializerRegistry& registry);

}  // namespace warmstart::sweep
