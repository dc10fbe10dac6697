#pragma once

// Cascaded tracking controller: a position / velocity loop with acceleration feedforward gives
// the desired force; geometric SO(3) attitude control (Lee, Leok, McClamroch 2010) turns the
// desired thrust direction and yaw into body torques; the mixer turns thrust and torques into
// rotor thrust commands.

#include <Eigen/Core>

#include "common/config_archive.h"
#include "sim/quadrotor.h"

namespace warmstart::sim {

struct ControllerGains {
  Eigen::Vector3d position_gain{6.0, 6.0, 8.0};  // 1/s^2, per world axis
  Eigen::Vector3d velocity_gain{4.5, 4.5, 5.0};  // 1/s
  // Attitude gains as natural frequencies / damping ratios (scaled by the inertia).
  double attitude_frequency_radps = 14.0;  // roll and pitch
  double yaw_frequency_radps = 5.0;
  double attitude_damping = 0.9;
  double max_tilt_deg = 35.0;    // limit on the thrust direction's tilt
  bool drag_feedforward = true;  // compensate the vehicle's linear drag at the
                                 // desired velocity

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("position_gain", &position_gain);
    a->Visit("velocity_gain", &velocity_gain);
    a->Visit("attitude_frequency_radps", &attitude_frequency_radps, Positive());
    a->Visit("yaw_frequency_radps", &yaw_frequency_radps, Positive());
    a->Visit("attitude_damping", &attitude_damping, Positive());
    a->Visit("max_tilt_deg", &max_tilt_deg, Positive());
    a->Visit("drag_feedforward", &drag_feedforward);
  }
};

// What the trajectory tracker receives (at the set-point rate).
struct Setpoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  double yaw_rad = 0;
};

// The state the controller acts on (position and velocity may be a noisy estimate).
struct ControllerInput {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Matrix3d attitude = Eigen::Matrix3d::Identity();            // body to world
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  // body
};

class TrackingController {
 public:
  TrackingController(ControllerGains gains, const VehicleParams& vehicle);

  // Desired wrench for the set-point.
  Wrench ComputeWrench(const Setpoint& setpoint, const ControllerInput& input) const;
  // Rotor thrust commands for the set-point (ComputeWrench through the mixer).
  RotorThrusts Compute(const Setpoint& setpoint, const ControllerInput& input) const;

  const ControllerGains& gains() const { return gains_; }

 private:
  ControllerGains gains_;
  VehicleParams vehicle_;
  Mixer mixer_;
};

}  // namespace warmstart::sim
