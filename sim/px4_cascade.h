#pragma once

// PX4's multicopter offboard cascade as v1.13/v1.14 ship it (PX4/PX4-Autopilot: mc_pos_control
// PositionControl, mc_att_control AttitudeControl, mc_rate_control RateControl, control_allocator
// pseudo-inverse with sequential desaturation), written here from their documented behaviour:
//   position:  P on position (MPC_XY_P, MPC_Z_P) plus the velocity feedforward, then a velocity
//              PID whose D acts on the measured velocity's derivative low-passed (MPC_VELD_LP),
//              plus the acceleration feedforward; the acceleration becomes a thrust direction
//              (tilt-limited, MPC_TILTMAX_AIR) and a collective scaled so that the hover thrust
//              gives 1 g; vertical thrust before horizontal, with a horizontal margin
//              (MPC_THR_XY_MARG); integrator anti-windup as PX4 (vertical: stop at the thrust
//              limits; horizontal: tracking anti-windup);
//   attitude:  the quaternion P law with a reduced-attitude split that weighs yaw by
//              MC_YAW_WEIGHT; rate set-points limited to MC_*RATE_MAX;
//   rates:     PID on normalised torque, on the gyro low-passed (IMU_GYRO_CUTOFF), D on the raw
//              gyro's derivative low-passed (IMU_DGYRO_CUTOFF), the integral faded at large errors and
//              limited (MC_*R_INT_LIM);
//   mixing:    the pseudo-inverse of PX4's own model of the Iris geometry (CA_ROTORn_*, which
//              differs from the simulated one), normalised as PX4 does; desaturated as with
//              MC_AIRMODE 0: the collective only lowered, then roll and pitch reduced; yaw last
//              and reduced first. PX4 assumes thrust linear in the
//              output (THR_MDL_FAC 0); the plant's thrust is quadratic in rotor speed.
// Each loop runs at its own rate on the simulation clock and holds its output in between.
// Frames: world z up, body x forward, y left, z up (PX4's NED / FRD conventions are converted
// where they matter: the mixer). The hover thrust is the plant's true hover output (PX4's
// hover-thrust estimator converges to it; it starts at 0.5).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "common/config_archive.h"
#include "sim/controller.h"
#include "sim/iris_plant.h"

namespace warmstart::sim {

// Section "px4" of a flight config (used when vehicle.model is "px4-iris"); keys are PX4's
// parameter names in lower case, with units. Defaults: PX4 v1.13/v1.14 (docs/sim.md).
struct Px4Params {
  double mpc_xy_p = 0.95, mpc_z_p = 1.0;  // 1/s
  double mpc_xy_vel_p_acc = 1.8, mpc_xy_vel_i_acc = 0.4, mpc_xy_vel_d_acc = 0.2;
  double mpc_z_vel_p_acc = 4.0, mpc_z_vel_i_acc = 2.0, mpc_z_vel_d_acc = 0.0;
  double mpc_veld_lp_hz = 5.0;       // low-pass of the velocity derivative (the D term)
  double mpc_tiltmax_air_deg = 45;   // tilt limit (the velocity limits MPC_XY_VEL_MAX 12 m/s and
                                     // MPC_Z_VEL_MAX_UP/DN 3 / 1.5 m/s are not modelled: flights
                                     // plan at 1 m/s)
  double mpc_thr_min = 0.12, mpc_thr_max = 1.0;  // collective thrust limits (normalised)
  double mpc_thr_xy_marg = 0.3;      // horizontal thrust kept when the vertical saturates
  double mpc_thr_hover = 0;          // 0: the vehicle's true hover output
  double mc_roll_p = 6.5, mc_pitch_p = 6.5, mc_yaw_p = 2.8;  // 1/s
  double mc_yaw_weight = 0.4;
  double mc_rollrate_max_dps = 220, mc_pitchrate_max_dps = 220, mc_yawrate_max_dps = 200;
  Eigen::Vector3d mc_rate_p{0.15, 0.15, 0.2};    // MC_ROLLRATE_P, MC_PITCHRATE_P, MC_YAWRATE_P
  Eigen::Vector3d mc_rate_i{0.2, 0.2, 0.1};      // ..._I
  Eigen::Vector3d mc_rate_d{0.003, 0.003, 0.0};  // ..._D
  Eigen::Vector3d mc_rate_int_lim{0.3, 0.3, 0.3};
  double imu_gyro_cutoff_hz = 30;   // 2nd-order low-pass of the rates the rate loop sees
  double imu_dgyro_cutoff_hz = 30;  // 2nd-order low-pass of their derivative (the D term)
  // PX4's model of the Iris (airframe 10015_gazebo-classic_iris), FRD, motor order as the plant.
  std::array<double, 4> ca_rotor_px_m{0.1515, -0.1515, 0.1515, -0.1515};
  std::array<double, 4> ca_rotor_py_m{0.245, -0.1875, -0.245, 0.1875};
  std::array<double, 4> ca_rotor_km_m{0.05, 0.05, -0.05, -0.05};
  // Loop rates. PX4 SITL runs the rate loop at up to 400 Hz, attitude up to 200 Hz and position
  // at about 100 Hz; the defaults follow the single 250 Hz (docs/sim.md).
  double position_loop_rate_hz = 250, attitude_loop_rate_hz = 250, rate_loop_rate_hz = 250;
  // A pure delay of the motor outputs (actuator and simulator transport): a free knob.
  double actuator_delay_s = 0;

