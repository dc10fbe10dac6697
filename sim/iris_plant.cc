#include "sim/iris_plant.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace warmstart::sim {

void IrisParams::Validate() const {
  auto fail = [](const std::string& key, const std::string& expected, const nlohmann::json& got) {
    throw InputError("flight config: iris." + key + ": expected " + expected + ", got " +
                     got.dump());
  };
  for (double spin : rotor_spin) {
    if (spin != 1 && spin != -1) fail("rotor_spin", "four entries, each 1 or -1", rotor_spin);
  }
  const double max_thrust_n = 4 * motor_constant * max_rotor_speed_radps * max_rotor_speed_radps;
  if (max_thrust_n <= mass_kg * 9.81) {
    fail("max_rotor_speed_radps", "enough thrust to hover (4 k w_max^2 > m g)",
         max_rotor_speed_radps);
  }
  if (actuator_offset_radps >= max_rotor_speed_radps) {
    fail("actuator_offset_radps", "a speed below max_rotor_speed_radps", actuator_offset_radps);
  }
}

IrisPlant::IrisPlant(IrisParams params, double gravity_mps2)
    : params_(std::move(params)), gravity_mps2_(gravity_mps2) {}

double IrisPlant::HoverRotorSpeedRadps() const {
  return std::sqrt(params_.mass_kg * gravity_mps2_ / (4 * params_.motor_constant));
}

double IrisPlant::HoverOutput() const {
  return (HoverRotorSpeedRadps() - params_.actuator_offset_radps) / params_.actuator_scale_radps;
}

void IrisPlant::ResetHover(const Eigen::Vector3d& position_m, double yaw_rad) {
  state_ = QuadrotorState();
  state_.position_m = position_m;
  state_.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  rotor_speeds_radps_.fill(HoverRotorSpeedRadps());
  state_.rotor_thrusts_n.fill(params_.mass_kg * gravity_mps2_ / 4);
}

void IrisPlant::Wrench(const Eigen::Vector3d& velocity_mps, const Eigen::Quaterniond& attitude,
                       const Eigen::Vector3d& angular_velocity_radps,
                       const Eigen::Vector3d& wind_mps, Eigen::Vector3d* force_body_n,
                       Eigen::Vector3d* torque_body_nm) const {
  const Eigen::Vector3d air_body = attitude.conjugate() * (velocity_mps - wind_mps);
  force_body_n->setZero();
  torque_body_nm->setZero();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r(params_.rotor_x_m[i], params_.rotor_y_m[i], params_.rotor_height_m);
    const Eigen::Vector3d air = air_body + angular_velocity_radps.cross(r);
    const double w = rotor_speeds_radps_[i];
    const double fade = std::clamp(1.0 - std::abs(air.z()) / params_.axial_fade_speed_mps, 0.0, 1.0);
    const double thrust_n = params_.motor_constant * w * std::abs(w) * fade;
    const Eigen::Vector3d air_perpendicular(air.x(), air.y(), 0);
    const Eigen::Vector3d force =
        Eigen::Vector3d(0, 0, thrust_n) - std::abs(w) * params_.rotor_drag_coefficient * air_perpendicular;
    *force_body_n += force;
    *torque_body_nm += r.cross(force);
    torque_body_nm->z() -= params_.rotor_spin[i] * params_.moment_constant_m * thrust_n;
    *torque_body_nm -= std::abs(w) * params_.rolling_moment_coefficient * air_perpendicular;
  }
}

IrisPlant::Vector13 IrisPlant::Derivative(const Vector13& x, const Eigen::Vector3d& wind_mps) const {
  const Eigen::Quaterniond q = Eigen::Quaterniond(x(6), x(7), x(8), x(9)).normalized();
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Vector3d w = x.segment<3>(10);
  Eigen::Vector3d force_body, torque_body;
  Wrench(v, q, w, wind_mps, &force_body, &torque_body);
  const Eigen::Vector3d& J = params_.inertia_kgm2;
  Vector13 dx;
  dx.segment<3>(0) = v;
  dx.segment<3>(3) = (q * force_body) / params_.mass_kg - Eigen::Vector3d(0, 0, gravity_mps2_);
  const double qw = x(6), qx = x(7), qy = x(8), qz = x(9);
  dx(6) = -0.5 * (qx * w.x() + qy * w.y() + qz * w.z());
  dx(7) = 0.5 * (qw * w.x() + qy * w.z() - qz * w.y());
  dx(8) = 0.5 * (qw * w.y() + qz * w.x() - qx * w.z());
  dx(9) = 0.5 * (qw * w.z() + qx * w.y() - qy * w.x());
  dx.segment<3>(10) = (torque_body - w.cross(J.cwiseProduct(w))).cwiseQuotient(J);
  return dx;
}

void IrisPlant::Step(const MotorOutputs& outputs, double dt_s, const Eigen::Vector3d& wind_mps) {
  Vector13 x;
  x << state_.position_m, state_.velocity_mps, state_.attitude.w(), state_.attitude.x(),
      state_.attitude.y(), state_.attitude.z(), state_.angular_velocity_radps;
  const Vector13 k1 = Derivative(x, wind_mps);
  const Vector13 k2 = Derivative(x + 0.5 * dt_s * k1, wind_mps);
  const Vector13 k3 = Derivative(x + 0.5 * dt_s * k2, wind_mps);
  const Vector13 k4 = Derivative(x + dt_s * k3, wind_mps);
  const Vector13 dx = (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
  const Vector13 next = x + dt_s * dx;
  state_.position_m = next.segment<3>(0);
  state_.velocity_mps = next.segment<3>(3);
  state_.attitude = Eigen::Quaterniond(next(6), next(7), next(8), next(9)).normalized();
  state_.angular_velocity_radps = next.segment<3>(10);
  state_.acceleration_mps2 = dx.segment<3>(3);
  for (int i = 0; i < 4; ++i) {
    const double u = std::clamp(outputs[i], 0.0, 1.0);
    const double reference = std::min(params_.actuator_scale_radps * u + params_.actuator_offset_radps,
                                       params_.max_rotor_speed_radps);
    double& w = rotor_speeds_radps_[i];
    const double tau = reference > w ? params_.motor_time_constant_up_s
                                     : params_.motor_time_constant_down_s;
    w = reference + (w - reference) * std::exp(-dt_s / tau);
    state_.rotor_thrusts_n[i] = params_.motor_constant * w * w;
  }
}

}  // namespace warmstart::sim
