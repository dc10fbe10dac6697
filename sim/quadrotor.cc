#include "sim/quadrotor.h"

#include <algorithm>
#include <cmath>

namespace warmstart::sim {

const EnumNames<VehicleModel>& VehicleModelNames() {
  static const EnumNames<VehicleModel> names = {{VehicleModel::kIdeal, "ideal"},
                                                {VehicleModel::kPx4Iris, "px4-iris"}};
  return names;
}

Mixer::Mixer(const VehicleParams& params)
    : min_n_(params.min_rotor_thrust_n), max_n_(params.max_rotor_thrust_n) {
  const double a = params.arm_length_m / std::sqrt(2.0);
  const double k = params.yaw_torque_per_thrust_m;
  // Rotor positions (x, y) and reaction-torque signs: FL (+a, +a, +), RL (-a, +a, -),
  // RR (-a, -a, +), FR (+a, -a, -). A thrust f at (x, y) gives the torque (y f, -x f, 0).
  const double xs[4] = {a, -a, -a, a};
  const double ys[4] = {a, a, -a, -a};
  const double spin[4] = {1, -1, 1, -1};
  for (int i = 0; i < 4; ++i) {
    allocation_(0, i) = 1.0;
    allocation_(1, i) = ys[i];
    allocation_(2, i) = -xs[i];
    allocation_(3, i) = spin[i] * k;
  }
  inverse_ = allocation_.inverse();
}

Wrench Mixer::ToWrench(const RotorThrusts& thrusts) const {
  const Eigen::Vector4d f(thrusts[0], thrusts[1], thrusts[2], thrusts[3]);
  const Eigen::Vector4d w = allocation_ * f;
  Wrench wrench;
  wrench.thrust_n = w(0);
  wrench.torque_nm = w.tail<3>();
  return wrench;
}

RotorThrusts Mixer::ToThrusts(const Wrench& wrench) const {
  const double collective = std::clamp(wrench.thrust_n, 4 * min_n_, 4 * max_n_);
  const Eigen::Vector4d base = inverse_ * Eigen::Vector4d(collective, 0, 0, 0);
  const Eigen::Vector4d delta =
      inverse_ *
      Eigen::Vector4d(0, wrench.torque_nm.x(), wrench.torque_nm.y(), wrench.torque_nm.z());
  // Largest scale s in [0, 1] keeping base + s delta within the rotor limits.
  double scale = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (base(i) + delta(i) > max_n_ && delta(i) > 0) {
      scale = std::min(scale, (max_n_ - base(i)) / delta(i));
    } else if (base(i) + delta(i) < min_n_ && delta(i) < 0) {
      scale = std::min(scale, (min_n_ - base(i)) / delta(i));
    }
  }
  scale = std::max(scale, 0.0);
  RotorThrusts out;
  for (int i = 0; i < 4; ++i) out[i] = std::clamp(base(i) + scale * delta(i), min_n_, max_n_);
  return out;
}

Eigen::Isometry3d QuadrotorState::Pose() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = attitude.toRotationMatrix();
  T.translation() = position_m;
  return T;
}

double QuadrotorState::Yaw() const {
  const Eigen::Vector3d x = attitude * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

Quadrotor::Quadrotor(VehicleParams params) : params_(std::move(params)), mixer_(params_) {}

void Quadrotor::ResetHover(const Eigen::Vector3d& position_m, double yaw_rad) {
  state_ = QuadrotorState();
  state_.position_m = position_m;
  state_.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  state_.rotor_thrusts_n.fill(HoverThrustPerRotorN());
}

Quadrotor::Vector17 Quadrotor::Pack(const QuadrotorState& s) {
  Vector17 x;
  x.segment<3>(0) = s.position_m;
  x.segment<3>(3) = s.velocity_mps;
  x(6) = s.attitude.w();
  x(7) = s.attitude.x();
  x(8) = s.attitude.y();
  x(9) = s.attitude.z();
  x.segment<3>(10) = s.angular_velocity_radps;
  for (int i = 0; i < 4; ++i) x(13 + i) = s.rotor_thrusts_n[i];
  return x;
}

void Quadrotor::Unpack(const Vector17& x, QuadrotorState* s) {
  s->position_m = x.segment<3>(0);
  s->velocity_mps = x.segment<3>(3);
  s->attitude = Eigen::Quaterniond(x(6), x(7), x(8), x(9)).normalized();
  s->angular_velocity_radps = x.segment<3>(10);
  for (int i = 0; i < 4; ++i) s->rotor_thrusts_n[i] = x(13 + i);
}

Quadrotor::Vector17 Quadrotor::Derivative(const Vector17& x,
                                          const RotorThrusts& commanded_n) const {
  const Eigen::Quaterniond q = Eigen::Quaterniond(x(6), x(7), x(8), x(9)).normalized();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Vector3d w = x.segment<3>(10);
  RotorThrusts thrusts;
  for (int i = 0; i < 4; ++i) thrusts[i] = x(13 + i);
  const Wrench wrench = mixer_.ToWrench(thrusts);

  const Eigen::Vector3d drag_body = -params_.drag_coefficients_nspm.cwiseProduct(R.transpose() * v);
  const Eigen::Vector3d force = R * (Eigen::Vector3d(0, 0, wrench.thrust_n) + drag_body) +
                                Eigen::Vector3d(0, 0, -params_.mass_kg * params_.gravity_mps2);
  const Eigen::Vector3d& J = params_.inertia_kgm2;
  const Eigen::Vector3d Jw = J.cwiseProduct(w);
  const Eigen::Vector3d w_dot = (wrench.torque_nm - w.cross(Jw)).cwiseQuotient(J);

  Vector17 dx;
  dx.segment<3>(0) = v;
  dx.segment<3>(3) = force / params_.mass_kg;
  const double qw = x(6), qx = x(7), qy = x(8), qz = x(9);
  dx(6) = -0.5 * (qx * w.x() + qy * w.y() + qz * w.z());
  dx(7) = 0.5 * (qw * w.x() + qy * w.z() - qz * w.y());
  dx(8) = 0.5 * (qw * w.y() + qz * w.x() - qx * w.z());
  dx(9) = 0.5 * (qw * w.z() + qx * w.y() - qy * w.x());
  dx.segment<3>(10) = w_dot;
  for (int i = 0; i < 4; ++i) {
    const double cmd =
        std::clamp(commanded_n[i], params_.min_rotor_thrust_n, params_.max_rotor_thrust_n);
    dx(13 + i) = (cmd - x(13 + i)) / params_.motor_time_constant_s;
  }
  return dx;
}

void Quadrotor::Step(const RotorThrusts& commanded_n, double dt_s) {
  const Vector17 x = Pack(state_);
  const Vector17 k1 = Derivative(x, commanded_n);
  const Vector17 k2 = Derivative(x + 0.5 * dt_s * k1, commanded_n);
  const Vector17 k3 = Derivative(x + 0.5 * dt_s * k2, commanded_n);
  const Vector17 k4 = Derivative(x + dt_s * k3, commanded_n);
  const Vector17 dx = (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
  Unpack(x + dt_s * dx, &state_);
  state_.acceleration_mps2 = dx.segment<3>(3);
}

}  // namespace warmstart::sim
