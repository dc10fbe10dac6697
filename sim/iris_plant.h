#pragma once

// The Iris quadrotor of PX4's Gazebo simulation (PX4/PX4-SITL_gazebo-classic, models/iris and
// src/gazebo_motor_model.cpp), as a rigid body with four rotors that each have:
//   - a rotor speed that follows its reference with a first-order lag, faster up than down;
//   - thrust k w|w| along the rotor axis, faded linearly to 0 at 25 m/s axial air speed;
//   - a reaction (yaw) moment 0.06 x thrust against the spin direction;
//   - rotor drag -|w| c_d v_perp at the rotor (the air velocity perpendicular to its axis) and a
//     rolling moment -|w| c_r v_perp.
// There is no body drag (the SDF's velocity decay is empty): all drag comes from the rotors, and
// nothing feeds it forward. Motor commands are PX4's normalised outputs u in [0, 1], turned into
// a rotor speed reference w_ref = 1000 u + 100 rad/s (the Gazebo plugin's actuator scaling),
// capped at 1100 rad/s. World frame z up; body frame x forward, y left, z up.
//
// Integration: the rigid body by RK4 with the rotor speeds held over the step; the rotor speeds
// by the plugin's exact discrete first-order filter once per step, after the forces were taken
// from the speeds before the update (the plugin's order).

#include <Eigen/Core>
#include <array>

#include "common/config_archive.h"
#include "sim/quadrotor.h"

namespace warmstart::sim {

// Section "iris" of a flight config (used when vehicle.model is "px4-iris"). Defaults and their
// sources: docs/sim.md, "The px4-iris vehicle".
struct IrisParams {
  double mass_kg = 1.56;  // iris base 1.5 + IMU 0.015 + 4 rotors x 0.005 + GPS 0.015 + depth
                          // camera 0.01 (iris.sdf.jinja, gps.sdf, depth_camera.sdf.jinja)
  Eigen::Vector3d inertia_kgm2{0.029125, 0.029125, 0.055225};  // base link (iris.sdf.jinja)
  // Rotor hub positions in the body frame, in PX4's motor order: front-right, rear-left,
  // front-left, rear-right (iris.sdf.jinja rotor_0..3; not a symmetric X).
  std::array<double, 4> rotor_x_m{0.13, -0.13, 0.13, -0.13};
  std::array<double, 4> rotor_y_m{-0.22, 0.20, 0.22, -0.20};
  double rotor_height_m = 0.023;
  std::array<double, 4> rotor_spin{1, 1, -1, -1};  // +1 counterclockwise seen from above
  double motor_constant = 5.84e-6;               // thrust per (rad/s)^2, N
  double moment_constant_m = 0.06;               // yaw moment / thrust
  double motor_time_constant_up_s = 0.0125;      // rotor speed lag while speeding up
  double motor_time_constant_down_s = 0.025;     // ... while slowing down
  double max_rotor_speed_radps = 1100;           // cap on the speed reference
  double actuator_scale_radps = 1000;            // w_ref = scale * u + offset
  double actuator_offset_radps = 100;
  double rotor_drag_coefficient = 1.75e-4;      // N per (rad/s) per (m/s)
  double rolling_moment_coefficient = 1e-6;     // N m per (rad/s) per (m/s)
  double axial_fade_speed_mps = 25;             // thrust fades to 0 at this axial air speed

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("mass_kg", &mass_kg, Positive());
    a->Visit("inertia_kgm2", &inertia_kgm2, Positive());
    a->Visit("rotor_x_m", &rotor_x_m);
    a->Visit("rotor_y_m", &rotor_y_m);
    a->Visit("rotor_height_m", &rotor_height_m);
    a->Visit("rotor_spin", &rotor_spin);
    a->Visit("motor_constant", &motor_constant, Positive());
    a->Visit("moment_constant_m", &moment_constant_m, NonNegative());
    a->Visit("motor_time_constant_up_s", &motor_time_constant_up_s, Positive());
    a->Visit("motor_time_constant_down_s", &motor_time_constant_down_s, Positive());
    a->Visit("max_rotor_speed_radps", &max_rotor_speed_radps, Positive());
    a->Visit("actuator_scale_radps", &actuator_scale_radps, Positive());
    a->Visit("actuator_offset_radps", &actuator_offset_radps, NonNegative());
    a->Visit("rotor_drag_coefficient", &rotor_drag_coefficient, NonNegative());
    a->Visit("rolling_moment_coefficient", &rolling_moment_coefficient, NonNegative());
    a->Visit("axial_fade_speed_mps", &axial_fade_speed_mps, Positive());
  }
  // Throws InputError naming the key ("iris.<key>") of the first invalid field.
  void Validate() const;
};

using MotorOutputs = std::array<double, 4>;  // PX4's normalised outputs, PX4's motor order

class IrisPlant {
 public:
  IrisPlant(IrisParams params, double gravity_mps2);

  // Hover at `position_m` with heading `yaw_rad`: zero velocity, every rotor at the hover speed.
  void ResetHover(const Eigen::Vector3d& position_m, double yaw_rad);
  // Advances by dt_s with the outputs held (clamped to [0, 1]) in a wind of `wind_mps` (world).
  void Step(const MotorOutputs& outputs, double dt_s,
            const Eigen::Vector3d& wind_mps = Eigen::Vector3d::Zero());

  // Rigid-body state; rotor_thrusts_n holds the rotors' thrusts at the current speeds.
  const QuadrotorState& state() const { return state_; }
  QuadrotorState& mutable_state() { return state_; }
  const std::array<double, 4>& rotor_speeds_radps() const { return rotor_speeds_radps_; }
  const IrisParams& params() const { return params_; }
  double HoverRotorSpeedRadps() const;
  double HoverOutput() const;  // u that holds the hover speed
  // Force and torque on the body (body frame) at a state, for tests.
  void Wrench(const Eigen::Vector3d& velocity_mps, const Eigen::Quaterniond& attitude,
              const Eigen::Vector3d& angular_velocity_radps, const Eigen::Vector3d& wind_mps,
              Eigen::Vector3d* force_body_n, Eigen::Vector3d* torque_body_nm) const;

 private:
  using Vector13 = Eigen::Matrix<double, 13, 1>;  // p(3) v(3) q(4: w x y z) omega(3)
  Vector13 Derivative(const Vector13& x, const Eigen::Vector3d& wind_mps) const;

  IrisParams params_;
  double gravity_mps2_;
  QuadrotorState state_;
  std::array<double, 4> rotor_speeds_radps_{0, 0, 0, 0};
};

}  // namespace warmstart::sim
