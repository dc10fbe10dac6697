#include "sim/plan_verdict.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace warmstart::sim {
namespace {

bool AllFinite(const Trajectory& trajectory) {
  for (const auto& piece : trajectory.pieces()) {
    if (!std::isfinite(piece.duration_s) || !piece.coefficients.allFinite()) return false;
  }
  return !trajectory.empty() && trajectory.duration_s() > 0;
}

double MinMapClearance(const Trajectory& trajectory, const MapView& map) {
  double min_d = std::numeric_limits<double>::infinity();
  for (const auto& p : SamplePositions(trajectory, 0.05)) {
    min_d = std::min(min_d, map.Distance(p, nullptr));
  }
  return min_d;
}

// The "limits" check: the peak speed and acceleration every 0.05 s, end point included, against
// config.accept_max_speed_ratio times the optimizer's limits.
void JudgeLimits(const Trajectory& trajectory, const FlightConfig& config, PlanVerdict* verdict) {
  const optimizer::CostConfig& limits = config.optimizer.cost;
  const double duration_s = trajectory.duration_s();
  const int steps = static_cast<int>(std::ceil(duration_s / 0.05));
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(duration_s, k * 0.05);
    verdict->max_speed_mps = std::max(verdict->max_speed_mps, trajectory.Evaluate(t, 1).norm());
    verdict->max_acceleration_mps2 =
        std::max(verdict->max_acceleration_mps2, trajectory.Evaluate(t, 2).norm());
  }
  const double ratio = config.accept_max_speed_ratio;
  if (verdict->max_speed_mps > ratio * limits.max_speed_mps ||
      (limits.max_acceleration_mps2 > 0 &&
       verdict->max_acceleration_mps2 > ratio * limits.max_acceleration_mps2)) {
    verdict->reject_reason = "limits";
  }
}

}  // namespace

std::vector<Eigen::Vector3d> SamplePositions(const Trajectory& trajectory, double step_s) {
  std::vector<Eigen::Vector3d> points;
  if (trajectory.empty()) return points;
  const int count = static_cast<int>(std::floor(trajectory.duration_s() / step_s + 1e-9));
  for (int k = 0; k <= count; ++k) points.push_back(trajectory.Evaluate(k * step_s, 0));
  if (count * step_s < trajectory.duration_s() - 1e-9) {
    points.push_back(trajectory.Evaluate(trajectory.duration_s(), 0));
  }
  return points;
}

PlanVerdict JudgePlan(const PlanResult& plan, const MapView& map, const FlightConfig& config) {
  PlanVerdict verdict;
  if (!plan.ok) {
    verdict.reject_reason = "planner_failed";
    return verdict;
  }
  if (!AllFinite(plan.trajectory)) {
    verdict.reject_reason = "non_finite";
    return verdict;
  }
  verdict.min_map_clearance_m = MinMapClearance(plan.trajectory, map);
  if (std::isnan(verdict.min_map_clearance_m)) {
    verdict.reject_reason = "non_finite";
    return verdict;
  }
  if (verdict.min_map_clearance_m < config.accept_min_clearance_m) {
    verdict.reject_reason = "map_clearance";
    return verdict;
  }
  if (config.accept_max_speed_ratio > 0) JudgeLimits(plan.trajectory, config, &verdict);
  return verdict;
}

}  // namespace warmstart::sim
