#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/world_source.h"
#include "common/error.h"
#include "common/json_reader.h"
#include "mapping/esdf.h"
#include "mapping/map_io.h"
#include "mapping/mapping_config.h"
#include "mapping/occupancy_map.h"
#include "sensors/depth_camera.h"
#include "sensors/view_integration.h"
#include "worlds/scene_generator.h"
#include "worlds/world_json.h"

namespace warmstart::apps {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The mapping config: defaults, then the --mapping file, then each --set KEY=VALUE (VALUE is
// JSON, or a plain string such as `occupied`).
mapping::MappingConfig ResolveMappingConfig(const std::string& file,
                                            const std::vector<std::string>& sets) {
  mapping::MappingConfig config;
  if (!file.empty()) config = mapping::MappingConfigFromJson(ReadJsonFile(file), file);
  for (const std::string& set : sets) {
    std::string key;
    const nlohmann::json patch = KeyValuePatch(set, "--set", 1, "key", "", &key);
    ApplyJson(patch, "--set", &config);
  }
  try {
    config.Validate();
  } catch (const InputError& e) {
    throw InputError("--set: " + std::string(e.what()));
  }
  return config;
}

struct MapOptions {
  std::string world_file, scene, poses_file, output, mapping_file;
  std::vector<std::string> sets;
  uint64_t seed = 0;
  int threads = 1;
  double png_z_m = 2.0;
  bool json = false;
};

// The frames rendered at every pose and integrated, with the times they took.
struct BuiltMap {
  std::shared_ptr<const mapping::EsdfSnapshot> snapshot;
  double build_ms = 0, render_ms = 0, integrate_ms = 0;
};

BuiltMap BuildMap(const worlds::World& world, const std::vector<Eigen::Isometry3d>& poses,
                  const mapping::MappingConfig& config, int threads) {
  using Clock = std::chrono::steady_clock;
  BuiltMap out;
  sensors::CameraConfig camera_config;
  camera_config.num_threads = threads;
  const auto t0 = Clock::now();
  const sensors::DepthCamera camera(world, camera_config);
  out.build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  mapping::OccupancyMap map(config);
  for (size_t i = 0; i < poses.size(); ++i) {
    const sensors::IntegratedView view =
        sensors::RenderAndIntegrate(camera, poses[i], static_cast<double>(i), &map);
    out.render_ms += view.render_ms;
    out.integrate_ms += view.integrate_ms;
  }
  out.snapshot = map.Snapshot();
  return out;
}

// Writes the map as warmstart.map/1 JSON, or as occupancy and ESDF PNGs; returns the paths.
std::vector<std::string> WriteMap(const mapping::EsdfSnapshot& snapshot, const MapOptions& opt) {
  if (EndsWith(opt.output, ".json")) {
    mapping::WriteJson(snapshot, opt.output);
    return {opt.output};
  }
  mapping::PngOptions png;
  png.z_m = opt.png_z_m;
  mapping::WritePng(snapshot, opt.output, png);
  png.layer = mapping::PngLayer::kEsdf;
  const std::string esdf_path =
      opt.output.substr(0, opt.output.size() - std::string(".png").size()) + "-esdf.png";
  mapping::WritePng(snapshot, esdf_path, png);
  return {opt.output, esdf_path};
}

void RunMap(const MapOptions& opt) {
  if (!EndsWith(opt.output, ".json") && !EndsWith(opt.output, ".png")) {
    throw InputError("--output: expected a file name ending in .json or .png, got \"" +
                     opt.output + "\"");
  }
  std::string source;
  const worlds::World world = LoadWorldOption(opt.world_file, opt.scene, opt.seed, "map", &source);
  const std::vector<Eigen::Isometry3d> poses = sensors::LoadPoses(opt.poses_file);
  if (poses.empty()) throw InputError(opt.poses_file + ": expected at least one pose, got []");
  const mapping::MappingConfig config = ResolveMappingConfig(opt.mapping_file, opt.sets);
  const BuiltMap built = BuildMap(world, poses, config, opt.threads);
  const mapping::EsdfSnapshot& snapshot = *built.snapshot;
  const mapping::CellCounts counts = mapping::CountCells(snapshot);
  const std::vector<std::string> written = WriteMap(snapshot, opt);

  const Eigen::Vector3i size = snapshot.geometry().size_cells;
  if (opt.json) {
    const nlohmann::json j = {{"world", source},
                              {"frames", snapshot.frames_integrated()},
                              {"layout", std::string(mapping::MapLayoutName(config.layout))},
                              {"resolution_m", config.resolution_m},
                              {"size_cells", {size.x(), size.y(), size.z()}},
                              {"unknown_policy", std::string(snapshot.unknown_policy_name())},
                              {"occupied_cells", counts.occupied},
                              {"free_cells", counts.free},
                              {"unknown_cells", counts.unknown},
                              {"scene_build_time_ms", built.build_ms},
                              {"render_time_ms", built.render_ms},
                              {"integrate_time_ms", built.integrate_ms},
                              {"output", written}};
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << "mapped " << snapshot.frames_integrated() << " frames of " << source << " into "
            << size.x() << "x" << size.y() << "x" << size.z() << " cells ("
            << mapping::MapLayoutName(config.layout) << ", " << config.resolution_m
            << " m, unknown " << snapshot.unknown_policy_name() << "): occupied "
            << counts.occupied << ", free " << counts.free << ", unknown " << counts.unknown
            << "; render " << built.render_ms << " ms, integrate " << built.integrate_ms << " ms ("
            << built.integrate_ms / static_cast<double>(poses.size()) << " ms/frame)\n";
  for (const auto& path : written) std::cerr << "wrote " << path << "\n";
}

}  // namespace

void AddMapCommand(CLI::App* app, int* exit_code) {
  auto opt = std::make_shared<MapOptions>();
  auto* cmd = app->add_subcommand(
      "map", "Build an occupancy map and ESDF from depth images rendered at a list of poses");
  auto* world_opt = cmd->add_option("--world", opt->world_file, "world file (warmstart.world/1)");
  auto* scene_opt = cmd->add_option("--scene", opt->scene, "generate this scene instead");
  world_opt->excludes(scene_opt);
  cmd->add_option("--seed", opt->seed, "seed for --scene");
  cmd->add_option("--poses", opt->poses_file,
                  "JSON array of body poses: {\"position\": [x, y, z], \"yaw_rad\": r} or "
                  "[x, y, z, yaw]")
      ->required();
  cmd->add_option("-o,--output", opt->output,
                  "map to write: .json (warmstart.map/1) or .png (occupancy; the ESDF goes to "
                  "<name>-esdf.png)")
      ->required();
  cmd->add_option("--mapping", opt->mapping_file, "mapping config (JSON object of MappingConfig)");
  cmd->add_option("--set", opt->sets, "override one mapping config key: KEY=VALUE (repeatable)");
  cmd->add_option("--threads", opt->threads, "ray-tracing threads");
  cmd->add_option("--png-z", opt->png_z_m, "3d maps: height (m) of the layer drawn in a .png");
  cmd->add_flag("--json", opt->json, "print the statistics as JSON");
  cmd->callback([opt, exit_code] {
    RunMap(*opt);
    *exit_code = 0;
  });
}

}  // namespace warmstart::apps
