#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/world_source.h"
#include "common/json_reader.h"
#include "worlds/scene_generator.h"
#include "worlds/sdf_import.h"
#include "worlds/top_view_svg.h"
#include "worlds/world_file.h"
#include "worlds/world_json.h"
#include "worlds/world_stats.h"

namespace warmstart::apps {
namespace {

constexpr char kWorldStatsSchema[] = "warmstart.world-stats/1";
constexpr char kWorldDiffSchema[] = "warmstart.world-diff/1";

void WriteWorld(const worlds::World& world, const std::string& output) {
  if (output.empty()) {
    std::cout << worlds::WorldToJson(world).dump(2) << "\n";
  } else {
    worlds::SaveWorld(world, output);
    std::cerr << "wrote " << output << "\n";
  }
}

// `--model-path DIR`, repeatable: one directory per occurrence.
void AddModelPathOption(CLI::App* command, std::vector<std::string>* model_paths) {
  command
      ->add_option("--model-path", *model_paths,
                   "directory holding models for <include> model://NAME (repeatable; searched "
                   "before GAZEBO_MODEL_PATH and SDF_PATH)")
      ->allow_extra_args(false)
      ->type_name("DIR");
}

// A warmstart.world/1 JSON or .world/.sdf file; import warnings go to stderr, naming the file.
worlds::World LoadWorldArgument(const std::string& file,
                                const std::vector<std::string>& model_paths,
                                std::vector<std::string>* warnings) {
  worlds::SdfImportOptions options;
  options.model_paths = model_paths;
  const size_t before = warnings->size();
  worlds::World world = worlds::LoadWorldFile(file, options, warnings);
  for (size_t i = before; i < warnings->size(); ++i) {
    std::cerr << "warning: " << file << ": " << (*warnings)[i] << "\n";
  }
  return world;
}

std::string Format(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::string Format(const Eigen::Vector3d& v) {
  return "(" + Format(v.x()) + ", " + Format(v.y()) + ", " + Format(v.z()) + ")";
}

std::string Format(const std::vector<double>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + Format(v[i]);
  return out + "]";
}

std::string FormatBox(const AlignedBox& b) {
  return "x [" + Format(b.min.x()) + ", " + Format(b.max.x()) + "] y [" + Format(b.min.y()) + ", " +
         Format(b.max.y()) + "] z [" + Format(b.min.z()) + ", " + Format(b.max.z()) + "] m";
}



void PrintStats(const std::string& file, const worlds::World& world, const worlds::WorldStats& s) {
  std::cout << "world \"" << world.name << "\" (" << file << ")\n";
  std::cout << "obstacles: " << s.obstacle_count;
  if (!s.obstacles_by_type.empty()) {
    std::string types;
    for (const auto& [type, count] : s.obstacles_by_type) {
      types += (types.empty() ? "" : ", ") + type + " " + std::to_string(count);
    }
    std::cout << " (" << types << ")";
  }
  std::cout << "\nbounds: " << FormatBox(s.bounds) << "\n";
  std::cout << "obstacle extent: " << (s.obstacle_extent ? FormatBox(*s.obstacle_extent) : "none")
            << "\n";
  std::cout << "flight plane z = " << s.altitude_m << " m: free fraction " << s.free_fraction
            << " (" << s.free_samples << " of " << s.samples << " samples, " << s.grid_cells_x
            << " x " << s.grid_cells_y << " cells of at most " << s.grid_step_m << " m)\n";
}

std::string Label(const worlds::World& world, int index, char which) {
  return std::string(1, which) + "[" + std::to_string(index) + "] (" +
         worlds::TypeName(world.obstacles[index]) + ")";
}

nlohmann::json MatchJson(const worlds::World& a, const worlds::World& b,
                         const worlds::ObstacleMatch& m) {
  return {{"index_a", m.index_a},
          {"index_b", m.index_b},
          {"type", worlds::TypeName(a.obstacles[m.index_a])},
          {"from", ToJson(worlds::ReferencePoint(a.obstacles[m.index_a]))},
          {"to", ToJson(worlds::ReferencePoint(b.obstacles[m.index_b]))},
          {"displacement_m", m.displacement_m},
          {"size_changed", m.size_changed},
          {"size_from", worlds::Dimensions(a.obstacles[m.index_a])},
          {"size_to", worlds::Dimensions(b.obstacles[m.index_b])},
          {"yaw_change_rad", m.yaw_change_rad}};
}

nlohmann::json UnmatchedJson(const worlds::World& world, const std::vector<int>& indices) {
  nlohmann::json out = nlohmann::json::array();
  for (int i : indices) {
    out.push_back({{"index", i},
                   {"type", worlds::TypeName(world.obstacles[i])},
                   {"at", ToJson(worlds::ReferencePoint(world.obstacles[i]))}});
  }
  return out;
}

nlohmann::json DiffJson(const std::string& file_a, const worlds::World& a,
                        const std::string& file_b, const worlds::World& b,
                        const worlds::WorldDiff& d) {
  nlohmann::json matches = nlohmann::json::array();
  nlohmann::json size_changes = nlohmann::json::array();
  for (const auto& m : d.matches) {
    matches.push_back(MatchJson(a, b, m));
    if (m.size_changed) size_changes.push_back(matches.back());
  }
  nlohmann::json largest;  // null when nothing matched
  double largest_m = 0;
  if (d.largest_displacement >= 0) {
    largest = matches[d.largest_displacement];
    largest_m = d.matches[d.largest_displacement].displacement_m;
  }
  return {{"schema", kWorldDiffSchema},
          {"a", {{"file", file_a}, {"name", a.name}, {"obstacle_count", a.obstacles.size()}}},
          {"b", {{"file", file_b}, {"name", b.name}, {"obstacle_count", b.obstacles.size()}}},
          {"matching", d.matched_by_order ? "order" : "nearest"},
          {"matched", d.matches.size()},
          {"max_displacement_m", largest_m},
          {"max_displacement", largest},
          {"size_changes", size_changes},
          {"unmatched_a", UnmatchedJson(a, d.unmatched_a)},
          {"unmatched_b", UnmatchedJson(b, d.unmatched_b)},
          {"matches", matches}};
}

void PrintUnmatched(const worlds::World& world, const std::vector<int>& indices, char which) {
  std::cout << "unmatched in " << which << ":";
  if (indices.empty()) std::cout << " none";
  for (size_t k = 0; k < indices.size(); ++k) {
    std::cout << (k ? "," : "") << " " << Label(world, indices[k], which) << " at "
              << Format(worlds::ReferencePoint(world.obstacles[indices[k]]));
  }
  std::cout << "\n";
}

void PrintDiff(const std::string& file_a, const worlds::World& a, const std::string& file_b,
               const worlds::World& b, const worlds::WorldDiff& d) {
  std::cout << "A: " << file_a << " (" << a.obstacles.size() << " obstacles)\n";
  std::cout << "B: " << file_b << " (" << b.obstacles.size() << " obstacles)\n";
  std::cout << "matched " << d.matches.size() << " obstacles "
            << (d.matched_by_order ? "by order" : "by nearest centre of the same type") << "\n";
  if (d.largest_displacement < 0) {
    std::cout << "largest displacement: none (nothing matched)\n";
  } else {
    const auto& m = d.matches[d.largest_displacement];
    std::cout << "largest displacement: " << m.displacement_m << " m, " << Label(a, m.index_a, 'A')
              << " " << Format(worlds::ReferencePoint(a.obstacles[m.index_a])) << " -> B["
              << m.index_b << "] " << Format(worlds::ReferencePoint(b.obstacles[m.index_b]))
              << "\n";
  }
  int size_changes = 0, turned = 0;
  for (const auto& m : d.matches) {
    if (m.size_changed) {
      std::cout << (size_changes++ ? "" : "size changes:\n") << "  " << Label(a, m.index_a, 'A')
                << " -> B[" << m.index_b
                << "]: " << Format(worlds::Dimensions(a.obstacles[m.index_a])) << " -> "
                << Format(worlds::Dimensions(b.obstacles[m.index_b])) << " m\n";
    }
  }
  if (size_changes == 0) std::cout << "size changes: none\n";
  for (const auto& m : d.matches) {
    if (std::abs(m.yaw_change_rad) > 1e-9) ++turned;
  }
  if (turned > 0) std::cout << "yaw changes: " << turned << " boxes turned\n";
  PrintUnmatched(a, d.unmatched_a, 'A');
  PrintUnmatched(b, d.unmatched_b, 'B');
}

// The `world` subcommands, one builder each.
void AddGenerateCommand(CLI::App* world, int* exit_code) {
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
}

void AddListCommand(CLI::App* world, int* exit_code) {
  auto* list = world->add_subcommand("list", "List the scene generators");
  list->callback([exit_code] {
    for (const auto& s : worlds::SceneNames()) {
      std::cout << s.name << std::string(s.name.size() < 10 ? 10 - s.name.size() : 1, ' ')
                << s.description << "\n";
    }
    *exit_code = 0;
  });
}

void AddShowCommand(CLI::App* world, int* exit_code) {
  struct ShowOptions {
    std::string input, output;
    std::vector<std::string> model_paths;
  };
  auto show_opt = std::make_shared<ShowOptions>();
  auto* show = world->add_subcommand("show", "Write a top-view SVG of a world file");
  show->add_option("file", show_opt->input, "world file (warmstart.world/1, .world or .sdf)")
      ->required();
  show->add_option("-o,--output", show_opt->output, "SVG file to write")->required();
  AddModelPathOption(show, &show_opt->model_paths);
  show->callback([show_opt, exit_code] {
    std::vector<std::string> warnings;
    worlds::World w = LoadWorldArgument(show_opt->input, show_opt->model_paths, &warnings);
    worlds::SaveTopViewSvg(w, show_opt->output);
    std::cerr << "wrote " << show_opt->output << " (" << w.obstacles.size() << " obstacles)\n";
    *exit_code = 0;
  });
}

void AddImportSdfCommand(CLI::App* world, int* exit_code) {
  struct ImportOptions {
    std::string input, output;
    std::vector<std::string> model_paths;
  };
  auto import_opt = std::make_shared<ImportOptions>();
  auto* import = world->add_subcommand("import-sdf", "Convert a Gazebo/SDFormat world file");
  import->add_option("file", import_opt->input, "SDFormat .world/.sdf file")->required();
  import->add_option("-o,--output", import_opt->output, "output file (default: stdout)");
  AddModelPathOption(import, &import_opt->model_paths);
  import->callback([import_opt, exit_code] {
    worlds::SdfImportOptions options;
    options.model_paths = import_opt->model_paths;
    const worlds::SdfImportResult result = worlds::ImportSdfWorld(import_opt->input, options);
    for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
    WriteWorld(result.world, import_opt->output);
    if (!import_opt->output.empty()) {
      std::cerr << "imported " << result.world.obstacles.size() << " obstacles ("
                << result.warnings.size() << " warnings)\n";
    }
    *exit_code = 0;
  });
}

void AddStatsCommand(CLI::App* world, int* exit_code) {
  struct StatsOptions {
    std::string input;
    std::vector<std::string> model_paths;
    bool json = false;
  };
  auto stats_opt = std::make_shared<StatsOptions>();
  auto* stats = world->add_subcommand(
      "stats", "Obstacle counts, bounds and the free fraction of the flight plane of a world");
  stats->add_option("file", stats_opt->input, "world file (warmstart.world/1, .world or .sdf)")
      ->required();
  AddModelPathOption(stats, &stats_opt->model_paths);
  stats->add_flag("--json", stats_opt->json, "print warmstart.world-stats/1 JSON");
  stats->callback([stats_opt, exit_code] {
    std::vector<std::string> warnings;
    const worlds::World w = LoadWorldArgument(stats_opt->input, stats_opt->model_paths, &warnings);
    const worlds::WorldStats s = worlds::ComputeWorldStats(w);
    if (stats_opt->json) {
      std::cout << StatsJson(stats_opt->input, w, s, warnings).dump(2) << "\n";
    } else {
      PrintStats(stats_opt->input, w, s);
    }
    *exit_code = 0;
  });
}

void AddDiffCommand(CLI::App* world, int* exit_code) {
  struct DiffOptions {
    std::string a, b;
    std::vector<std::string> model_paths;
    bool json = false;
  };
  auto diff_opt = std::make_shared<DiffOptions>();
  auto* diff = world->add_subcommand(
      "diff", "Match the obstacles of two worlds: largest displacement, size changes, unmatched");
  diff->add_option("a", diff_opt->a, "world file A (warmstart.world/1, .world or .sdf)")->required();
  diff->add_option("b", diff_opt->b, "world file B")->required();
  AddModelPathOption(diff, &diff_opt->model_paths);
  diff->add_flag("--json", diff_opt->json, "print warmstart.world-diff/1 JSON");
  diff->callback([diff_opt, exit_code] {
    std::vector<std::string> warnings;
    const worlds::World a = LoadWorldArgument(diff_opt->a, diff_opt->model_paths, &warnings);
    const worlds::World b = LoadWorldArgument(diff_opt->b, diff_opt->model_paths, &warnings);
    const worlds::WorldDiff d = worlds::DiffWorlds(a, b);
    if (diff_opt->json) {
      std::cout << DiffJson(diff_opt->a, a, diff_opt->b, b, d).dump(2) << "\n";
    } else {
      PrintDiff(diff_opt->a, a, diff_opt->b, b, d);
    }
    *exit_code = 0;
  });
}

}  // namespace

nlohmann::json BoxJson(const AlignedBox& b) {
  return {{"min", ToJson(b.min)}, {"max", ToJson(b.max)}};
}

nlohmann::json StatsJson(const std::string& file, const worlds::World& world,
                         const worlds::WorldStats& s, const std::vector<std::string>& warnings) {
  nlohmann::json by_type = nlohmann::json::object();
  for (const auto& [type, count] : s.obstacles_by_type) by_type[type] = count;
  return {{"schema", kWorldStatsSchema},
          {"file", file},
          {"name", world.name},
          {"obstacle_count", s.obstacle_count},
          {"obstacles_by_type", by_type},
          {"bounds", BoxJson(s.bounds)},
          {"obstacle_extent", s.obstacle_extent ? BoxJson(*s.obstacle_extent) : nlohmann::json()},
          {"flight_plane",
           {{"z_m", s.altitude_m},
            {"grid_step_m", s.grid_step_m},
            {"grid_cells", {s.grid_cells_x, s.grid_cells_y}},
            {"samples", s.samples},
            {"free_samples", s.free_samples},
            {"free_fraction", s.free_fraction}}},
          {"warnings", warnings}};
}

void AddWorldCommands(CLI::App* app, int* exit_code) {
  auto* world =
      app->add_subcommand("world", "Scenes: generate, list, show, import SDFormat, stats, diff");
  world->require_subcommand(1);
  AddGenerateCommand(world, exit_code);
  AddListCommand(world, exit_code);
  AddShowCommand(world, exit_code);
  AddImportSdfCommand(world, exit_code);
  AddStatsCommand(world, exit_code);
  AddDiffCommand(world, exit_code);
}

}  // namespace warmstart::apps