  template <class Archive>
  void Serialize(Archive* a);
  void Validate(double dynamics_step_s) const;  // InputError naming "px4.<key>"
};

class Px4Cascade {
 public:
  Px4Cascade(Px4Params params, double hover_output, double gravity_mps2, double dynamics_step_s);

  // One dynamics step at sim time t_s: runs every loop that is due and returns the motor outputs
  // (PX4's order) to hold over the step. `input` is what PX4 sees: its position and velocity
  // estimate and the attitude and body rates.
  MotorOutputs StepPosition(double t_s, const Setpoint& setpoint, const ControllerInput& input);
  // The same from an attitude set-point (body to world) and a collective thrust (normalised),
  // or from body-rate set-points (rad/s): for the step-response tests.
  MotorOutputs StepAttitude(double t_s, const Eigen::Quaterniond& attitude_setpoint,
                            double thrust, const ControllerInput& input);
  MotorOutputs StepRates(double t_s, const Eigen::Vector3d& rate_setpoint_radps, double thrust,
                         const ControllerInput& input);

  double hover_output() const { return hover_; }
  const Eigen::Vector3d& velocity_integral() const { return velocity_integral_; }
  const Eigen::Vector3d& rate_integral() const { return rate_integral_; }
  double tilt_setpoint_rad() const;

 private:
  // Second-order Butterworth low-pass, run at the dynamics step.
  class LowPass2 {
   public:
    void Configure(double cutoff_hz, double sample_hz);
    Eigen::Vector3d Apply(const Eigen::Vector3d& x);

   private:
    bool bypass_ = true, primed_ = false;
    double b0_ = 1, b1_ = 0, b2_ = 0, a1_ = 0, a2_ = 0;
    Eigen::Vector3d d1_ = Eigen::Vector3d::Zero(), d2_ = Eigen::Vector3d::Zero();
  };
  // The loop a Step* call enters at; every loop below it runs too.
  enum class Entry { kPosition, kAttitude, kRates };
  MotorOutputs RunLoops(double t_s, Entry entry, const Setpoint* setpoint,
                        const ControllerInput& input);
  bool Due(double t_s, double* next_s, double rate_hz) const;
  void PositionLoop(const Setpoint& setpoint, const ControllerInput& input);
  void AttitudeLoop(const ControllerInput& input);
  void RateLoop(const ControllerInput& input);
  void FilterRates(const ControllerInput& input);
  MotorOutputs Mix(const Eigen::Vector3d& torque_flu, double thrust) const;
  MotorOutputs Delayed(const MotorOutputs& outputs);

