#include "benchmarks/sweep/sweep_config.h"

#include <filesystem>
#include <set>

#include "common/error.h"
#include "common/fnv1a.h"
#include "common/json_reader.h"
#include "worlds/scene_generator.h"

namespace warmstart::sweep {
namespace {

const std::vector<std::string> kExperiments = {"flights", "solves", "latency"};

SceneSpec ReadScene(const nlohmann::json& entry, const std::string& source,
                    const std::string& path, const std::string& base_directory) {
  SceneSpec scene;
  if (entry.is_string()) {
    scene.generator = entry.get<std::string>();
    scene.label = scene.generator;
    return scene;
  }
  JsonObjectReader r(entry, source, path);
  if (r.Has("scene") == r.Has("world_file")) {
    throw InputError(source + ": " + path + ": expected exactly one of \"scene\" or \"world_file\"");
  }
  if (r.Has("scene")) {
    scene.generator = r.String("scene");
    if (r.Has("overrides")) scene.overrides = r.Object("overrides").json();
    scene.label = r.String("label", scene.generator);
  } else {
    std::filesystem::path file = r.String("world_file");
    if (file.is_relative()) file = std::filesystem::path(base_directory) / file;
    // Absolute, so that the run keys do not depend on the directory the sweep was started from.
    scene.world_file = std::filesystem::weakly_canonical(std::filesystem::absolute(file)).string();
    scene.label = r.String("label", file.stem().string());
    if (r.Has("model_path")) {
      const auto& dirs = r.Raw("model_path");
      const std::string expected = "an array of directory names (strings)";
      if (!dirs.is_array()) r.Fail("model_path", expected, dirs);
      for (const auto& d : dirs) {
        if (!d.is_string() || d.get<std::string>().empty()) r.Fail("model_path", expected, dirs);
        std::filesystem::path dir = d.get<std::string>();
        if (dir.is_relative()) dir = std::filesystem::path(base_directory) / dir;
        scene.model_path.push_back(
            std::filesystem::weakly_canonical(std::filesystem::absolute(dir)).string());
      }
    }
  }
  r.ExpectNoUnknownKeys();
  return scene;
}

PlannerSpec ReadPlanner(const nlohmann::json& entry, const std::string& source,
                        const std::string& path) {
  PlannerSpec planner;
  if (entry.is_string()) {
    planner.initializer = entry.get<std::string>();
    planner.label = planner.initializer;
    return planner;
  }
  JsonObjectReader r(entry, source, path);
  planner.initializer = r.String("initializer");
  planner.label = r.String("label", planner.initializer);
  if (r.Has("params")) planner.params = r.Object("params").json();
  if (r.Has("overrides")) planner.overrides = r.Object("overrides").json();
  r.ExpectNoUnknownKeys();
  return planner;
}


}  // namespace

SweepConfig SweepConfigFromJson(const nlohmann::json& json, const std::string& source) {
  JsonObjectReader r(json, source);
  r.ExpectSchema(kSweepSchema);
  SweepConfig config;
  config.source = source;
  config.raw = json;
  config.name = r.String("name");
  config.experiment = r.Choice("experiment", kExperiments, config.experiment);
  const std::string base = std::filesystem::path(source).parent_path().string();
  const auto& scenes = r.Raw("scenes");
  if (!scenes.is_array() || scenes.empty()) r.Fail("scenes", "a non-empty array", scenes);
  std::set<std::string> scene_labels;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const std::string path = "scenes[" + std::to_string(i) + "]";
    config.scenes.push_back(ReadScene(scenes[i], source, path, base.empty() ? "." : base));
    if (!scene_labels.insert(config.scenes.back().label).second) {
      throw InputError(source + ": " + path + ".label: expected a unique scene label, got \"" +
                       config.scenes.back().label + "\" twice");
    }
  }
  if (r.Has("world_seeds")) {
    const auto& seeds = r.Raw("world_seeds");
    if (!seeds.is_array() || seeds.empty()) r.Fail("world_seeds", "a non-empty array of integers >= 0", seeds);
    config.world_seeds.clear();
    for (const auto& s : seeds) {
      if (!s.is_number_unsigned()) r.Fail("world_seeds", "a non-empty array of integers >= 0", seeds);
      config.world_seeds.push_back(s.get<uint64_t>());
    }
  }
  config.runs_per_cell = r.Integer("runs_per_cell", config.runs_per_cell);
  if (config.runs_per_cell < 1) r.Fail("runs_per_cell", "an integer >= 1", config.runs_per_cell);
  const auto& planners = r.Raw("planners");
  if (!planners.is_array() || planners.empty()) r.Fail("planners", "a non-empty array", planners);
  std::set<std::string> labels;
  for (size_t i = 0; i < planners.size(); ++i) {
    const std::string path = "planners[" + std::to_string(i) + "]";
    PlannerSpec planner = ReadPlanner(planners[i], source, path);
    if (!labels.insert(planner.label).second) {
      throw InputError(source + ": " + path + ".label: expected a unique planner label, got \"" +
                       planner.label + "\" twice");
    }
    config.planners.push_back(std::move(planner));
  }
  if (r.Has("flight")) config.flight = r.Object("flight").json();
  if (r.Has("optimizer")) config.optimizer = r.Object("optimizer").json();
  if (r.Has("map")) config.map = r.Object("map").json();
  if (r.Has("solves")) {
    if (config.experiment != "solves") {
      r.Fail("solves", "no \"solves\" section unless experiment is \"solves\"", r.Raw("solves"));
    }
    JsonObjectReader solves = r.Object("solves");
    if (solves.Has("source_planner")) {
      config.solves.source_planner =
          ReadPlanner(solves.Raw("source_planner"), source, "solves.source_planner");
    }
    config.solves.max_problems_per_flight =
        solves.Integer("max_problems_per_flight", config.solves.max_problems_per_flight);
    if (config.solves.max_problems_per_flight < 0) {
      solves.Fail("max_problems_per_flight", "an integer >= 0 (0: all)",
                  config.solves.max_problems_per_flight);
    }
    solves.ExpectNoUnknownKeys();
  }
  r.ExpectNoUnknownKeys();
  return config;
}

