#pragma once

// The flight-quality metrics of one flight, accumulated sample by sample while it runs (flown
// path length, the speed and clearance penalties of the metric "reference" every
// sample_interval_s and of "paper-text" every 0.5 s, the smallest true clearance, the tracking
// errors), and the summary of its replans (means, medians, retries, stop reasons).

#include <Eigen/Core>
#include <limits>

namespace warmstart::sim {

struct FlightResult;

class FlightMetrics {
 public:
  // The clearance penalty's threshold and weight: flight.quality_safe_distance_m and
  // flight.quality_obstacle_weight.
  FlightMetrics(double safe_distance_m, double obstacle_weight)
      : safe_distance_m_(safe_distance_m), obstacle_weight_(obstacle_weight) {}

  // The true state at sample time t_s, its true clearance, and the optimizer's speed limit.
  void Add(double t_s, const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_mps,
           double clearance_m, double max_speed_mps);
  // One tracking sample: the squared position and velocity errors.
  void AddTracking(double position_sq_error_m2, double velocity_sq_error_m2ps2);

  // Sets path_length_m, trajectory_cost, trajectory_cost_paper_text, cost_speed_penalty,
  // cost_clearance_penalty, min_clearance_m (0 without samples) and the tracking RMSEs (left as
  // they are without tracking samples).
  void WriteTo(FlightResult* result) const;

 private:
  static constexpr double kPaperTextSampleIntervalS = 0.5;
  double safe_distance_m_, obstacle_weight_;
  bool have_sample_ = false;
  Eigen::Vector3d last_sample_position_ = Eigen::Vector3d::Zero();
  double path_length_m_ = 0, speed_penalty_ = 0, clearance_penalty_ = 0;
  double next_paper_sample_s_ = 0, paper_text_cost_ = 0;
  bool have_paper_sample_ = false;
  Eigen::Vector3d last_paper_sample_position_ = Eigen::Vector3d::Zero();
  double min_clearance_m_ = std::numeric_limits<double>::infinity();
  double position_sq_error_ = 0, velocity_sq_error_ = 0;
  int samples_ = 0;
  int tracking_samples_ = 0;
};

// Sums up result->replan_log into result: replans, retried_replans, stop_reasons, and the means
// and medians of the replan times, iterations, evaluations and attempts (0 without replans), and
// the optimizer time per iteration and per evaluation (NaN when there were none).
void SummarizeReplans(FlightResult* result);

}  // namespace warmstart::sim
