#include "sim/controller.h"

#include <algorithm>
#include <cmath>

#include "common/math_constants.h"

namespace warmstart::sim {
namespace {

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) { return Eigen::Vector3d(m(2, 1), m(0, 2), m(1, 0)); }

}  // namespace

TrackingController::TrackingController(ControllerGains gains, const VehicleParams& vehicle)
    : gains_(std::move(gains)), vehicle_(vehicle), mixer_(vehicle) {}

Wrench TrackingController::ComputeWrench(const Setpoint& sp, const ControllerInput& in) const {
  const double m = vehicle_.mass_kg, g = vehicle_.gravity_mps2;
  const Eigen::Matrix3d& R = in.attitude;
  // Position / velocity loop with acceleration feedforward.
  Eigen::Vector3d accel = sp.acceleration_mps2 +
                          gains_.position_gain.cwiseProduct(sp.position_m - in.position_m) +
                          gains_.velocity_gain.cwiseProduct(sp.velocity_mps - in.velocity_mps);
  Eigen::Vector3d force = m * accel + Eigen::Vector3d(0, 0, m * g);
  if (gains_.drag_feedforward) {
    force += R * vehicle_.drag_coefficients_nspm.cwiseProduct(R.transpose() * sp.velocity_mps);
  }
  // Tilt limit: keep the vertical component, shrink the horizontal one.
  force.z() = std::max(force.z(), 0.1 * m * g);
  const double max_horizontal = force.z() * std::tan(gains_.max_tilt_deg * kPi / 180.0);
  const double horizontal = force.head<2>().norm();
  if (horizontal > max_horizontal) force.head<2>() *= max_horizontal / horizontal;

  // Desired attitude: body z along the force, body x as close as possible to the yaw heading.
  const Eigen::Vector3d b3 = force.normalized();
  const Eigen::Vector3d heading(std::cos(sp.yaw_rad), std::sin(sp.yaw_rad), 0);
  Eigen::Vector3d b2 = b3.cross(heading);
  if (b2.norm() < 1e-6) b2 = R.col(1);
  b2.normalize();
  const Eigen::Vector3d b1 = b2.cross(b3);
  Eigen::Matrix3d R_d;
  R_d.col(0) = b1;
  R_d.col(1) = b2;
  R_d.col(2) = b3;

  const Eigen::Vector3d e_R = 0.5 * Vee(R_d.transpose() * R - R.transpose() * R_d);
  const Eigen::Vector3d& e_w = in.angular_velocity_radps;  // desired body rate taken as zero
  const Eigen::Vector3d& J = vehicle_.inertia_kgm2;
  const Eigen::Vector3d wn(gains_.attitude_frequency_radps, gains_.attitude_frequency_radps,
                           gains_.yaw_frequency_radps);
  const Eigen::Vector3d k_R = J.cwiseProduct(wn.cwiseProduct(wn));
  const Eigen::Vector3d k_w = 2.0 * gains_.attitude_damping * J.cwiseProduct(wn);

  Wrench wrench;
  wrench.thrust_n = force.dot(R.col(2));
  wrench.torque_nm = -k_R.cwiseProduct(e_R) - k_w.cwiseProduct(e_w) +
                     in.angular_velocity_radps.cross(J.cwiseProduct(in.angular_velocity_radps));
  return wrench;
}

RotorThrusts TrackingController::Compute(const Setpoint& sp, const ControllerInput& in) const {
  return mixer_.ToThrusts(ComputeWrench(sp, in));
}

}  // namespace warmstart::sim
