#include "sim/controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace warmstart::sim {
namespace {

// Closed loop: set-points sampled at 60 Hz and held, controller and RK4 at 500 Hz. Calls
// `observe(t, state, setpoint)` after every step.
void Fly(Quadrotor* quad, const std::function<Setpoint(double)>& reference, double duration_s,
         const std::function<void(double, const QuadrotorState&, const Setpoint&)>& observe) {
  const TrackingController controller(ControllerGains(), quad->params());
  const double dt = 0.002;
  double next_setpoint = 0;
  Setpoint setpoint;
  for (int k = 0; k * dt < duration_s; ++k) {
    const double t = k * dt;
    if (t >= next_setpoint - 1e-9) {
      setpoint = reference(t);
      next_setpoint += 1.0 / 60.0;
    }
    ControllerInput input;
    input.position_m = quad->state().position_m;
    input.velocity_mps = quad->state().velocity_mps;
    input.attitude = quad->state().attitude.toRotationMatrix();
    input.angular_velocity_radps = quad->state().angular_velocity_radps;
    quad->Step(controller.Compute(setpoint, input), dt);
    observe(t + dt, quad->state(), reference(t + dt));
  }
}

TEST(TrackingControllerTest, HoverConvergesFromAnOffset) {
  Quadrotor quad;
  quad.ResetHover(Eigen::Vector3d(0.5, -0.3, 1.6), 0.3);
  Setpoint hover;
  hover.position_m = Eigen::Vector3d(0, 0, 2);
  double max_late_error = 0;
  Fly(
      &quad, [&](double) { return hover; }, 8.0,
      [&](double t, const QuadrotorState& s, const Setpoint& sp) {
        if (t > 5.0)
          max_late_error = std::max(max_late_error, (s.position_m - sp.position_m).norm());
      });
  EXPECT_LT(max_late_error, 0.02);
  EXPECT_NEAR(quad.state().Yaw(), 0.0, 0.01);
}

TEST(TrackingControllerTest, StraightLineSteadyStateErrorBelowTwoCentimetres) {
  Quadrotor quad;
  quad.ResetHover(Eigen::Vector3d(0, 0, 2), std::atan2(0.6, 0.8));
  quad.mutable_state().velocity_mps = Eigen::Vector3d(0.8, 0.6, 0);
  const Eigen::Vector3d velocity(0.8, 0.6, 0);  // 1 m/s
  auto line = [&](double t) {
    Setpoint sp;
    sp.position_m = Eigen::Vector3d(0, 0, 2) + t * velocity;
    sp.velocity_mps = velocity;
    sp.yaw_rad = std::atan2(0.6, 0.8);
    return sp;
  };
  double max_error = 0, max_velocity_error = 0;
  Fly(&quad, line, 12.0, [&](double t, const QuadrotorState& s, const Setpoint& sp) {
    if (t > 4.0) {
      max_error = std::max(max_error, (s.position_m - sp.position_m).norm());
      max_velocity_error = std::max(max_velocity_error, (s.velocity_mps - sp.velocity_mps).norm());
    }
  });
  EXPECT_LT(max_error, 0.02);
  EXPECT_LT(max_velocity_error, 0.02);
}

TEST(TrackingControllerTest, StepIsTrackedWithoutOvershootBeyondTwentyPercent) {
  for (const Eigen::Vector3d& step :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(0, 0, 1)}) {
    Quadrotor quad;
    quad.ResetHover(Eigen::Vector3d(0, 0, 2), 0);
    Setpoint target;
    target.position_m = Eigen::Vector3d(0, 0, 2) + step;
    double max_progress = 0, final_error = 0;
    Fly(
        &quad, [&](double) { return target; }, 8.0,
        [&](double, const QuadrotorState& s, const Setpoint&) {
          const double progress =
              (s.position_m - Eigen::Vector3d(0, 0, 2)).dot(step) / step.squaredNorm();
          max_progress = std::max(max_progress, progress);
          final_error = (s.position_m - target.position_m).norm();
        });
    EXPECT_LT(max_progress, 1.2) << "step " << step.transpose();
    EXPECT_GT(max_progress, 0.98) << "step " << step.transpose();
    EXPECT_LT(final_error, 0.02) << "step " << step.transpose();
  }
}

TEST(TrackingControllerTest, TiltIsLimited) {
  Quadrotor quad;
  quad.ResetHover(Eigen::Vector3d(0, 0, 2), 0);
  Setpoint far;
  far.position_m = Eigen::Vector3d(50, 0, 2);
  double max_tilt_deg = 0;
  Fly(
      &quad, [&](double) { return far; }, 2.0,
      [&](double, const QuadrotorState& s, const Setpoint&) {
        const Eigen::Vector3d z = s.attitude * Eigen::Vector3d::UnitZ();
        max_tilt_deg = std::max(max_tilt_deg, std::acos(std::min(1.0, z.z())) * 180 / M_PI);
      });
  EXPECT_LT(max_tilt_deg, ControllerGains().max_tilt_deg + 3.0);
  EXPECT_GT(max_tilt_deg, 20.0);
}

}  // namespace
}  // namespace warmstart::sim
