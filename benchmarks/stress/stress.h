#pragma once

// `warmstart stress`: many random planning problems, degenerate ones included, solved by every
// registered initializer, each result judged by the flights' own check. The run must end with
// no crash (an exception out of a planner), no non-finite output and every result either
// accepted or rejected with a reason.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/state.h"
#include "planning/registry.h"
#include "worlds/world.h"

namespace warmstart::stress {

// The kinds of problem drawn, in turn (problem i is kind i % kProblemKindCount):
//   random       start and target in free space 2-9 m apart, velocities up to the limit
//   on-target    the target is the start (zero distance, zero velocities)
//   in-margin    the start lies within the obstacle cost's safety distance of an obstacle
//   behind-wall  a wall (a box, upright or tilted) stands across the straight line
//   tiny         the target 1e-6 m from the start: zero-length pieces
//   at-limit     start and target velocities exactly at the speed limit
//   three-d      a 3-D problem (D = 3) on the 3-D known map
enum class ProblemKind { kRandom, kOnTarget, kInMargin, kBehindWall, kTiny, kAtLimit, kThreeD };
inline constexpr int kProblemKindCount = 7;
const char* ToString(ProblemKind kind);

// World w (a new one every kProblemsPerWorld problems) is a generator scene (round robin over
// every scene, random seed) for even w, and for odd w 4-20 random boxes, some tilted, in
// x 2..28, y -6..6.
inline constexpr int kProblemsPerWorld = 25;
worlds::World StressWorld(uint64_t seed, int world_index);

struct StressProblem {
  int index = 0;
  int world_index = 0;
  ProblemKind kind = ProblemKind::kRandom;
  int dimension = 2;
  State start, target;
  double yaw_rad = 0;  // the drone faces along this (the depth image's view)
  bool with_previous = false;  // the `previous` initializer gets a previous trajectory
};
// Deterministic in (seed, index). `world` must be StressWorld(seed, index / kProblemsPerWorld).
StressProblem DrawProblem(uint64_t seed, int index, const worlds::World& world,
                          double max_speed_mps, double safe_distance_m);

struct StressOptions {
  int problems = 10000;
  uint64_t seed = 1;
  int jobs = 1;
  std::vector<std::string> initializers;  // empty: every available registered one
  double accept_max_speed_ratio = 1.5;    // as `warmstart solve`
};

struct InitializerCounts {
  int solves = 0;
  int accepted = 0;
  std::map<std::string, int> by_status;     // the optimizer's status (or not_optimized ...)
  std::map<std::string, int> by_rejection;  // JudgePlan's reasons
  std::map<std::string, int> by_kind_rejected;
  int fell_back = 0;
  int crashes = 0;      // exceptions out of Planner::Plan
  int non_finite = 0;   // a non-finite trajectory, cost or iteration count
  int unexplained = 0;  // neither accepted nor rejected with a reason
  double max_total_ms = 0;
};

struct StressReport {
  int problems = 0;
  uint64_t seed = 0;
  int worlds = 0;
  std::map<std::string, InitializerCounts> by_initializer;
  std::vector<std::string> crash_messages;  // the first few, with problem index and initializer
  double wall_s = 0;
  int crashes() const;
  int non_finite() const;
  int unexplained() const;
  bool clean() const { return crashes() == 0 && non_finite() == 0 && unexplained() == 0; }
};

StressReport RunStress(const InitializerRegistry& registry, const StressOptions& options);
nlohmann::json ToJson(const StressReport& report);
std::string FormatReport(const StressReport& report);

}  // namespace warmstart::stress
