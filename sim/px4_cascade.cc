#include "sim/px4_cascade.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/math_constants.h"

namespace warmstart::sim {
namespace {

constexpr double kDegToRad = kPi / 180.0;
// The rate integral fades out as the rate error approaches this (RateControl's i_factor).
constexpr double kIntegralFadeRateRadps = 400 * kDegToRad;

// Shift along `direction` that brings every output of `u` into [low, high] (PX4's sequential
// desaturation gain: the sum of the largest shifts needed downward and upward).
double DesaturationGain(const Eigen::Vector4d& direction, const Eigen::Vector4d& u, double low,
                        double high) {
  double k_min = 0, k_max = 0;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(direction(i)) < 1e-6) continue;
    double k = 0;
    if (u(i) < low) k = (low - u(i)) / direction(i);
    else if (u(i) > high) k = (high - u(i)) / direction(i);
    else continue;
    k_min = std::min(k_min, k);
    k_max = std::max(k_max, k);
  }
  return k_min + k_max;
}

// Shifts `u` along `direction` into [low, high] as far as one shift can; with `only_down`, only a
// shift that lowers the outputs along a positive direction (a thrust reduction) is made.
void Desaturate(const Eigen::Vector4d& direction, double low, double high, Eigen::Vector4d* u,
                bool only_down = false) {
  const double gain = DesaturationGain(direction, *u, low, high);
  if (only_down && gain > 0) return;
  *u += gain * direction;
  // A second, halved shift balances the two sides when both saturate.
  *u += 0.5 * DesaturationGain(direction, *u, low, high) * direction;
}

// The thrust direction from the horizontal acceleration and gravity g, tilted at most
// `max_tilt_rad` from the vertical.
Eigen::Vector3d TiltLimitedDirection(const Eigen::Vector3d& acceleration, double g,
                                     double max_tilt_rad) {
  Eigen::Vector3d direction = Eigen::Vector3d(acceleration.x(), acceleration.y(), g).normalized();
  if (std::acos(std::clamp(direction.z(), -1.0, 1.0)) > max_tilt_rad) {
    const Eigen::Vector2d horizontal = direction.head<2>().normalized();
    direction << std::sin(max_tilt_rad) * horizontal, std::cos(max_tilt_rad);
  }
  return direction;
}

// Saturates `thrust` to mpc_thr_max, vertical before horizontal, keeping a horizontal margin of
// mpc_thr_xy_marg.
void LimitThrust(const Px4Params& k, Eigen::Vector3d* thrust) {
  const double kept_horizontal = std::min(thrust->head<2>().norm(), k.mpc_thr_xy_marg);
  const double max_vertical =
      std::sqrt(std::max(0.0, k.mpc_thr_max * k.mpc_thr_max - kept_horizontal * kept_horizontal));
  thrust->z() = std::min(thrust->z(), max_vertical);
  const double max_horizontal =
      std::sqrt(std::max(0.0, k.mpc_thr_max * k.mpc_thr_max - thrust->z() * thrust->z()));
  const double horizontal = thrust->head<2>().norm();
  if (horizontal > max_horizontal) thrust->head<2>() *= max_horizontal / horizontal;
}

// The attitude set-point: body z along the thrust, body x toward the yaw set-point.
Eigen::Quaterniond AttitudeFromThrust(const Eigen::Vector3d& thrust, double yaw_rad) {
  const Eigen::Vector3d z_body = thrust.norm() > 1e-9 ? thrust.normalized() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d y_course(-std::sin(yaw_rad), std::cos(yaw_rad), 0);
  Eigen::Vector3d x_body = y_course.cross(z_body);
  if (x_body.norm() < 1e-6) x_body = Eigen::Vector3d::UnitX();
  x_body.normalize();
  Eigen::Matrix3d R;
  R << x_body, z_body.cross(x_body), z_body;
  return Eigen::Quaterniond(R);
}

}  // namespace

void Px4Params::Validate(double dynamics_step_s) const {
  auto fail = [](const std::string& key, const std::string& expected, double got) {
    throw InputError("flight config: px4." + key + ": expected " + expected + ", got " +
                     nlohmann::json(got).dump());
  };
  if (mpc_thr_min >= mpc_thr_max) fail("mpc_thr_min", "a number < mpc_thr_max", mpc_thr_min);
  if (mpc_thr_max > 1) fail("mpc_thr_max", "a number <= 1", mpc_thr_max);
  if (mpc_tiltmax_air_deg >= 90) fail("mpc_tiltmax_air_deg", "an angle < 90", mpc_tiltmax_air_deg);
  if (mc_yaw_weight > 1) fail("mc_yaw_weight", "a number in (0, 1]", mc_yaw_weight);
  if (mpc_thr_hover >= 1) fail("mpc_thr_hover", "0 (the true hover output) or a number < 1", mpc_thr_hover);
  const double max_rate_hz = 1.0 / dynamics_step_s + 1e-6;
  if (position_loop_rate_hz > max_rate_hz) {
    fail("position_loop_rate_hz", "at most 1 / flight.dynamics_step_s", position_loop_rate_hz);
  }
  if (attitude_loop_rate_hz > max_rate_hz) {
    fail("attitude_loop_rate_hz", "at most 1 / flight.dynamics_step_s", attitude_loop_rate_hz);
  }
  if (rate_loop_rate_hz > max_rate_hz) {
    fail("rate_loop_rate_hz", "at most 1 / flight.dynamics_step_s", rate_loop_rate_hz);
  }
}

