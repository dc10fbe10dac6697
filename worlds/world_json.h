#pragma once

// The warmstart.world/1 format:
// {
//   "schema": "warmstart.world/1",
//   "name": "poles-seed-1",
//   "start": [x, y, z], "goal": [x, y, z],                      (m)
//   "bounds": {"min": [x, y, z], "max": [x, y, z]},              (m)
//   "obstacles": [
//     {"type": "box", "center": [x, y, z], "size": [sx, sy, sz], "yaw": rad},   (yaw optional, 0)
//     {"type": "cylinder", "center": [x, y, z], "radius": r, "height": h},
//     {"type": "tree", "base": [x, y, z], "trunk_radius": r, "height": h, "crown_radius": R},
//     {"type": "sphere", "center": [x, y, z], "radius": r},
//     {"type": "mesh", "file": "trees/pine.stl", "scale": [sx, sy, sz], "position": [x, y, z],
//      "roll": rad, "pitch": rad, "yaw": rad}
//   ]
// }
// Boxes also take "roll" and "pitch", cylinders "roll", "pitch" and "yaw" (all optional, 0; see
// RotationFromRollPitchYaw). A mesh file is read when the world is (relative paths against the
// world file's directory); "scale" defaults to [1, 1, 1] and the angles to 0.
// Centres are geometric centres. Reading is strict: unknown keys, wrong types, non-finite
// numbers, sizes <= 0 and bounds with min > max are InputErrors naming the source and the key.

#include <nlohmann/json.hpp>
#include <string>

#include "worlds/world.h"

namespace warmstart::worlds {

inline constexpr char kWorldSchema[] = "warmstart.world/1";

// `source` names where the JSON came from (a file name) for error messages.
World WorldFromJson(const nlohmann::json& json, const std::string& source);
nlohmann::json WorldToJson(const World& world);
nlohmann::json ObstacleToJson(const Obstacle& obstacle);

World LoadWorld(const std::string& path);
// Mesh obstacles that were read from a file are written with that file's path relative to
// `path`'s folder, so the saved world loads from wherever it is saved.
void SaveWorld(const World& world, const std::string& path);

}  // namespace warmstart::worlds
