#include "sim/flight_metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/summary_statistics.h"
#include "sim/flight.h"

namespace warmstart::sim {
namespace {

// Of no replans: 0 in the record.
double Median(const std::vector<double>& values) { return MedianOr(values, 0.0); }
double Mean(const std::vector<double>& values) { return MeanOr(values, 0.0); }

}  // namespace

void FlightMetrics::Add(double t_s, const Eigen::Vector3d& position_m,
                        const Eigen::Vector3d& velocity_mps, double clearance_m,
                        double max_speed_mps) {
  const double v_max = max_speed_mps;
  if (have_sample_) path_length_m_ += (position_m - last_sample_position_).norm();
  last_sample_position_ = position_m;
  have_sample_ = true;
  const double speed_excess = std::max(0.0, velocity_mps.squaredNorm() - v_max * v_max);
  speed_penalty_ += speed_excess * speed_excess * speed_excess;
  const double gap = std::max(0.0, safe_distance_m_ - clearance_m);
  clearance_penalty_ += obstacle_weight_ * gap * gap * gap;
  min_clearance_m_ = std::min(min_clearance_m_, clearance_m);
  // The paper text's metric: the state every 0.5 s, length + speed + clearance penalties with
  // equal weights (the reference code's analysis weighs clearance by 100, every 0.1 s).
  if (t_s >= next_paper_sample_s_ - 1e-9) {
    if (have_paper_sample_) {
      paper_text_cost_ += (position_m - last_paper_sample_position_).norm();
    }
    last_paper_sample_position_ = position_m;
    have_paper_sample_ = true;
    paper_text_cost_ += speed_excess * speed_excess * speed_excess + gap * gap * gap;
    next_paper_sample_s_ += kPaperTextSampleIntervalS;
  }
  ++samples_;
}

void FlightMetrics::AddTracking(double position_sq_error_m2, double velocity_sq_error_m2ps2) {
  position_sq_error_ += position_sq_error_m2;
  velocity_sq_error_ += velocity_sq_error_m2ps2;
  ++tracking_samples_;
}

void FlightMetrics::WriteTo(FlightResult* result) const {
  result->path_length_m = path_length_m_;
  result->cost_speed_penalty = speed_penalty_;
  result->cost_clearance_penalty = clearance_penalty_;
  result->trajectory_cost = path_length_m_ + speed_penalty_ + clearance_penalty_;
  result->trajectory_cost_paper_text = paper_text_cost_;
  result->min_clearance_m = samples_ > 0 ? min_clearance_m_ : 0.0;
  if (tracking_samples_ > 0) {
    result->tracking_rmse_position_m = std::sqrt(position_sq_error_ / tracking_samples_);
    result->tracking_rmse_velocity_mps = std::sqrt(velocity_sq_error_ / tracking_samples_);
  }
}

void SummarizeReplans(FlightResult* result) {
  result->replans = static_cast<int>(result->replan_log.size());
  std::vector<double> wall, cpu, iterations, total_iterations, evaluations, attempts, init_ms,
      opt_ms;
  double opt_ms_sum = 0, total_iterations_sum = 0, evaluations_sum = 0;
  for (const auto& r : result->replan_log) {
    wall.push_back(r.total_wall_ms);
    cpu.push_back(r.total_cpu_ms);
    iterations.push_back(r.iterations);
    total_iterations.push_back(r.total_iterations);
    evaluations.push_back(r.evaluations);
    attempts.push_back(r.attempts);
    init_ms.push_back(r.init_wall_ms);
    opt_ms.push_back(r.opt_wall_ms);
    if (r.attempts > 1) ++result->retried_replans;
    if (!r.stop_reason.empty()) ++result->stop_reasons[r.stop_reason];
    opt_ms_sum += r.opt_wall_ms;
    total_iterations_sum += r.total_iterations;
    evaluations_sum += r.evaluations;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result->mean_evaluations = Mean(evaluations);
  result->mean_attempts = Mean(attempts);
  result->mean_init_time_ms = Mean(init_ms);
  result->mean_opt_time_ms = Mean(opt_ms);
  result->opt_time_per_iteration_ms =
      total_iterations_sum > 0 ? opt_ms_sum / total_iterations_sum : nan;
  result->opt_time_per_evaluation_ms = evaluations_sum > 0 ? opt_ms_sum / evaluations_sum : nan;
  result->mean_replan_time_ms = Mean(wall);
  result->median_replan_time_ms = Median(wall);
  result->mean_replan_cpu_ms = Mean(cpu);
  result->median_replan_cpu_ms = Median(cpu);
  result->mean_iterations = Mean(iterations);
  result->median_iterations = Median(iterations);
  result->mean_total_iterations = Mean(total_iterations);
}

}  // namespace warmstart::sim