void Px4Cascade::LowPass2::Configure(double cutoff_hz, double sample_hz) {
  bypass_ = !(cutoff_hz > 0 && cutoff_hz < 0.5 * sample_hz);
  if (bypass_) return;
  const double k = std::tan(kPi * cutoff_hz / sample_hz);
  const double q = 1 / std::sqrt(2.0);
  const double norm = 1 / (1 + k / q + k * k);
  b0_ = k * k * norm;
  b1_ = 2 * b0_;
  b2_ = b0_;
  a1_ = 2 * (k * k - 1) * norm;
  a2_ = (1 - k / q + k * k) * norm;
}

Eigen::Vector3d Px4Cascade::LowPass2::Apply(const Eigen::Vector3d& x) {
  if (bypass_) return x;
  if (!primed_) {  // start in the steady state of the first sample
    d1_ = d2_ = x / (1 + a1_ + a2_);
    primed_ = true;
  }
  const Eigen::Vector3d w = x - a1_ * d1_ - a2_ * d2_;
  const Eigen::Vector3d y = b0_ * w + b1_ * d1_ + b2_ * d2_;
  d2_ = d1_;
  d1_ = w;
  return y;
}

Px4Cascade::Px4Cascade(Px4Params params, double hover_output, double gravity_mps2,
                       double dynamics_step_s)
    : params_(std::move(params)),
      hover_(params_.mpc_thr_hover > 0 ? params_.mpc_thr_hover : hover_output),
      gravity_mps2_(gravity_mps2),
      dt_s_(dynamics_step_s) {
  // PX4's effectiveness (FRD; rows roll, pitch, yaw, thrust z; the thrust coefficient cancels in
  // the normalisation), inverted and normalised as ControlAllocationPseudoInverse does.
  Eigen::Matrix4d effectiveness;
  for (int i = 0; i < 4; ++i) {
    effectiveness(0, i) = -params_.ca_rotor_py_m[i];
    effectiveness(1, i) = params_.ca_rotor_px_m[i];
    effectiveness(2, i) = params_.ca_rotor_km_m[i];
    effectiveness(3, i) = -1;
  }
  mix_ = effectiveness.inverse();
  const double roll_pitch_scale =
      std::sqrt(std::max(mix_.col(0).squaredNorm(), mix_.col(1).squaredNorm()) / 2.0);
  mix_.col(0) /= roll_pitch_scale;
  mix_.col(1) /= roll_pitch_scale;
  mix_.col(2) /= mix_.col(2).maxCoeff();
  mix_.col(3) /= mix_.col(3).cwiseAbs().mean();
  const double sample_hz = 1 / dt_s_;
  gyro_filter_.Configure(params_.imu_gyro_cutoff_hz, sample_hz);
  gyro_derivative_filter_.Configure(params_.imu_dgyro_cutoff_hz, sample_hz);
  thrust_setpoint_ = hover_;
  const int delay_steps = static_cast<int>(std::lround(params_.actuator_delay_s / dt_s_));
  if (delay_steps > 0) {
    MotorOutputs hover;
    hover.fill(hover_);
    delay_line_.assign(delay_steps, hover);
  }
}

