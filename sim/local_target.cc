#include "sim/local_target.h"

#include <cmath>

namespace warmstart::sim {

LocalTarget SelectLocalTarget(const Eigen::Vector3d& drone_position_m,
                              const Eigen::Vector3d& goal_m, double altitude_m,
                              double max_speed_mps, const MapView& map,
                              const LocalTargetConfig& config) {
  LocalTarget best;
  const Eigen::Vector2d to_goal = (goal_m - drone_position_m).head<2>();
  const double goal_distance = to_goal.norm();
  if (goal_distance <= config.distance_m) {
    best.state.position = Eigen::Vector3d(goal_m.x(), goal_m.y(), altitude_m);
    best.clearance_m = map.Distance(best.state.position, nullptr);
    best.clear = true;
    best.is_goal = true;
    return best;
  }
  const Eigen::Vector2d forward = to_goal / goal_distance;
  const Eigen::Vector2d left(-forward.y(), forward.x());
  const Eigen::Vector2d ahead = drone_position_m.head<2>() + config.distance_m * forward;
  const int steps =
      config.shift_step_m > 0
          ? static_cast<int>(std::floor(config.max_shift_m / config.shift_step_m + 1e-9))
          : 0;
  bool have_best = false;
  for (int k = 0; k <= 2 * steps; ++k) {
    // 0, +1, -1, +2, -2, ...
    const int magnitude = (k + 1) / 2;
    const double shift = (k % 2 == 1 ? 1.0 : -1.0) * magnitude * config.shift_step_m;
    const Eigen::Vector2d xy = ahead + (k == 0 ? 0.0 : shift) * left;
    const Eigen::Vector3d p(xy.x(), xy.y(), altitude_m);
    const double clearance = map.Distance(p, nullptr);
    if (!have_best || clearance > best.clearance_m) {
      best.state.position = p;
      best.clearance_m = clearance;
      best.shift_m = k == 0 ? 0.0 : shift;
      have_best = true;
    }
    if (clearance >= config.min_clearance_m) {
      best.state.position = p;
      best.clearance_m = clearance;
      best.shift_m = k == 0 ? 0.0 : shift;
      best.clear = true;
      break;
    }
  }
  Eigen::Vector2d direction = goal_m.head<2>() - best.state.position.head<2>();
  direction = direction.norm() > 1e-9 ? direction.normalized() : forward;
  best.state.velocity =
      Eigen::Vector3d(direction.x(), direction.y(), 0) * (config.speed_fraction * max_speed_mps);
  return best;
}

}  // namespace warmstart::sim
