#pragma once

// The warmstart.problem/1 file `warmstart solve` reads: a world, start, target and options.

#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "common/initial_guess.h"
#include "common/state.h"
#include "worlds/world.h"

namespace warmstart::worlds {

inline constexpr char kProblemSchema[] = "warmstart.problem/1";

// One planning instance (`warmstart.problem/1`), for `warmstart solve`:
//   {"schema": "warmstart.problem/1",
//    "world": {...warmstart.world/1...} | "world_file": "path (relative to this file)",
//    "map_source": "known" | "depth",
//    "pose": {"position": [x, y, z], "yaw_rad": r},       drone pose (for map_source depth)
//    "velocity": [vx, vy, vz],                            drone world-frame velocity, optional
//    "start": {"position": [..], "velocity": [..], "acceleration": [..]},   (v, a optional)
//    "target": {"position": [..], "velocity": [..], "acceleration": [..]},
//    "pieces": 3, "dimension": 2,                         optional
//    "optimizer": {...overrides, see optimizer/config_json.h...},          optional
//    "retry": "paper" | "reference" | "off" | {...},      the flights' retry protocol, optional
//    "initial_guess": {"waypoints": [[x, y], ...], "durations_s": [..]}}   optional
struct ProblemFile {
  std::string source;  // the file it came from
  World world;
  std::string map_source = "known";
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  State start, target;
  int pieces = 3;
  int dimension = 2;
  nlohmann::json optimizer_overrides = nlohmann::json::object();  // validated by the caller
  nlohmann::json retry;  // the "retry" value as given (null: none); validated by the caller
  std::optional<InitialGuess> initial_guess;
};

// Strict: unknown keys, wrong types, non-finite numbers, a start or target inside an obstacle
// are InputErrors naming the file and key. Duration bounds of initial_guess are checked by the
// caller against the resolved optimizer config (CheckGuessDurations).
ProblemFile LoadProblemFile(const std::string& path);
ProblemFile ProblemFromJson(const nlohmann::json& json, const std::string& source,
                            const std::string& base_directory);
// Throws InputError naming source and initial_guess.durations_s[i] when a duration lies outside
// [min_s, max_s].
void CheckGuessDurations(const ProblemFile& problem, double min_s, double max_s);

}  // namespace warmstart::worlds
