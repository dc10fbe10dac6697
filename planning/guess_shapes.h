#pragma once

// Shapes every initializer builds guesses from: baseline durations, clamping into the optimizer's
// time bounds, straight-line waypoints.

#include <functional>

#include <Eigen/Core>

#include "common/initial_guess.h"
#include "planning/initializer.h"

namespace warmstart {

// Durations for M pieces summing to total_s: equal, the first and last 1.5x longer (M >= 2).
Eigen::VectorXd BaselineDurations(int piece_count, double total_s);
// The durations clamped into the optimizer's time bounds [min, max] of the observation.
Eigen::VectorXd ClampDurations(const Observation& obs, const Eigen::VectorXd& durations_s);
// M - 1 waypoints evenly spaced on the start-target segment (D rows).
Eigen::MatrixXd StraightWaypoints(const Observation& obs);
// M - 1 waypoints at arc-length fractions i / M along a polyline (D x N points, N >= 1). When
// vertex_times (N) is given, waypoint_times (M - 1) receives the times interpolated likewise.
Eigen::MatrixXd WaypointsAlongPolyline(const Eigen::MatrixXd& polyline, int piece_count,
                                       const Eigen::VectorXd* vertex_times = nullptr,
                                       Eigen::VectorXd* waypoint_times = nullptr);
double PolylineLength(const Eigen::MatrixXd& polyline);
// Greedy line-of-sight shortcutting of a polyline (D x N): from each kept vertex, jump to the
// farthest following vertex whose straight segment is free, checked every check_step_m.
Eigen::MatrixXd ShortcutPolyline(const Eigen::MatrixXd& polyline,
                                 const std::function<bool(const Eigen::VectorXd&)>& is_free,
                                 double check_step_m);
// The paper's Baseline guess: StraightWaypoints, with BaselineDurations totalling
// `total_duration_s` (0: the start-target distance at the speed limit), clamped into the time
// bounds. The uniform initializer returns it; the planner falls back to it.
InitialGuess UniformGuess(const Observation& obs, double total_duration_s = 0);
// Unit vector in the horizontal plane, 90 degrees left of the start-target direction (D rows).
Eigen::VectorXd LeftNormal(const Observation& obs);

}  // namespace warmstart
