#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/world_source.h"
#include "common/error.h"
#include "sensors/depth_camera.h"
#include "sensors/depth_png.h"
#include "sensors/depth_preview.h"
#include "worlds/scene_generator.h"
#include "worlds/world_json.h"

namespace warmstart::apps {
namespace {

struct RenderOptions {
  std::string world_file, scene, output, preview;
  uint64_t seed = 0;
  std::vector<double> pose;
  bool json = false;
  int threads = 1;
  int width = 640, height = 480;
};

// Renders the depth image, writes --output and --preview, prints the statistics.
void RunRender(const RenderOptions& opt) {
  std::string source;
  const worlds::World world =
      LoadWorldOption(opt.world_file, opt.scene, opt.seed, "render", &source);
  sensors::CameraConfig config;
  config.num_threads = opt.threads;
  config.width_px = opt.width;
  config.height_px = opt.height;
  auto t0 = std::chrono::steady_clock::now();
  sensors::DepthCamera camera(world, config);
  auto t1 = std::chrono::steady_clock::now();
  Eigen::Isometry3d pose = sensors::PoseFromYaw(
      Eigen::Vector3d(opt.pose[0], opt.pose[1], opt.pose[2]), opt.pose[3]);
  DepthImage image = camera.Render(pose, 0.0);
  auto t2 = std::chrono::steady_clock::now();
  if (!opt.output.empty()) {
    sensors::WriteDepthPng(opt.output, image);
    std::cerr << "wrote " << opt.output << "\n";
  }
  if (!opt.preview.empty()) {
    sensors::WriteDepthPreviewPng(opt.preview,
                                  sensors::MakeDepthPreview(image, 0.0, config.max_range_m));
    std::cerr << "wrote " << opt.preview << " (depth 0 to " << config.max_range_m << " m)\n";
  }
  const double build_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double render_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  const double hit_fraction = sensors::HitFraction(image);
  if (opt.json) {
    nlohmann::json j = {{"world", source},
                        {"width_px", image.width()},
                        {"height_px", image.height()},
                        {"threads", opt.threads},
                        {"scene_build_time_ms", build_ms},
                        {"render_time_ms", render_ms},
                        {"hit_fraction", hit_fraction}};
    if (!opt.output.empty()) j["output"] = opt.output;
    if (!opt.preview.empty()) j["preview"] = opt.preview;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "rendered " << image.width() << "x" << image.height() << " in " << render_ms
              << " ms (scene build " << build_ms << " ms), hit fraction " << hit_fraction << "\n";
  }
}

}  // namespace

void AddRenderCommand(CLI::App* app, int* exit_code) {
  auto opt = std::make_shared<RenderOptions>();
  auto* cmd = app->add_subcommand("render", "Render one depth image of a world");
  auto* world_opt = cmd->add_option("--world", opt->world_file, "world file (warmstart.world/1)");
  auto* scene_opt = cmd->add_option("--scene", opt->scene, "generate this scene instead");
  world_opt->excludes(scene_opt);
  cmd->add_option("--seed", opt->seed, "seed for --scene");
  cmd->add_option("--pose", opt->pose, "body pose x,y,z,yaw (m, m, m, rad)")
      ->delimiter(',')
      ->expected(4)
      ->required();
  cmd->add_option("-o,--output", opt->output, "16-bit PNG to write (millimetres, 0 = no return)");
  cmd->add_option("--preview", opt->preview,
                  "also write an 8-bit colour PNG to look at: depth colour-mapped from 0 m "
                  "(yellow) to the camera's max range (purple), no return grey, with a scale bar");
  cmd->add_flag("--json", opt->json, "print the statistics as JSON");
  cmd->add_option("--threads", opt->threads, "ray-tracing threads");
  cmd->add_option("--width", opt->width, "image width (px)");
  cmd->add_option("--height", opt->height, "image height (px)");
  cmd->callback([opt, exit_code] {
    RunRender(*opt);
    *exit_code = 0;
  });
}

}  // namespace warmstart::apps
