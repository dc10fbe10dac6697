#pragma once

// The `astar` initializer (the paper's Geo guess): A* on the map's grid, shortcut, resampled.

#include <vector>

#include <Eigen/Core>

#include "common/config_archive.h"
#include "planning/initializer.h"
#include "planning/registry.h"

namespace warmstart {

// The paper's Geo guess: A* on a grid over the map (8-connected in 2D, 26 in 3D, Euclidean
// heuristic, binary heap), blocked where the map's distance is below clearance_m (unknown space
// as the map's policy makes it), line-of-sight shortcutting, then M-1 waypoints by arc length;
// durations as `uniform`, from the path length. When the start or the target itself lies
// closer than clearance_m to an obstacle the clearance is lowered to let the search leave it
// (metric clearance_used_m).
struct AstarConfig {
  double resolution_m = 0.1;  // grid cell size
  double clearance_m = 0.5;   // cells nearer an obstacle than this are blocked
  double margin_m = 3.0;      // the grid spans the start-target box grown by this margin
  int max_expansions = 500000;
  bool shortcut = true;       // line-of-sight shortcutting of the grid path

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("resolution_m", &resolution_m, Positive());
    a->Visit("clearance_m", &clearance_m, NonNegative());
    a->Visit("margin_m", &margin_m, NonNegative());
    a->Visit("max_expansions", &max_expansions, AtLeast{1});
    a->Visit("shortcut", &shortcut);
  }
};

class AstarInitializer : public Initializer {
 public:
  explicit AstarInitializer(AstarConfig config) : config_(config) {}
  InitResult Initialize(const Observation& obs, const Deadline& deadline) const override;
  bool ReadsDepth() const override { return false; }

  struct PathResult {
    InitStatus status = InitStatus::kNoPath;
    Eigen::MatrixXd points;      // D x N: start, cell centres, target (after shortcutting)
    double grid_length_m = 0;    // length of the grid path before shortcutting
    int expanded_nodes = 0;
    double clearance_used_m = 0;
  };
  // The path alone, for tests and for the waypoint picking.
  PathResult FindPath(const Observation& obs, const Deadline& deadline) const;

 private:
  AstarConfig config_;
};

InitializerInfo AstarInitializerInfo();

}  // namespace warmstart
