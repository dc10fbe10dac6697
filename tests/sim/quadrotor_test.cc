#include "sim/quadrotor.h"

#include <gtest/gtest.h>

namespace warmstart::sim {
namespace {

TEST(MixerTest, RoundTripsAWrenchWithinTheLimits) {
  const VehicleParams params;
  const Mixer mixer(params);
  Wrench wrench;
  wrench.thrust_n = 16.0;
  wrench.torque_nm = Eigen::Vector3d(0.2, -0.1, 0.05);
  const Wrench back = mixer.ToWrench(mixer.ToThrusts(wrench));
  EXPECT_NEAR(back.thrust_n, 16.0, 1e-9);
  EXPECT_LT((back.torque_nm - wrench.torque_nm).norm(), 1e-9);
}

TEST(MixerTest, SaturationKeepsRotorsInLimitsAndTorqueDirection) {
  const VehicleParams params;
  const Mixer mixer(params);
  Wrench wrench;
  wrench.thrust_n = 20.0;
  wrench.torque_nm = Eigen::Vector3d(5.0, 0.0, 0.0);  // far beyond the rotors' authority
  const RotorThrusts thrusts = mixer.ToThrusts(wrench);
  for (double f : thrusts) {
    EXPECT_GE(f, params.min_rotor_thrust_n);
    EXPECT_LE(f, params.max_rotor_thrust_n);
  }
  const Wrench back = mixer.ToWrench(thrusts);
  EXPECT_NEAR(back.thrust_n, 20.0, 1e-9);
  EXPECT_GT(back.torque_nm.x(), 0.1);
  EXPECT_NEAR(back.torque_nm.y(), 0.0, 1e-9);
}

TEST(QuadrotorTest, HoverThrustHoldsPosition) {
  Quadrotor quad;
  quad.ResetHover(Eigen::Vector3d(1, 2, 3), 0.5);
  RotorThrusts hover;
  hover.fill(quad.HoverThrustPerRotorN());
  for (int i = 0; i < 1000; ++i) quad.Step(hover, 0.002);
  EXPECT_LT((quad.state().position_m - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9);
  EXPECT_NEAR(quad.state().Yaw(), 0.5, 1e-9);
}

TEST(QuadrotorTest, FreeFallWithoutDrag) {
  VehicleParams params;
  params.drag_coefficients_nspm.setZero();
  params.motor_time_constant_s = 1e-3;
  Quadrotor quad(params);
  quad.ResetHover(Eigen::Vector3d(0, 0, 100), 0);
  quad.mutable_state().rotor_thrusts_n.fill(0.0);
  const RotorThrusts off{0, 0, 0, 0};
  for (int i = 0; i < 500; ++i) quad.Step(off, 0.002);  // 1 s
  EXPECT_NEAR(quad.state().position_m.z(), 100 - 0.5 * params.gravity_mps2, 1e-6);
  EXPECT_NEAR(quad.state().velocity_mps.z(), -params.gravity_mps2, 1e-6);
  EXPECT_NEAR(quad.state().acceleration_mps2.z(), -params.gravity_mps2, 1e-6);
}

TEST(QuadrotorTest, MotorLagIsFirstOrder) {
  Quadrotor quad;
  quad.ResetHover(Eigen::Vector3d(0, 0, 10), 0);
  const double hover = quad.HoverThrustPerRotorN();
  RotorThrusts command;
  command.fill(hover + 1.0);
  const double tau = quad.params().motor_time_constant_s;
  const int steps = static_cast<int>(std::round(tau / 0.0005));
  for (int i = 0; i < steps; ++i) quad.Step(command, 0.0005);
  // After one time constant: 1 - e^-1 of the way.
  EXPECT_NEAR(quad.state().rotor_thrusts_n[0], hover + (1 - std::exp(-1.0)), 1e-4);
}

TEST(QuadrotorTest, RollTorqueRollsTowardNegativeY) {
  Quadrotor quad;
  quad.ResetHover(Eigen::Vector3d(0, 0, 10), 0);
  Wrench wrench;
  wrench.thrust_n = 4 * quad.HoverThrustPerRotorN();
  wrench.torque_nm = Eigen::Vector3d(0.1, 0, 0);
  const RotorThrusts command = quad.mixer().ToThrusts(wrench);
  for (int i = 0; i < 200; ++i) quad.Step(command, 0.002);
  EXPECT_GT(quad.state().angular_velocity_radps.x(), 0.0);
  // Positive roll tilts body z toward -y, so the vehicle accelerates toward -y.
  EXPECT_LT(quad.state().velocity_mps.y(), 0.0);
}

}  // namespace
}  // namespace warmstart::sim
