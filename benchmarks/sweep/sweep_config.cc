#include "benchmarks/sweep/sweep_config.h"

#include <filesystem>
#include <set>

#include "common/error.h"
#include "common/fnv1a.h"
#include "common/json_reader.h"
#include "common/random.h"
#include "worlds/scene_generator.h"

namespace warmstart::sweep {
namespace {

// Paths as absolute, so that the run keys do not depend on the directory the sweep was
// started from.
std::string Resolved(const std::filesystem::path& path, const std::string& base_directory) {
  const std::filesystem::path full =
      path.is_relative() ? std::filesystem::path(base_directory) / path : path;
  return std::filesystem::weakly_canonical(std::filesystem::absolute(full)).string();
}

}  // namespace

int SweepConfig::WorldGeneratorVersion() { return worlds::kWorldGeneratorVersion; }

void SceneSpec::ReadModelPath(JsonObjectReader* entry, std::vector<std::string>* model_path) {
  if (!entry->Has("model_path")) return;
  const auto& dirs = entry->Raw("model_path");
  const std::string expected = "an array of directory names (strings)";
  if (!dirs.is_array()) entry->Fail("model_path", expected, dirs);
  for (const auto& d : dirs) {
    if (!d.is_string() || d.get<std::string>().empty()) entry->Fail("model_path", expected, dirs);
    model_path->push_back(d.get<std::string>());
  }
}

SweepConfig SweepConfigFromJson(const nlohmann::json& json, const std::string& source) {
  JsonObjectReader r(json, source);
  r.ExpectSchema(kSweepSchema);
  SweepConfig config;
  JsonReadArchive archive(&r);
  config.Serialize(&archive);
  r.ExpectNoUnknownKeys();
  config.source = source;
  config.raw = json;

  const std::string parent = std::filesystem::path(source).parent_path().string();
  const std::string base = parent.empty() ? "." : parent;
  std::set<std::string> scene_labels;
  for (size_t i = 0; i < config.scenes.size(); ++i) {
    SceneSpec& scene = config.scenes[i];
    scene.path = "scenes[" + std::to_string(i) + "]";
    if (scene.generator.empty()) {
      if (scene.label.empty()) scene.label = std::filesystem::path(scene.world_file).stem();
      scene.world_file = Resolved(scene.world_file, base);
      for (auto& dir : scene.model_path) dir = Resolved(dir, base);
    } else if (scene.label.empty()) {
      scene.label = scene.generator;
    }
    if (!scene_labels.insert(scene.label).second) {
      throw InputError(source + ": scenes[" + std::to_string(i) +
                       "].label: expected a unique scene label, got \"" + scene.label +
                       "\" twice");
    }
  }
  std::set<std::string> labels;
  for (size_t i = 0; i < config.planners.size(); ++i) {
    PlannerSpec& planner = config.planners[i];
    planner.path = "planners[" + std::to_string(i) + "]";
    if (planner.label.empty()) planner.label = planner.initializer;
    if (!labels.insert(planner.label).second) {
      throw InputError(source + ": planners[" + std::to_string(i) +
                       "].label: expected a unique planner label, got \"" + planner.label +
                       "\" twice");
    }
  }
  config.solves.source_planner.path = "solves.source_planner";
  if (config.solves.source_planner.label.empty()) {
    config.solves.source_planner.label = config.solves.source_planner.initializer;
  }
  return config;
}

SweepConfig LoadSweepConfig(const std::string& path) {
  return SweepConfigFromJson(ReadJsonFile(path), path);
}

nlohmann::json ToJson(const SweepConfig& c) { return WriteJson(c); }

std::string ConfigHash(const SweepConfig& config) {
  return Hex16(Fnv1a64(ToJson(config).dump(), kSweepHashOffsetBasis));
}

uint64_t RunSeed(uint64_t world_seed, int run_index) {
  // splitmix64 of the pair: well-mixed, stable, independent of the planner.
  const uint64_t z = world_seed * kSplitMix64Increment + static_cast<uint64_t>(run_index) + 1;
  return SplitMix64Finalize(z) & 0xFFFFFFFFull;  // 32 bits: readable in records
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
