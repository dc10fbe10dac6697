#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "common/json_reader.h"
#include "worlds/scene_generator.h"
#include "worlds/sdf_import.h"
#include "worlds/top_view_svg.h"
#include "worlds/world_json.h"

namespace warmstart::apps {
namespace {

void WriteWorld(const worlds::World& world, const std::string& output) {
  if (output.empty()) {
    std::cout << worlds::WorldToJson(world).dump(2) << "\n";
  } else {
    worlds::SaveWorld(world, output);
  }
}

}  // namespace

void AddWorldCommands(CLI::App* app, int* exit_code) {
  auto* world = app->add_subcommand("world", "Scenes: generate, list, show, import SDFormat");
  world->require_subcommand(1);

  struct GenerateOptions {
    std::string scene, output;
    uint64_t seed = 0;
    int count = -1;
    std::vector<double> width, region;
    double spacing = -1;
  };
  auto gen = std::make_shared<GenerateOptions>();
  auto* generate = world->add_subcommand("generate", "Generate a scene (warmstart.world/1 JSON)");
  generate->add_option("--scene", gen->scene, "scene name (see `world list`)")->required();
  generate->add_option("--seed", gen->seed, "random seed")->required();
  generate->add_option("-o,--output", gen->output, "output file (default: stdout)");
  generate->add_option("--count", gen->count, "override: number of obstacles");
  generate->add_option("--width", gen->width, "override: footprint width range MIN,MAX (m)")
      ->delimiter(',')
      ->expected(2);
  generate
      ->add_option("--region", gen->region,
                   "override: obstacle centre region XMIN,XMAX,YMIN,YMAX (m)")
      ->delimiter(',')
      ->expected(4);
  generate->add_option("--spacing", gen->spacing, "override: minimum gap between obstacles (m)");
  generate->callback([gen, exit_code] {
    worlds::SceneOverrides overrides;
    if (gen->count >= 0) overrides.count = gen->count;
    if (gen->width.size() == 2) overrides.width_range_m = {gen->width[0], gen->width[1]};
    if (gen->region.size() == 4) {
      overrides.region =
          worlds::Region2d{gen->region[0], gen->region[1], gen->region[2], gen->region[3]};
    }
    if (gen->spacing >= 0) overrides.min_spacing_m = gen->spacing;
    WriteWorld(worlds::GenerateScene(gen->scene, gen->seed, overrides), gen->output);
    *exit_code = 0;
  });

  auto* list = world->add_subcommand("list", "List the scene generators");
  list->callback([exit_code] {
    for (const auto& s : worlds::SceneNames()) {
      std::cout << s.name << std::string(s.name.size() < 10 ? 10 - s.name.size() : 1, ' ')
                << s.description << "\n";
    }
    *exit_code = 0;
  });

  auto show_in = std::make_shared<std::string>();
  auto show_out = std::make_shared<std::string>();
  auto* show = world->add_subcommand("show", "Write a top-view SVG of a world file");
  show->add_option("file", *show_in, "world file (warmstart.world/1)")->required();
  show->add_option("-o,--output", *show_out, "SVG file to write")->required();
  show->callback([show_in, show_out, exit_code] {
    worlds::World w = worlds::LoadWorld(*show_in);
    worlds::SaveTopViewSvg(w, *show_out);
    std::cout << "wrote " << *show_out << " (" << w.obstacles.size() << " obstacles)\n";
    *exit_code = 0;
  });

  auto sdf_in = std::make_shared<std::string>();
  auto sdf_out = std::make_shared<std::string>();
  auto* import = world->add_subcommand("import-sdf", "Convert a Gazebo/SDFormat world file");
  import->add_option("file", *sdf_in, "SDFormat .world/.sdf file")->required();
  import->add_option("-o,--output", *sdf_out, "output file (default: stdout)");
  import->callback([sdf_in, sdf_out, exit_code] {
    worlds::SdfImportResult result = worlds::ImportSdfWorld(*sdf_in);
  for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
  WriteWorld(result.world, *sdf_out);
  if (!sdf_out->empty()) {
    std::cerr << "imported " << result.world.obstacles.size() << " obstacles ("
              << result.warnings.size() << " warnings)\n";
  }
  *exit_code = 0;
});
}  // namespace warmstart::apps

}  // namespace warmstart::apps
