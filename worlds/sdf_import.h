#pragma once

// Import of Gazebo / SDFormat world files (libsdformat 12), with models placed where Gazebo
// classic places them when it loads the file (docs/worlds.md, "SDFormat import").

#include <string>
#include <vector>

#include "worlds/world.h"

namespace warmstart::worlds {

struct SdfImportOptions {
  // Directories searched for `<include><uri>model://NAME</uri>`: NAME is a subdirectory holding
  // model.config and the model file. Searched before GAZEBO_MODEL_PATH and SDF_PATH.
  std::vector<std::string> model_paths;
};

struct SdfImportResult {
  World world;
  // One line per collision geometry that could not be converted exactly (non-ground planes,
  // capsules, ellipsoids, heightmaps), per approximation (a non-uniform scale of a cylinder or
  // sphere, a mesh that is not closed, an ignored <submesh>), per part of a saved <state> that names
  // nothing in the world or is ignored (extra <state> blocks, insertions), and per SDFormat
  // parser error that did not stop the import. Each names the model (and collision) concerned.
  std::vector<std::string> warnings;
};

// One directory of the model search path and where it came from ("model path",
// "GAZEBO_MODEL_PATH" or "SDF_PATH").
struct ModelSearchDirectory {
  std::string directory;
  std::string origin;
};

// The directories a `model://` URI is looked up in, in this order: options.model_paths, then the
// colon-separated entries of the environment variables GAZEBO_MODEL_PATH and SDF_PATH (empty
// entries dropped).
std::vector<ModelSearchDirectory> ModelSearchPath(const SdfImportOptions& options);

// Reads the first <world> of an SDFormat file. Each collision of each link of each model
// (nested models included) becomes an obstacle:
//   box       -> box (upright when one of its axes is vertical, yaw from the horizontal axes;
//                else tilted, roll/pitch/yaw from the resolved rotation)
//   cylinder  -> cylinder (upright when its axis is vertical, else tilted)
//   sphere    -> sphere
//   mesh      -> mesh (<uri> model://NAME/..., file://PATH or a path relative to the SDF file
//                that declares it; <scale> times the model's state scale)
// Poses are resolved with libsdformat's frame semantics (`relative_to`, frames, nested models):
// model in the world (a nested model in its parent model), link in its model, collision in its
// link. The world's saved <state> (the first one) then places the models as Gazebo classic does
// at load: a model or link pose in <state> is its pose in the world and replaces the one the
// definition gives; <scale> multiplies the model's collision sizes (box edges; cylinder radius
// by max(sx, sy), length by sz; sphere radius by the largest factor) and the offsets of its
// links from the model and of its collisions from their link; a model in the state's
// <deletions> is left out; models absent from <state> keep their own pose. Velocities,
// accelerations, wrenches, joints, lights, times and insertions of the state are not used.
// A plane geometry with a vertical normal (the ground) is skipped without a warning by design;
// anything else that cannot be represented is skipped with a warning. start/goal are the scene
// defaults (0,0,2), (30,0,2); bounds enclose them and all obstacles with a 2 m margin, from z = 0.
// InputErrors: a file that cannot be read or holds no world; an <include> whose model cannot be
// found (the message names the URI and every directory searched); a mesh file that cannot be
// found (the URI and the paths tried) or read; a <scale> that is not three numbers > 0.
SdfImportResult ImportSdfWorld(const std::string& path, const SdfImportOptions& options = {});

}  // namespace warmstart::worlds
