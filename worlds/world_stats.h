#pragma once

// Summaries and comparisons of worlds (`warmstart world stats`, `warmstart world diff`).

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "worlds/world.h"

namespace warmstart::worlds {

struct WorldStats {
  int obstacle_count = 0;
  std::map<std::string, int> obstacles_by_type;  // TypeName -> count, types present only
  AlignedBox bounds;                             // the world's bounds
  std::optional<AlignedBox> obstacle_extent;     // union of the obstacles' bounding boxes
  // The flight plane z = start.z, sampled at the centres of a grid of equal cells, at most
  // grid_step_m wide, over the x-y rectangle of the bounds; a sample is free when no obstacle
  // contains it (ContainsPoint).
  double altitude_m = 0;
  double grid_step_m = 0.1;
  int grid_cells_x = 0, grid_cells_y = 0;
  int64_t samples = 0, free_samples = 0;
  double free_fraction = 1;  // free_samples / samples
};

// grid_step_m > 0.
WorldStats ComputeWorldStats(const World& world, double grid_step_m = 0.1);

// The point that locates an obstacle: the centre (a box, cylinder, sphere) or a tree's base.
Eigen::Vector3d ReferencePoint(const Obstacle& obstacle);
// The obstacle's dimensions in metres: box [sx, sy, sz], cylinder [radius, height], tree
// [trunk_radius, height, crown_radius], sphere [radius], mesh [its scale].
// A mesh's reference point is its position (the mesh frame's origin).
std::vector<double> Dimensions(const Obstacle& obstacle);

// One obstacle of world A and the obstacle of world B it was matched with.
struct ObstacleMatch {
  int index_a = 0, index_b = 0;
  double displacement_m = 0;  // distance between the reference points
  bool size_changed = false;  // a dimension differs by more than 1e-9 m
  double yaw_change_rad = 0;  // boxes: B's yaw - A's, in [-pi/2, pi/2) (a box turned by pi is
                              // the same box); 0 for the others
};

struct WorldDiff {
  // True when both worlds have the same number of obstacles with the same type at every index:
  // obstacles are then matched by index. Otherwise each type is matched greedily by nearest
  // reference point (closest pair first), and what is left over is unmatched.
  bool matched_by_order = false;
  std::vector<ObstacleMatch> matches;  // by index_a
  std::vector<int> unmatched_a, unmatched_b;
  int largest_displacement = -1;  // index into matches; -1 when nothing matched
};

WorldDiff DiffWorlds(const World& a, const World& b);

}  // namespace warmstart::worlds
