#pragma once

// The vehicle one flight flies and what is seen of it: the ideal quadrotor with the tracking
// controller, or the px4-iris plant under PX4's cascade (with Dryden wind when it is on); and the
// position and velocity the controller and the planner node see (truth plus white noise, or the
// Gauss-Markov estimator). The flight loop (sim/flight.cc) drives it.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>

#include "sim/controller.h"
#include "sim/dryden_wind.h"
#include "sim/flight_config.h"
#include "sim/iris_plant.h"
#include "sim/px4_cascade.h"
#include "sim/quadrotor.h"
#include "sim/state_estimator.h"

namespace warmstart::sim {

class FlightVehicle {
 public:
  // The ideal vehicle of `config` (at rest until Reset); `estimate_noise_seed` seeds the white
  // estimate noise. `config` must outlive the vehicle.
  FlightVehicle(const FlightConfig& config, uint64_t estimate_noise_seed);

  // Hovers at `position_m` facing `yaw_rad`; builds, as `config` asks, the px4-iris plant and
  // its cascade, the wind (seeded by `wind_seed`) and the Gauss-Markov estimator (seeded by
  // `gauss_markov_seed`).
  void Reset(const Eigen::Vector3d& position_m, double yaw_rad, uint64_t wind_seed,
             uint64_t gauss_markov_seed);

  // The true state of whichever vehicle flies.
  const QuadrotorState& Truth() const { return iris_ ? iris_->state() : ideal_.state(); }

  // The estimator receives the true state at sim time t (no-op without one).
  void PublishTruth(double t);
  // What the controller sees of the position and velocity.
  void ControllerEstimate(Eigen::Vector3d* position, Eigen::Vector3d* velocity);
  // What the planner node sees at t: the latest odometry sample it has received (the
  // controller's estimate before the first).
  void NodeEstimate(double t, Eigen::Vector3d* position, Eigen::Vector3d* velocity);

  // One dynamics step of dt at sim time t toward `setpoint`, then the estimator advances by dt.
  // Throws std::runtime_error when the state becomes non-finite.
  void Step(double t, double dt, const Setpoint& setpoint);

 private:
  // The white-noise estimate: true values plus the configured noise.
  void Estimate(Eigen::Vector3d* position, Eigen::Vector3d* velocity);

  const FlightConfig& config_;
  Quadrotor ideal_;  // the ideal vehicle
  TrackingController controller_;
  std::unique_ptr<IrisPlant> iris_;  // the px4-iris vehicle (with px4_, and wind_ when on)
  std::unique_ptr<Px4Cascade> px4_;
  std::unique_ptr<DrydenWind> wind_;
  std::unique_ptr<GaussMarkovEstimator> estimator_;  // estimate_model gauss-markov
  std::mt19937_64 noise_rng_;
};

}  // namespace warmstart::sim
