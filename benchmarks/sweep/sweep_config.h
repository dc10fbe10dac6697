#pragma once

// `warmstart.sweep/1`, the sweep config file: scenes, world seeds, runs per cell, planners and
// config sections; how it is read (strict, errors naming file and key), hashed (the config hash
// in every run key) and expanded into its runs.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config_archive.h"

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
  // Where the entry is in the sweep file ("scenes[1]"), for errors; set by SweepConfigFromJson,
  // not part of the config.
  std::string path;

  // Read as written; SweepConfigFromJson then resolves the paths and defaults the label.
  template <class Archive>
  void Serialize(Archive* a) {
    const bool generated = Archive::kReading ? a->Has("scene") : !generator.empty();
    if constexpr (Archive::kReading) {
      a->CheckObject(a->Has("scene") != a->Has("world_file"),
                     "exactly one of \"scene\" or \"world_file\"");
    }
    a->Visit("label", &label);
    if (generated) {
      a->Visit("scene", &generator);
      a->Visit("overrides", &overrides, AnyObject());
    } else {
      a->Visit("world_file", &world_file);
      // Only when given, so that the hashes (and run keys) of the other sweeps stay as they were.
      if constexpr (Archive::kReading) {
        ReadModelPath(a->reader(), &model_path);
      } else if (!model_path.empty()) {
        a->Visit("model_path", &model_path);
      }
    }
  }
  void ReadShorthand(const std::string& name) { generator = label = name; }
  static void ReadModelPath(JsonObjectReader* entry, std::vector<std::string>* model_path);
};

// One planner entry: a registry name with params and a label.
struct PlannerSpec {
  std::string label;
  std::string initializer;
  nlohmann::json params = nlohmann::json::object();
  // Per-planner config sections on top of the sweep's: {"flight": {...}, "optimizer": {...}}.
  nlohmann::json overrides = nlohmann::json::object();
  // Where the entry is in the sweep file ("planners[1]", "solves.source_planner"), for errors;
  // set by SweepConfigFromJson, not part of the config.
  std::string path;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("label", &label);  // default: the initializer (SweepConfigFromJson)
    a->Require("initializer");
    a->Visit("initializer", &initializer);
    a->Visit("params", &params, AnyObject());
    a->Visit("overrides", &overrides, AnyObject());
  }
  void ReadShorthand(const std::string& name) { initializer = label = name; }
};

// How a solves sweep times its solves (docs/formats.md). The defaults time each problem once, as
// it comes; a timing study repeats it on one pinned core after untimed warm-up solves.
struct SolveTiming {
  int repeats = 1;   // timed solves of each problem; the record holds their median times
  int warmup = 0;    // untimed solves of each problem before the timed ones
  int pin_cpu = -1;  // >= 0: the run's thread runs on this CPU only (needs --jobs 1)
  // > 0: before every solve (warm-up or timed), read and write a buffer of this many KiB, so
  // that the caches hold other data, as after the simulation, rendering and mapping a flight
  // runs between two replans (the cold regime); 0: nothing in between (the hot regime).
  int evict_cache_kib = 0;

  bool is_default() const {
    return repeats == 1 && warmup == 0 && pin_cpu == -1 && evict_cache_kib == 0;
  }
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("repeats", &repeats, AtLeast{1});
    a->Visit("warmup", &warmup, AtLeast{0});
    a->Visit("pin_cpu", &pin_cpu, AtLeast{-1});
    // Written only when set: timing sections recorded before it keep their hash.
    if (Archive::kReading || evict_cache_kib != 0) {
      a->Visit("evict_cache_kib", &evict_cache_kib, AtLeast{0});
    }
  }
};

// The "solves" section (experiment "solves" only): which planner flies the source flights whose
// replanning problems every planner then solves, how many of each flight's problems, and how
// the solves are timed.
struct SolvesSpec {
  PlannerSpec source_planner{"multistart", "multistart", nlohmann::json::object(),
                             nlohmann::json::object(), "solves.source_planner"};
  int max_problems_per_flight = 0;  // 0: all; else the first this many
  SolveTiming timing;  // written only when not the default, so older sweeps keep their hash

  template <class Archive>
  void Serialize(Archive* a) {
    if constexpr (Archive::kReading) {
      if (a->Has("source_planner")) source_planner = PlannerSpec{};  // no default label left
    }
    a->Visit("source_planner", &source_planner);
    a->Visit("max_problems_per_flight", &max_problems_per_flight, AtLeast{0});
    if (Archive::kReading || !timing.is_default()) a->Visit("timing", &timing);
  }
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

  // The file's keys ("schema" is checked by SweepConfigFromJson). Written: the resolved config,
  // plus the world generator's version, which is part of the config hash (docs/formats.md).
  template <class Archive>
  void Serialize(Archive* a) {
    if constexpr (!Archive::kReading) {
      std::string schema = kSweepSchema;
      a->Visit("schema", &schema);
      int world_generator = WorldGeneratorVersion();
      a->Visit("world_generator", &world_generator);
    }
    a->Require("name");
    a->Visit("name", &name);
    a->Visit("experiment", &experiment, OneOf{{"flights", "solves", "latency"}});
    a->Require("scenes");
    a->Visit("scenes", &scenes, NonEmpty());
    a->Visit("world_seeds", &world_seeds, NonEmpty());
    a->Visit("runs_per_cell", &runs_per_cell, AtLeast{1});
    a->Require("planners");
    a->Visit("planners", &planners, NonEmpty());
    a->Visit("flight", &flight, AnyObject());
    a->Visit("optimizer", &optimizer, AnyObject());
    a->Visit("map", &map, AnyObject());
    // Only for solves sweeps, so that the hashes (and run keys) of the others stay as they were.
    if constexpr (Archive::kReading) {
      if (a->Has("solves")) {
        a->Check(experiment == "solves", "solves",
                 "no \"solves\" section unless experiment is \"solves\"",
                 a->reader()->json().at("solves"));
        a->Visit("solves", &solves);
      }
    } else if (experiment == "solves") {
      a->Visit("solves", &solves);
    }
  }
  static int WorldGeneratorVersion();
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
