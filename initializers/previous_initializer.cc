#include "initializers/previous_initializer.h"

#include <cmath>

#include "planning/guess_shapes.h"
#include "planning/initializer_info.h"

namespace warmstart {

InitResult PreviousInitializer::Initialize(const Observation& obs, const Deadline& deadline) const {
  const Trajectory* previous = obs.previous;
  const double t0 = obs.previous_time_at_start_s;
  if (previous == nullptr || previous->empty() ||
      previous->duration_s() - t0 < config_.min_remaining_s) {
    InitResult result = fallback_.Initialize(obs, deadline);
    result.metrics["fallback_uniform"] = 1;
    return result;
  }
  const int dim = obs.dimension;
  // The remaining path, sampled finely with its times, then the straight extension.
  const double remaining_s = previous->duration_s() - t0;
  const int samples = std::max(2, static_cast<int>(std::ceil(remaining_s / 0.02)) + 1);
  Eigen::MatrixXd polyline(dim, samples + 1);
  Eigen::VectorXd times(samples + 1);
  polyline.col(0) = obs.start.position.head(dim);  // start exactly where the new plan starts
  times(0) = 0;
  for (int k = 1; k < samples; ++k) {
    const double t = remaining_s * k / (samples - 1);
    polyline.col(k) = previous->Evaluate(t0 + t, 0).head(dim);
    times(k) = t;
  }
  const Eigen::VectorXd end = polyline.col(samples - 1);
  const Eigen::VectorXd target = obs.target.position.head(dim);
  polyline.col(samples) = target;
  times(samples) = remaining_s + (target - end).norm() / obs.max_speed_mps;

  // Waypoints at arc-length fractions i/M, timed as the previous trajectory passed them.
  InitialGuess guess;
  Eigen::VectorXd waypoint_times;
  guess.waypoints = WaypointsAlongPolyline(polyline, obs.piece_count, &times, &waypoint_times);
  Eigen::VectorXd joint_times(obs.piece_count + 1);
  joint_times << 0, waypoint_times, times(samples);
  guess.durations_s = joint_times.tail(obs.piece_count) - joint_times.head(obs.piece_count);
  guess.durations_s = ClampDurations(obs, guess.durations_s);

  InitResult result;
  result.status = InitStatus::kOk;
  result.candidates.push_back(std::move(guess));
  result.metrics["fallback_uniform"] = 0;
  return result;
}

InitializerInfo PreviousInitializerInfo() {
  return MakeInitializerInfo<PreviousConfig, PreviousInitializer>(
      "previous", "Warm start: the previous trajectory's remainder, re-timed from the new start");
}

}  // namespace warmstart
