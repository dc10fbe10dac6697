#include "benchmarks/sweep/flight_runner.h"

#include <iostream>

#include "common/config_archive.h"
#include "common/error.h"
#include "sim/flight.h"
#include "sim/flight_config.h"
#include "sim/flight_record.h"
#include "worlds/world_file.h"

namespace warmstart::sweep {

namespace {

// The key path of `key` in the planner entry (the entry's own path is empty for a PlannerSpec
// not read by SweepConfigFromJson).
std::string EntryKey(const PlannerSpec& planner, const std::string& key) {
  return planner.path.empty() ? key : planner.path + "." + key;
}

}  // namespace

sim::FlightConfig FlightConfigOfRun(const SweepConfig& config, const PlannerSpec& planner) {
  const nlohmann::json sweep_sections = {
      {"flight", config.flight}, {"optimizer", config.optimizer}, {"map", config.map}};
  const sim::FlightConfig base = sim::FlightConfigFromJson(sweep_sections, config.source);
  return sim::FlightConfigFromJson(planner.overrides, config.source, base,
                                   EntryKey(planner, "overrides"));
}

sim::FlightConfig CheckPlanner(const SweepConfig& config, const InitializerRegistry& registry,
                               const PlannerSpec& planner) {
  if (!registry.Contains(planner.initializer)) {
    throw InputError(config.source + ": " + EntryKey(planner, "initializer") + ": " +
                     registry.UnknownName(planner.initializer));
  }
  const sim::FlightConfig flight = FlightConfigOfRun(config, planner);
  sim::MakeFlightPlanner(registry, planner.initializer, planner.params, flight, config.source,
                         EntryKey(planner, "params"));
  return flight;
}

std::shared_ptr<const PlannerFlightConfigs> CheckPlanners(const SweepConfig& config,
                                                          const InitializerRegistry& registry) {
  auto flights = std::make_shared<PlannerFlightConfigs>();
  for (const auto& planner : config.planners) {
    flights->emplace(planner.label, CheckPlanner(config, registry, planner));
  }
  return flights;
}

worlds::World GenerateOrLoadWorld(const RunSpec& spec, const std::string& source,
                                  std::vector<std::string>* warnings) {
  if (!spec.scene.world_file.empty()) {
    worlds::SdfImportOptions options;
    options.model_paths = spec.scene.model_path;
    return worlds::LoadWorldFile(spec.scene.world_file, options, warnings);
  }
  const std::string& path = spec.scene.path;
  if (!worlds::IsSceneName(spec.scene.generator)) {
    throw InputError(source + ": " + (path.empty() ? "" : path + ".scene: ") +
                     worlds::UnknownScene(spec.scene.generator));
  }
  worlds::SceneOverrides overrides;
  ApplyJson(spec.scene.overrides, source, &overrides,
            (path.empty() ? "scenes." + spec.scene.label : path) + ".overrides");
  return worlds::GenerateScene(spec.scene.generator, spec.world_seed, overrides);
}

std::shared_ptr<const SceneWorlds> CheckSceneWorlds(const SweepConfig& config) {
  auto loaded = std::make_shared<SceneWorlds>();
  for (const auto& scene : config.scenes) {
    RunSpec probe;
    probe.scene = scene;
    probe.world_seed = config.world_seeds.front();
    std::vector<std::string> warnings;
    worlds::World world = GenerateOrLoadWorld(probe, config.source, &warnings);
    for (const auto& w : warnings) {
      std::cerr << "warning: " << scene.world_file << ": " << w << "\n";
    }
    if (!scene.world_file.empty()) loaded->emplace(scene.label, std::move(world));
  }
  return loaded;
}

worlds::World LoadedOrGeneratedWorld(const RunSpec& spec, const std::string& source,
                                     const SceneWorlds& loaded) {
  if (!spec.scene.world_file.empty()) {
    auto it = loaded.find(spec.scene.label);
    if (it != loaded.end()) return it->second;
  }
  return GenerateOrLoadWorld(spec, source);
}

RunFunction MakeFlightRunFunction(const SweepConfig& config, const InitializerRegistry& registry) {
  if (config.experiment == "solves") {
    throw InputError(config.source + ": experiment: \"solves\" runs with MakeSolvesRunFunction");
  }
  // Validate everything once: worlds of the first seed, configs and planners of every entry.
  const std::shared_ptr<const SceneWorlds> loaded = CheckSceneWorlds(config);
  const std::shared_ptr<const PlannerFlightConfigs> flights = CheckPlanners(config, registry);
  return [&config, &registry, loaded, flights](const RunSpec& spec) {
    const worlds::World world = LoadedOrGeneratedWorld(spec, config.source, *loaded);
    const sim::FlightConfig& flight = flights->at(spec.planner.label);
    sim::FlightInfo info;
    info.scene = spec.scene.label;
    info.world_seed = spec.world_seed;
    info.run_seed = spec.run_seed;
    info.planner = spec.planner.initializer;
    info.planner_params = spec.planner.params;
    const sim::FlightResult result = sim::Fly(world, registry, info, flight);
    return sim::FlightRecordToJson(result, info, flight);
  };
}

}  // namespace warmstart::sweep
