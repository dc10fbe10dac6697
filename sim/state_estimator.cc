#include "sim/state_estimator.h"

#include <cmath>

#include "common/random.h"

namespace warmstart::sim {

GaussMarkovEstimator::GaussMarkovEstimator(double position_sigma_m, double velocity_sigma_mps,
                                           double time_constant_s, double publish_rate_hz,
                                           double delay_s, uint64_t seed)
    : position_sigma_m_(position_sigma_m),
      velocity_sigma_mps_(velocity_sigma_mps),
      time_constant_s_(time_constant_s),
      publish_period_s_(1.0 / publish_rate_hz),
      delay_s_(delay_s),
      rng_(seed) {
  // Start in the stationary distribution.
  for (int i = 0; i < 3; ++i) position_error_m_(i) = position_sigma_m_ * StandardNormal(rng_);
  for (int i = 0; i < 3; ++i) velocity_error_mps_(i) = velocity_sigma_mps_ * StandardNormal(rng_);
}

void GaussMarkovEstimator::Publish(double t_s, const Eigen::Vector3d& position_m,
                                   const Eigen::Vector3d& velocity_mps) {
  if (t_s >= next_publish_s_ - 1e-9) {
    EstimateSample sample;
    sample.stamp_s = t_s;
    ControllerEstimate(position_m, velocity_mps, &sample.position_m, &sample.velocity_mps);
    published_.push_back(sample);
    next_publish_s_ += publish_period_s_;
  }
  while (published_.size() >= 2 && published_[1].stamp_s <= t_s - delay_s_ + 1e-9) {
    published_.pop_front();
  }
}

void GaussMarkovEstimator::Advance(double dt_s) {
  // Exact discretisation: the stationary variance holds for any step.
  const double decay = std::exp(-dt_s / time_constant_s_);
  const double drive = std::sqrt(1 - decay * decay);
  for (int i = 0; i < 3; ++i) {
    position_error_m_(i) = decay * position_error_m_(i) + position_sigma_m_ * drive * StandardNormal(rng_);
  }
  for (int i = 0; i < 3; ++i) {
    velocity_error_mps_(i) =
        decay * velocity_error_mps_(i) + velocity_sigma_mps_ * drive * StandardNormal(rng_);
  }
}

void GaussMarkovEstimator::ControllerEstimate(const Eigen::Vector3d& position_m,
                                              const Eigen::Vector3d& velocity_mps,
                                              Eigen::Vector3d* estimated_position_m,
                                              Eigen::Vector3d* estimated_velocity_mps) const {
  *estimated_position_m = position_m + position_error_m_;
  *estimated_velocity_mps = velocity_mps + velocity_error_mps_;
}

bool GaussMarkovEstimator::NodeEstimate(double t_s, EstimateSample* sample) const {
  if (published_.empty() || published_.front().stamp_s > t_s - delay_s_ + 1e-9) return false;
  *sample = published_.front();
  return true;
}

}  // namespace warmstart::sim
