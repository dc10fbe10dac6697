#pragma once

#include <cstdint>
#include <string>

#include "common/error.h"
#include "worlds/scene_generator.h"
#include "worlds/world_json.h"

namespace warmstart::apps {

// The world named by a command's `--world FILE` or `--scene NAME --seed N` options, and a label
// for it ("FILE" or "NAME seed N"). `command` names the command in the error for neither.
inline worlds::World LoadWorldOption(const std::string& world_file, const std::string& scene,
                                     uint64_t seed, const std::string& command,
                                     std::string* label) {
  if (!world_file.empty()) {
    *label = world_file;
    return worlds::LoadWorld(world_file);
  }
  if (!scene.empty()) {
    *label = scene + " seed " + std::to_string(seed);
    return worlds::GenerateScene(scene, seed);
  }
  throw InputError(command + ": give --world FILE or --scene NAME [--seed N]");
}

}  // namespace warmstart::apps
