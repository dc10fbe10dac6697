#pragma once

// How the commands that take a world (`--world FILE` or `--scene NAME --seed N`) load it.

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "worlds/scene_generator.h"
#include "worlds/world_file.h"
#include "worlds/world_stats.h"

namespace warmstart::apps {

// A world file of either kind (warmstart.world/1 JSON, or a Gazebo .world/.sdf whose includes
// are found through GAZEBO_MODEL_PATH and SDF_PATH); import warnings go to stderr.
inline worlds::World LoadWorldFileWithWarnings(const std::string& world_file) {
  std::vector<std::string> warnings;
  worlds::World world = worlds::LoadWorldFile(world_file, {}, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << world_file << ": " << w << "\n";
  return world;
}

// The world named by a command's `--world FILE` or `--scene NAME --seed N` options, and a label
// for it ("FILE" or "NAME seed N"). `command` names the command in the error for neither.
inline worlds::World LoadWorldOption(const std::string& world_file, const std::string& scene,
                                     uint64_t seed, const std::string& command,
                                     std::string* label) {
  if (!world_file.empty()) {
    *label = world_file;
    return LoadWorldFileWithWarnings(world_file);
  }
  if (!scene.empty()) {
    *label = scene + " seed " + std::to_string(seed);
    return worlds::GenerateScene(scene, seed);
  }
  throw InputError(command + ": give --world FILE or --scene NAME [--seed N]");
}

// The warmstart.world-stats/1 object of `world stats --json` (and of the Python World.stats()).
nlohmann::json StatsJson(const std::string& file, const worlds::World& world,
                         const worlds::WorldStats& s, const std::vector<std::string>& warnings);
// {"min": [x, y, z], "max": [x, y, z]}.
nlohmann::json BoxJson(const AlignedBox& b);

}  // namespace warmstart::apps