SweepConfig LoadSweepConfig(const std::string& path) {
  return SweepConfigFromJson(ReadJsonFile(path), path);
}

nlohmann::json ToJson(const SweepConfig& c) {
  nlohmann::json scenes = nlohmann::json::array();
  for (const auto& s : c.scenes) {
    nlohmann::json entry = {{"label", s.label}};
    if (!s.generator.empty()) {
      entry["scene"] = s.generator;
      entry["overrides"] = s.overrides;
    } else {
      entry["world_file"] = s.world_file;
      // Only when given, so that the hashes (and run keys) of the other sweeps stay as they were.
      if (!s.model_path.empty()) entry["model_path"] = s.model_path;
    }
    scenes.push_back(entry);
  }
  auto planner_json = [](const PlannerSpec& p) {
    return nlohmann::json{{"label", p.label}, {"initializer", p.initializer}, {"params", p.params},
                          {"overrides", p.overrides}};
  };
  nlohmann::json planners = nlohmann::json::array();
  for (const auto& p : c.planners) planners.push_back(planner_json(p));
  nlohmann::json out = {{"schema", kSweepSchema},
                        {"name", c.name},
                        {"experiment", c.experiment},
                        {"scenes", scenes},
                        {"world_seeds", c.world_seeds},
                        {"runs_per_cell", c.runs_per_cell},
                        {"planners", planners},
                        {"flight", c.flight},
                        {"optimizer", c.optimizer},
                        {"map", c.map},
                        // Worlds of another generator version are other worlds: the version is part
                        // of the hash, so every run key changes with it (docs/formats.md).
                        {"world_generator", worlds::kWorldGeneratorVersion}};
  // Only for solves sweeps, so that the hashes (and run keys) of the others stay as they were.
  if (c.experiment == "solves") {
    out["solves"] = {{"source_planner", planner_json(c.solves.source_planner)},
                     {"max_problems_per_flight", c.solves.max_problems_per_flight}};
  }
  return out;
}

std::string ConfigHash(const SweepConfig& config) {
  return Hex16(Fnv1a64(ToJson(config).dump(), kSweepHashOffsetBasis));
}

uint64_t RunSeed(uint64_t world_seed, int run_index) {
  // splitmix64 of the pair: well-mixed, stable, independent of the planner.
  uint64_t z = world_seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(run_index) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return (z ^ (z >> 31)) & 0xFFFFFFFFull;  // 32 bits: readable in records
}

std::vector<RunSpec> ExpandRuns(const SweepConfig& config) {
  const std::string hash = ConfigHash(config);
  std::vector<RunSpec> runs;
  for (const auto& scene : config.scenes) {
    for (uint64_t world_seed : config.world_seeds) {
      for (int run = 0; run < config.runs_per_cell; ++run) {
        for (const auto& planner : config.planners) {
          RunSpec spec;
          spec.index = static_cast<int>(runs.size());
          spec.scene = scene;
          spec.world_seed = world_seed;
          spec.run_index = run;
          spec.run_seed = RunSeed(world_seed, run);
          spec.planner = planner;
          spec.key = hash + "|" + scene.label + "|" + std::to_string(world_seed) + "|" +
                     std::to_string(spec.run_seed) + "|" + planner.label;
          runs.push_back(std::move(spec));
        }
      }
    }
  }
  return runs;
}

}  // namespace warmstart::sweep
