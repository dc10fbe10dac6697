#include "sim/flight_vehicle.h"

#include <stdexcept>
#include <string>

#include "common/random.h"

namespace warmstart::sim {

FlightVehicle::FlightVehicle(const FlightConfig& config, uint64_t estimate_noise_seed)
    : config_(config),
      ideal_(config.vehicle),
      controller_(config.controller, config.vehicle),
      noise_rng_(estimate_noise_seed) {}

void FlightVehicle::Reset(const Eigen::Vector3d& position_m, double yaw_rad, uint64_t wind_seed,
                          uint64_t gauss_markov_seed) {
  ideal_.ResetHover(position_m, yaw_rad);
  if (config_.vehicle.model == VehicleModel::kPx4Iris) {
    iris_ = std::make_unique<IrisPlant>(config_.iris, config_.vehicle.gravity_mps2);
    iris_->ResetHover(position_m, yaw_rad);
    px4_ = std::make_unique<Px4Cascade>(config_.px4, iris_->HoverOutput(),
                                        config_.vehicle.gravity_mps2, config_.dynamics_step_s);
    if (config_.wind.enabled) wind_ = std::make_unique<DrydenWind>(config_.wind, wind_seed);
  }
  if (config_.estimate_model == EstimateModel::kGaussMarkov) {
    estimator_ = std::make_unique<GaussMarkovEstimator>(
        config_.gm_position_sigma_m, config_.gm_velocity_sigma_mps, config_.gm_time_constant_s,
        config_.estimate_rate_hz, config_.estimate_delay_s, gauss_markov_seed);
  }
}

void FlightVehicle::PublishTruth(double t) {
  if (estimator_) estimator_->Publish(t, Truth().position_m, Truth().velocity_mps);
}

void FlightVehicle::Estimate(Eigen::Vector3d* position, Eigen::Vector3d* velocity) {
  const QuadrotorState& s = Truth();
  *position = s.position_m;
  *velocity = s.velocity_mps;
  if (config_.position_noise_stddev_m > 0) {
    for (int i = 0; i < 3; ++i)
      (*position)(i) += config_.position_noise_stddev_m * StandardNormal(noise_rng_);
  }
  if (config_.velocity_noise_stddev_mps > 0) {
    for (int i = 0; i < 3; ++i)
      (*velocity)(i) += config_.velocity_noise_stddev_mps * StandardNormal(noise_rng_);
  }
}

void FlightVehicle::ControllerEstimate(Eigen::Vector3d* position, Eigen::Vector3d* velocity) {
  if (!estimator_) return Estimate(position, velocity);
  estimator_->ControllerEstimate(Truth().position_m, Truth().velocity_mps, position, velocity);
}

void FlightVehicle::NodeEstimate(double t, Eigen::Vector3d* position, Eigen::Vector3d* velocity) {
  if (!estimator_) return Estimate(position, velocity);
  EstimateSample sample;
  if (!estimator_->NodeEstimate(t, &sample)) return ControllerEstimate(position, velocity);
  *position = sample.position_m;
  *velocity = sample.velocity_mps;
}

void FlightVehicle::Step(double t, double dt, const Setpoint& setpoint) {
  const QuadrotorState& s = Truth();
  ControllerInput input;
  ControllerEstimate(&input.position_m, &input.velocity_mps);
  input.attitude = s.attitude.toRotationMatrix();
  input.angular_velocity_radps = s.angular_velocity_radps;
  if (iris_) {
    const MotorOutputs outputs = px4_->StepPosition(t, setpoint, input);
    const Eigen::Vector3d wind =
        wind_ ? wind_->Step(dt, (s.velocity_mps - wind_->mean_mps()).norm())
              : Eigen::Vector3d::Zero();
    iris_->Step(outputs, dt, wind);
  } else {
    ideal_.Step(controller_.Compute(setpoint, input), dt);
  }
  if (!Truth().position_m.allFinite()) {
    throw std::runtime_error("vehicle state became non-finite at t = " + std::to_string(t));
  }
  if (estimator_) estimator_->Advance(dt);
}

}  // namespace warmstart::sim
