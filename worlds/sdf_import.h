#pragma once

// Import of Gazebo / SDFormat world files (libsdformat 12).

#include <string>
#include <vector>

#include "worlds/world.h"

namespace warmstart::worlds {

struct SdfImportResult {
  World world;
  // One line per collision geometry that could not be converted exactly (meshes, non-ground
  // planes, capsules, ellipsoids, heightmaps, tilted boxes and cylinders) and per SDFormat
  // parser error that did not stop the import. Each names the model and the collision.
  std::vector<std::string> warnings;
};

// Reads the first <world> of an SDFormat file. Each collision of each link of each model
// (nested models included) becomes an obstacle, its pose composed as
// world <- model (<- nested models) <- link <- collision (the raw <pose> elements; `relative_to`
// and a world's saved <state> are not applied):
//   box       -> box (when one of its axes is vertical; yaw from the horizontal axes)
//   cylinder  -> cylinder (when its axis is vertical)
//   sphere    -> sphere
// A plane geometry with a vertical normal (the ground) is skipped without a warning by design;
// anything else is skipped with a warning. start/goal are the scene defaults (0,0,2), (30,0,2);
// bounds enclose them and all obstacles with a 2 m margin, from z = 0.
// A file that cannot be read or holds no world is an InputError.
SdfImportResult ImportSdfWorld(const std::string& path);

}  // namespace warmstart::worlds