  Px4Params params_;
  double hover_, gravity_mps2_, dt_s_;
  Eigen::Matrix4d mix_;  // columns roll, pitch, yaw, thrust (FRD, normalised); rows motors
  double next_position_s_ = 0, next_attitude_s_ = 0, next_rate_s_ = 0;
  // Held loop outputs.
  Eigen::Quaterniond attitude_setpoint_ = Eigen::Quaterniond::Identity();
  double thrust_setpoint_ = 0;
  Eigen::Vector3d rate_setpoint_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_setpoint_ = Eigen::Vector3d::Zero();
  // Loop states.
  Eigen::Vector3d velocity_integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_velocity_ = Eigen::Vector3d::Zero(), velocity_derivative_ = Eigen::Vector3d::Zero();
  bool have_velocity_ = false;
  Eigen::Vector3d rate_integral_ = Eigen::Vector3d::Zero();
  LowPass2 gyro_filter_, gyro_derivative_filter_;
  Eigen::Vector3d filtered_rates_ = Eigen::Vector3d::Zero(), rate_derivative_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_rates_ = Eigen::Vector3d::Zero();
  bool have_rates_ = false;
  std::vector<MotorOutputs> delay_line_;  // ring of actuator_delay_s / dt steps
  size_t delay_index_ = 0;
};

template <class Archive>
void Px4Params::Serialize(Archive* a) {
  a->Visit("mpc_xy_p", &mpc_xy_p, NonNegative());
  a->Visit("mpc_z_p", &mpc_z_p, NonNegative());
  a->Visit("mpc_xy_vel_p_acc", &mpc_xy_vel_p_acc, Positive());
  a->Visit("mpc_xy_vel_i_acc", &mpc_xy_vel_i_acc, NonNegative());
  a->Visit("mpc_xy_vel_d_acc", &mpc_xy_vel_d_acc, NonNegative());
  a->Visit("mpc_z_vel_p_acc", &mpc_z_vel_p_acc, Positive());
  a->Visit("mpc_z_vel_i_acc", &mpc_z_vel_i_acc, NonNegative());
  a->Visit("mpc_z_vel_d_acc", &mpc_z_vel_d_acc, NonNegative());
  a->Visit("mpc_veld_lp_hz", &mpc_veld_lp_hz, Positive());
  a->Visit("mpc_tiltmax_air_deg", &mpc_tiltmax_air_deg, Positive());
  a->Visit("mpc_thr_min", &mpc_thr_min, NonNegative());
  a->Visit("mpc_thr_max", &mpc_thr_max, Positive());
  a->Visit("mpc_thr_xy_marg", &mpc_thr_xy_marg, NonNegative());
  a->Visit("mpc_thr_hover", &mpc_thr_hover, NonNegative());
  a->Visit("mc_roll_p", &mc_roll_p, Positive());
  a->Visit("mc_pitch_p", &mc_pitch_p, Positive());
  a->Visit("mc_yaw_p", &mc_yaw_p, Positive());
  a->Visit("mc_yaw_weight", &mc_yaw_weight, Positive());
  a->Visit("mc_rollrate_max_dps", &mc_rollrate_max_dps, Positive());
  a->Visit("mc_pitchrate_max_dps", &mc_pitchrate_max_dps, Positive());
  a->Visit("mc_yawrate_max_dps", &mc_yawrate_max_dps, Positive());
  a->Visit("mc_rate_p", &mc_rate_p, NonNegative());
  a->Visit("mc_rate_i", &mc_rate_i, NonNegative());
  a->Visit("mc_rate_d", &mc_rate_d, NonNegative());
  a->Visit("mc_rate_int_lim", &mc_rate_int_lim, NonNegative());
  a->Visit("imu_gyro_cutoff_hz", &imu_gyro_cutoff_hz, NonNegative());
  a->Visit("imu_dgyro_cutoff_hz", &imu_dgyro_cutoff_hz, NonNegative());
  a->Visit("ca_rotor_px_m", &ca_rotor_px_m);
  a->Visit("ca_rotor_py_m", &ca_rotor_py_m);
  a->Visit("ca_rotor_km_m", &ca_rotor_km_m);
  a->Visit("position_loop_rate_hz", &position_loop_rate_hz, Positive());
  a->Visit("attitude_loop_rate_hz", &attitude_loop_rate_hz, Positive());
  a->Visit("rate_loop_rate_hz", &rate_loop_rate_hz, Positive());
  a->Visit("actuator_delay_s", &actuator_delay_s, NonNegative());
}

}  // namespace warmstart::sim
