#pragma once

// A stand-in for PX4's EKF2 as the flight sees it: the true position and velocity plus
// first-order Gauss-Markov errors (per axis, stationary standard deviations sigma and time
// constant tau; position and velocity errors independent). Two taps of the one error process:
//   - the controller's, every dynamics step with no delay (EKF2's output predictor runs at the
//     IMU rate);
//   - the planner node's, published at a fixed rate (MAVROS odometry, 30 Hz in PX4's onboard
//     MAVLink mode) and seen `delay` later.
// The error model and its default sizes (1 cm, 2 cm/s, 1 s) are assumptions, not measurements
// of EKF2 (docs/sim.md).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <random>

namespace warmstart::sim {

struct EstimateSample {
  double stamp_s = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
};

class GaussMarkovEstimator {
 public:
  GaussMarkovEstimator(double position_sigma_m, double velocity_sigma_mps, double time_constant_s,
                       double publish_rate_hz, double delay_s, uint64_t seed);

  // At sim time t_s with the true state: publishes a node sample when one is due.
  void Publish(double t_s, const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_mps);
  // Advances the error process by dt_s.
  void Advance(double dt_s);
  // The controller's estimate of the true state now.
  void ControllerEstimate(const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_mps,
                          Eigen::Vector3d* estimated_position_m,
                          Eigen::Vector3d* estimated_velocity_mps) const;
  // The node's latest sample visible at t_s (stamp <= t_s - delay); false before the first.
  bool NodeEstimate(double t_s, EstimateSample* sample) const;

  const Eigen::Vector3d& position_error_m() const { return position_error_m_; }
  const Eigen::Vector3d& velocity_error_mps() const { return velocity_error_mps_; }

 private:
  double position_sigma_m_, velocity_sigma_mps_, time_constant_s_, publish_period_s_, delay_s_;
  std::mt19937_64 rng_;
  Eigen::Vector3d position_error_m_, velocity_error_mps_;
  double next_publish_s_ = 0;
  std::deque<EstimateSample> published_;  // oldest first; front is the latest visible one
};

}  // namespace warmstart::sim