double Px4Cascade::tilt_setpoint_rad() const {
  return std::acos(std::clamp((attitude_setpoint_ * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

bool Px4Cascade::Due(double t_s, double* next_s, double rate_hz) const {
  if (t_s < *next_s - 1e-9) return false;
  *next_s += 1 / rate_hz;
  return true;
}

MotorOutputs Px4Cascade::StepPosition(double t_s, const Setpoint& setpoint,
                                      const ControllerInput& input) {
  return RunLoops(t_s, Entry::kPosition, &setpoint, input);
}

MotorOutputs Px4Cascade::StepAttitude(double t_s, const Eigen::Quaterniond& attitude_setpoint,
                                      double thrust, const ControllerInput& input) {
  attitude_setpoint_ = attitude_setpoint;
  thrust_setpoint_ = thrust;
  return RunLoops(t_s, Entry::kAttitude, nullptr, input);
}

MotorOutputs Px4Cascade::StepRates(double t_s, const Eigen::Vector3d& rate_setpoint_radps,
                                   double thrust, const ControllerInput& input) {
  rate_setpoint_ = rate_setpoint_radps;
  thrust_setpoint_ = thrust;
  return RunLoops(t_s, Entry::kRates, nullptr, input);
}

MotorOutputs Px4Cascade::RunLoops(double t_s, Entry entry, const Setpoint* setpoint,
                                  const ControllerInput& input) {
  FilterRates(input);
  if (entry == Entry::kPosition && Due(t_s, &next_position_s_, params_.position_loop_rate_hz)) {
    PositionLoop(*setpoint, input);
  }
  if (entry != Entry::kRates && Due(t_s, &next_attitude_s_, params_.attitude_loop_rate_hz)) {
    AttitudeLoop(input);
  }
  if (Due(t_s, &next_rate_s_, params_.rate_loop_rate_hz)) RateLoop(input);
  return Delayed(Mix(torque_setpoint_, thrust_setpoint_));
}

void Px4Cascade::PositionLoop(const Setpoint& sp, const ControllerInput& in) {
  const Px4Params& k = params_;
  const double dt = 1 / k.position_loop_rate_hz;
  const double g = gravity_mps2_;
  const Eigen::Vector3d position_gain(k.mpc_xy_p, k.mpc_xy_p, k.mpc_z_p);
  const Eigen::Vector3d vel_p(k.mpc_xy_vel_p_acc, k.mpc_xy_vel_p_acc, k.mpc_z_vel_p_acc);
  const Eigen::Vector3d vel_i(k.mpc_xy_vel_i_acc, k.mpc_xy_vel_i_acc, k.mpc_z_vel_i_acc);
  const Eigen::Vector3d vel_d(k.mpc_xy_vel_d_acc, k.mpc_xy_vel_d_acc, k.mpc_z_vel_d_acc);

  const Eigen::Vector3d velocity_setpoint =
      sp.velocity_mps + position_gain.cwiseProduct(sp.position_m - in.position_m);
  if (have_velocity_) {
    const Eigen::Vector3d raw = (in.velocity_mps - last_velocity_) / dt;
    const double alpha = dt / (dt + 1 / (2 * kPi * k.mpc_veld_lp_hz));
    velocity_derivative_ += alpha * (raw - velocity_derivative_);
  }
  last_velocity_ = in.velocity_mps;
  have_velocity_ = true;

  Eigen::Vector3d velocity_error = velocity_setpoint - in.velocity_mps;
  const Eigen::Vector3d acceleration = sp.acceleration_mps2 + vel_p.cwiseProduct(velocity_error) +
                                       velocity_integral_ - vel_d.cwiseProduct(velocity_derivative_);

  // Thrust direction from the horizontal acceleration and gravity, tilt-limited; the collective
  // from the vertical acceleration, scaled so that the hover thrust gives 1 g.
  const Eigen::Vector3d direction =
      TiltLimitedDirection(acceleration, g, k.mpc_tiltmax_air_deg * kDegToRad);
  const double collective =
      std::max((acceleration.z() + g) * (hover_ / g) / direction.z(), k.mpc_thr_min);
  Eigen::Vector3d thrust = direction * collective;

  // Vertical anti-windup at the thrust limits.
  if ((thrust.z() <= k.mpc_thr_min && velocity_error.z() <= 0) ||
      (thrust.z() >= k.mpc_thr_max && velocity_error.z() >= 0)) {
    velocity_error.z() = 0;
  }
  LimitThrust(k, &thrust);
  // Horizontal tracking anti-windup: what the limited thrust cannot produce is taken off the
  // error the integral sees.
  const Eigen::Vector2d produced = thrust.head<2>() * (g / hover_);
  if (acceleration.head<2>().squaredNorm() > produced.squaredNorm()) {
    velocity_error.head<2>() -= (2 / k.mpc_xy_vel_p_acc) * (acceleration.head<2>() - produced);
  }
  velocity_integral_ += vel_i.cwiseProduct(velocity_error) * dt;
  velocity_integral_.z() = std::clamp(velocity_integral_.z(), -g, g);

  attitude_setpoint_ = AttitudeFromThrust(thrust, sp.yaw_rad);
  thrust_setpoint_ = thrust.norm();
}

void Px4Cascade::AttitudeLoop(const ControllerInput& in) {
  const Px4Params& k = params_;
  const Eigen::Quaterniond q(in.attitude);
  Eigen::Quaterniond q_d = attitude_setpoint_;
  // The reduced attitude: the shortest rotation of the body z onto the desired one; the rest of
  // the desired attitude is a yaw, scaled by the yaw weight.
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z_d = q_d * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond reduced = Eigen::Quaterniond::FromTwoVectors(z, z_d);
  if (std::abs(reduced.x()) > 1 - 1e-5 || std::abs(reduced.y()) > 1 - 1e-5) {
    reduced = q_d;  // z and z_d opposite: the full attitude
  } else {
    reduced = reduced * q;
  }
  Eigen::Quaterniond yaw_part = reduced.conjugate() * q_d;
  if (yaw_part.w() < 0) yaw_part.coeffs() = -yaw_part.coeffs();
  const double w = k.mc_yaw_weight;
  const double yaw_w = std::clamp(yaw_part.w(), -1.0, 1.0);
  const double yaw_z = std::clamp(yaw_part.z(), -1.0, 1.0);
  q_d = reduced * Eigen::Quaterniond(std::cos(w * std::acos(yaw_w)), 0, 0,
                                     std::sin(w * std::asin(yaw_z)));
  Eigen::Quaterniond error = q.conjugate() * q_d;
  if (error.w() < 0) error.coeffs() = -error.coeffs();
  const Eigen::Vector3d e = 2 * error.vec();
  // The yaw gain is divided by the weight, so that a pure yaw error keeps MC_YAW_P.
  const Eigen::Vector3d gain(k.mc_roll_p, k.mc_pitch_p, k.mc_yaw_p / w);
  rate_setpoint_ = gain.cwiseProduct(e);
  const Eigen::Vector3d max_rate(k.mc_rollrate_max_dps, k.mc_pitchrate_max_dps,
                                 k.mc_yawrate_max_dps);
  for (int i = 0; i < 3; ++i) {
    const double limit = max_rate(i) * kDegToRad;
    rate_setpoint_(i) = std::clamp(rate_setpoint_(i), -limit, limit);
  }
}

void Px4Cascade::FilterRates(const ControllerInput& in) {
  // The derivative is taken of the raw rates and low-passed on its own (vehicle_angular_velocity).
  const Eigen::Vector3d raw_derivative =
      have_rates_ ? Eigen::Vector3d((in.angular_velocity_radps - last_rates_) / dt_s_)
                  : Eigen::Vector3d::Zero();
  rate_derivative_ = gyro_derivative_filter_.Apply(raw_derivative);
  filtered_rates_ = gyro_filter_.Apply(in.angular_velocity_radps);
  last_rates_ = in.angular_velocity_radps;
  have_rates_ = true;
}

void Px4Cascade::RateLoop(const ControllerInput&) {
  const Px4Params& k = params_;
  const double dt = 1 / k.rate_loop_rate_hz;
  const Eigen::Vector3d error = rate_setpoint_ - filtered_rates_;
  torque_setpoint_ = k.mc_rate_p.cwiseProduct(error) + rate_integral_ -
                     k.mc_rate_d.cwiseProduct(rate_derivative_);
  for (int i = 0; i < 3; ++i) {
    const double fade = error(i) / kIntegralFadeRateRadps;
    const double factor = std::max(0.0, 1 - fade * fade);
    rate_integral_(i) += factor * k.mc_rate_i(i) * error(i) * dt;
    rate_integral_(i) = std::clamp(rate_integral_(i), -k.mc_rate_int_lim(i), k.mc_rate_int_lim(i));
  }
}

MotorOutputs Px4Cascade::Mix(const Eigen::Vector3d& torque_flu, double thrust) const {
  // FLU torques to PX4's FRD; the thrust column points along -z (FRD), so it is negated.
  const Eigen::Vector4d thrust_direction = -mix_.col(3);
  const Eigen::Vector4d roll_direction = mix_.col(0), pitch_direction = -mix_.col(1);
  Eigen::Vector4d u =
      roll_direction * torque_flu.x() + pitch_direction * torque_flu.y() + thrust_direction * thrust;
  // MC_AIRMODE 0: the collective may only be lowered, then roll and pitch give way.
  Desaturate(thrust_direction, 0, 1, &u, /*only_down=*/true);
  Desaturate(roll_direction, 0, 1, &u);
  Desaturate(pitch_direction, 0, 1, &u);
  // Yaw last: reduced first (with 15% headroom above full output), then only a lower
  // collective may help.
  const Eigen::Vector4d yaw_direction = mix_.col(2);
  u += yaw_direction * -torque_flu.z();
  Desaturate(yaw_direction, 0, 1.15, &u);
  Desaturate(thrust_direction, 0, 1, &u, /*only_down=*/true);
  MotorOutputs outputs;
  for (int i = 0; i < 4; ++i) outputs[i] = std::clamp(u(i), 0.0, 1.0);
  return outputs;
}

MotorOutputs Px4Cascade::Delayed(const MotorOutputs& outputs) {
  if (delay_line_.empty()) return outputs;
  const MotorOutputs delayed = delay_line_[delay_index_];
  delay_line_[delay_index_] = outputs;
  delay_index_ = (delay_index_ + 1) % delay_line_.size();
  return delayed;
}

}  // namespace warmstart::sim
