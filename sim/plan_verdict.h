#pragma once

// The acceptance rule a flight applies to every plan before it splices it into the reference;
// `warmstart solve`, the solves sweep and the stress benchmark judge their plans by it too, so
// that "accepted" means the same everywhere (docs/sim.md).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/map_view.h"
#include "planning/planner.h"
#include "sim/flight_config.h"

namespace warmstart::sim {

// How a flight (and `warmstart solve`, and the solves sweep) judges a plan before using it:
// rejected as "planner_failed" (no trajectory), "non_finite" (a non-finite coefficient or
// duration, or no duration), "map_clearance" when its clearance in `map` (sampled every 0.05 s,
// end point included) is below config.accept_min_clearance_m, or "limits" when
// config.accept_max_speed_ratio > 0 and its peak speed (same samples) exceeds that ratio times
// the optimizer's max_speed_mps (the acceleration likewise, when max_acceleration_mps2 > 0);
// accepted otherwise. min_map_clearance_m is that clearance (0 when the plan did not get that
// far), max_speed_mps and max_acceleration_mps2 the peaks (0 likewise).
struct PlanVerdict {
  std::string reject_reason;  // "" when accepted
  double min_map_clearance_m = 0;
  double max_speed_mps = 0;
  double max_acceleration_mps2 = 0;
  bool accepted() const { return reject_reason.empty(); }
};
PlanVerdict JudgePlan(const PlanResult& plan, const MapView& map, const FlightConfig& config);

// Positions along `trajectory` every `step_s` from its start, its end point included (none when
// it is empty): what JudgePlan checks the clearance on, and what a flight's trace keeps.
std::vector<Eigen::Vector3d> SamplePositions(const Trajectory& trajectory, double step_s);

}  // namespace warmstart::sim
