#pragma once

// The reference code's local target rule: a point `distance_m` ahead of the drone toward the
// goal (horizontally), shifted sideways in `shift_step_m` steps, alternating left and right
// (0, +1, -1, +2, -2, ... steps; left = 90 deg counter-clockwise of the goal direction) up to
// `max_shift_m`, until its map clearance is at least `min_clearance_m`. The target velocity is
// `speed_fraction` x v_max toward the goal (horizontal, from the target point). Within
// `distance_m` of the goal the goal itself is the target, at rest.

#include <Eigen/Core>

#include "common/map_view.h"
#include "common/state.h"

namespace warmstart::sim {

struct LocalTargetConfig {
  double distance_m = 5.0;       // how far ahead of the drone the target lies
  double min_clearance_m = 0.5;  // map clearance a target must have
  double shift_step_m = 1.0;     // sideways step when the point is not clear
  double max_shift_m = 5.0;      // largest sideways shift tried (each side)
  double speed_fraction = 0.8;   // target speed as a fraction of v_max
};

struct LocalTarget {
  State state;             // position (z = altitude_m) and velocity; acceleration zero
  double clearance_m = 0;  // map distance at the target position
  double shift_m = 0;      // sideways shift applied (+ left)
  bool clear = false;      // clearance >= min_clearance_m (or the goal itself)
  bool is_goal = false;
};

// `altitude_m` is the target's z. When no shifted point is clear, the one with the largest
// clearance is returned with clear = false (ties: the first tried).
LocalTarget SelectLocalTarget(const Eigen::Vector3d& drone_position_m,
                              const Eigen::Vector3d& goal_m, double altitude_m,
                              double max_speed_mps, const MapView& map,
                              const LocalTargetConfig& config);

}  // namespace warmstart::sim
