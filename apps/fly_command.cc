#include <fstream>
#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/world_source.h"
#include "common/error.h"
#include "common/json_reader.h"
#include "sim/flight.h"
#include "sim/flight_record.h"
#include "sim/flight_svg.h"
#include "worlds/scene_generator.h"
#include "worlds/world_json.h"

namespace warmstart::apps {

namespace {

struct FlyOptions {
  std::string scene, world_file, initializer = "uniform", params = "{}", config_file;
  std::string trace_file, svg_file, output, profile;
  uint64_t seed = 0, run_seed = 0;
  std::vector<std::string> sets;
  bool json = false;
};

// The world of --world or --scene, named in `info`.
worlds::World FlightWorld(const FlyOptions& opt, sim::FlightInfo* info) {
  if (!opt.world_file.empty()) {
    info->scene = opt.world_file;
    return LoadWorldFileWithWarnings(opt.world_file);
  }
  if (!opt.scene.empty()) {
    info->scene = opt.scene;
    info->world_seed = opt.seed;
    return worlds::GenerateScene(opt.scene, opt.seed);
  }
  throw InputError("fly: give --scene NAME [--seed N] or --world FILE");
}

// --profile, then --config, then the --set overrides.
sim::FlightConfig FlightConfigOf(const FlyOptions& opt) {
  sim::FlightConfig config;
  if (!opt.profile.empty()) {
    config = sim::FlightConfigFromJson({{"flight", {{"profile", opt.profile}}}}, "--profile");
  }
  if (!opt.config_file.empty()) {
    config = sim::FlightConfigFromJson(ReadJsonFile(opt.config_file), opt.config_file, config);
  }
  sim::ApplyOverrides(opt.sets, &config);
  return config;
}

// Flies once, writes --output, --trace and --svg, prints the record (--json) or a summary; the
// exit code is 0 for a successful flight.
int RunFly(const FlyOptions& opt, const InitializerRegistry& registry) {
  sim::FlightInfo info;
  const worlds::World world = FlightWorld(opt, &info);
  const sim::FlightConfig config = FlightConfigOf(opt);
  try {
    info.planner_params = nlohmann::json::parse(opt.params);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("--params: expected a JSON object: ") + e.what());
  }
  info.planner = opt.initializer;
  info.run_seed = opt.run_seed;

  const bool want_trace = !opt.trace_file.empty() || !opt.svg_file.empty();
  sim::FlightTrace trace;
  const sim::FlightResult result =
      sim::Fly(world, registry, info, config, want_trace ? &trace : nullptr);
  const nlohmann::json record = sim::FlightRecordToJson(result, info, config);
  if (!opt.output.empty()) {
    WriteJsonFile(opt.output, record);
    std::cerr << "wrote " << opt.output << "\n";
  }
  if (!opt.trace_file.empty()) {
    WriteJsonFile(opt.trace_file, sim::TraceToJson(trace, world, info));
    std::cerr << "wrote " << opt.trace_file << "\n";
  }
  if (!opt.svg_file.empty()) {
    std::ofstream out(opt.svg_file);
    out << sim::FlightSvg(world, trace, info);
    out.close();
    if (!out) throw InputError(opt.svg_file + ": cannot write file");
    std::cerr << "wrote " << opt.svg_file << "\n";
  }
  if (opt.json) {
    std::cout << record.dump() << "\n";
  } else {
    std::cout << sim::FlightSummary(result, info) << "\n";
  }
  return result.success ? 0 : 1;
}

}  // namespace

void AddFlyCommand(CLI::App* app, AppContext* context, int* exit_code) {
  auto opt = std::make_shared<FlyOptions>();
  auto* cmd = app->add_subcommand(
      "fly", "Fly once through a world with online replanning; prints the flight record");
  auto* scene_opt =
      cmd->add_option("--scene", opt->scene, "generate this scene (see `world list`)");
  auto* world_opt = cmd->add_option("--world", opt->world_file, "world file (warmstart.world/1)");
  world_opt->excludes(scene_opt);
  cmd->add_option("--seed", opt->seed, "seed for --scene");
  cmd->add_option("--initializer", opt->initializer, "registered initializer (default uniform)");
  cmd->add_option("--params", opt->params, "initializer config as a JSON object");
  cmd->add_option("--run-seed", opt->run_seed,
                  "seed of the flight's random streams (initializers, noise)");
  cmd->add_option("--config", opt->config_file,
                  "flight config JSON (sections flight, vehicle, controller, iris, px4, wind, "
                  "camera, map, optimizer)");
  cmd->add_option("--profile", opt->profile,
                  "flight profile (none | paper-faithful), applied before --config and --set, "
                  "whose keys override it");
  cmd->add_option("--set", opt->sets, "override a config key: section.key=value (repeatable)");
  cmd->add_option("--trace", opt->trace_file,
                  "write sampled states, planned trajectories and initial guesses here");
  cmd->add_option("--svg", opt->svg_file, "write a top view of the flight here");
  cmd->add_option("-o,--output", opt->output, "also write the flight record to this file");
  cmd->add_flag("--json", opt->json, "print the warmstart.flight/1 record");
  cmd->callback(
      [opt, context, exit_code] { *exit_code = RunFly(*opt, context->registry); });
}

}  // namespace warmstart::apps
