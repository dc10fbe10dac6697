#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace warmstart::sweep {

inline constexpr char kSweepSchema[] = "warmstart.sweep/1";

// One scene entry of a sweep: a generator name (with optional overrides) or a world file.
struct SceneSpec {
  std::string label;                 // used in reports: the scene name or the file stem
  std::string generator;             // e.g. "poles"; empty for world files
  nlohmann::json overrides = nlohmann::json::object();  // generator overrides
  std::string world_file;            // absolute or relative to the sweep file
  // World files only: directories for the `<include> model://NAME` of a .world / .sdf file
  // (worlds::SdfImportOptions::model_paths), made absolute relative to the sweep file.
  std::vector<std::string> model_path;
};

// One planner entry: a registry name with params and a label.
struct PlannerSpec {
  std::string label;
  std::string initializer;
  nlohmann::json params = nlohmann::json::object();
  // Per-planner config sections on top of the sweep's: {"flight": {...}, "optimizer": {...}}.
  nlohmann::json overrides = nlohmann::json::object();
};

// The "solves" section (experiment "solves" only): which planner flies the source flights whose
// replanning problems every planner then solves, and how many of each flight's problems.
struct SolvesSpec {
  PlannerSpec source_planner{"multistart", "multistart", nlohmann::json::object(),
                             nlohmann::json::object()};
  int max_problems_per_flight = 0;  // 0: all; else the first this many
};

// `warmstart.sweep/1`. Every planner sees the same worlds, goals and noise for the same run
// seed (a paired design): run seeds depend on the world seed and the run index only.
struct SweepConfig {
  std::string name;
  std::string source;  // the file it came from
  std::string experiment = "flights";  // flights | solves | latency
  std::vector<SceneSpec> scenes;
  std::vector<uint64_t> world_seeds = {1};
  int runs_per_cell = 1;
  std::vector<PlannerSpec> planners;
  nlohmann::json flight = nlohmann::json::object();     // flight config overrides
  nlohmann::json optimizer = nlohmann::json::object();  // optimizer overrides
  nlohmann::json map = nlohmann::json::object();        // mapping overrides
  SolvesSpec solves;                                     // experiment "solves"
  nlohmann::json raw;  // the file as read, for the record
};

// Strict: unknown keys, wrong types, duplicate planner labels are InputErrors naming file/key.
SweepConfig SweepConfigFromJson(const nlohmann::json& json, const std::string& source);
SweepConfig LoadSweepConfig(const std::string& path);
nlohmann::json ToJson(const SweepConfig& config);  // resolved, every key present
// A stable hash of the resolved config (hex), part of every run key.
std::string ConfigHash(const SweepConfig& config);
// The FNV-1a offset basis of the sweep's hashes (config hashes, problem fingerprints). It lacks
// the last digit of the standard basis (kFnv1a64OffsetBasis); kept, because recorded run keys
// and fingerprints were made with it and --resume and report pairing compare them.
inline constexpr uint64_t kSweepHashOffsetBasis = 1469598103934665603ull;

// One run of the sweep: everything needed to fly (or solve) it alone.
struct RunSpec {
  int index = 0;  // position in the expanded sweep
  std::string key;  // config hash | scene | world seed | run seed | planner label
  SceneSpec scene;
  uint64_t world_seed = 0;
  uint64_t run_seed = 0;
  int run_index = 0;
  PlannerSpec planner;
};

// Scenes x world seeds x runs x planners, in that nesting order.
std::vector<RunSpec> ExpandRuns(const SweepConfig& config);
// The run seed of a (world seed, run index) pair: independent of the planner.
uint64_t RunSeed(uint64_t world_seed, int run_index);

}  // namespace warmstart::sweep
