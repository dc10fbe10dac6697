// The px4-iris vehicle: the plant (sim/iris_plant.h) and PX4's cascade (sim/px4_cascade.h),
// closed around the true state (no estimator, no wind).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>

#include "common/math_constants.h"
#include "sim/iris_plant.h"
#include "sim/px4_cascade.h"

namespace warmstart::sim {
namespace {

constexpr double kDt = 0.002;
constexpr double kGravity = 9.81;

ControllerInput TruthOf(const IrisPlant& plant) {
  ControllerInput input;
  input.position_m = plant.state().position_m;
  input.velocity_mps = plant.state().velocity_mps;
  input.attitude = plant.state().attitude.toRotationMatrix();
  input.angular_velocity_radps = plant.state().angular_velocity_radps;
  return input;
}

struct ClosedLoop {
  explicit ClosedLoop(IrisParams iris = {}, Px4Params px4 = {})
      : plant(iris, kGravity), cascade(px4, IrisPlant(iris, kGravity).HoverOutput(), kGravity, kDt) {
    plant.ResetHover(Eigen::Vector3d(0, 0, 2), 0);
  }
  // Runs `seconds` with the set-point of sim time t from `setpoint_at`.
  void Fly(double seconds, const std::function<Setpoint(double)>& setpoint_at,
           const std::function<void(double)>& each_step = nullptr) {
    const int steps = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < steps; ++i, t += kDt) {
      last_outputs = cascade.StepPosition(t, setpoint_at(t), TruthOf(plant));
      plant.Step(last_outputs, kDt);
      if (each_step) each_step(t + kDt);
    }
  }
  IrisPlant plant;
  Px4Cascade cascade;
  MotorOutputs last_outputs{};
  double t = 0;
};

Setpoint HoldAt(const Eigen::Vector3d& p) {
  Setpoint sp;
  sp.position_m = p;
  return sp;
}

double RollOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(2, 1), R(2, 2));
}

TEST(IrisPlantTest, HoverSpeedAndOutputFollowFromTheMotorModel) {
  const IrisPlant plant(IrisParams{}, kGravity);
  // m g = 4 k w^2, and w = 1000 u + 100.
  EXPECT_NEAR(plant.HoverRotorSpeedRadps(), std::sqrt(1.56 * kGravity / (4 * 5.84e-6)), 1e-9);
  EXPECT_NEAR(plant.HoverOutput(), (plant.HoverRotorSpeedRadps() - 100) / 1000, 1e-12);
  EXPECT_NEAR(plant.HoverOutput(), 0.71, 0.01);
}

TEST(IrisPlantTest, MotorLagIsFasterUpThanDown) {
  IrisPlant plant(IrisParams{}, kGravity);
  plant.ResetHover(Eigen::Vector3d(0, 0, 50), 0);
  const double w0 = plant.rotor_speeds_radps()[0];
  const double up = 1100, down = 100;
  auto time_to_63_percent = [&](double output, double target) {
    IrisPlant p = plant;
    MotorOutputs u;
    u.fill(output);
    double t = 0;
    while (std::abs(p.rotor_speeds_radps()[0] - w0) < 0.632 * std::abs(target - w0)) {
      p.Step(u, kDt);
      t += kDt;
    }
    return t;
  };
  EXPECT_NEAR(time_to_63_percent(1.0, up), 0.0125, kDt);
  EXPECT_NEAR(time_to_63_percent(0.0, down), 0.025, kDt);
}

TEST(IrisPlantTest, RotorDragIsAboutPoint56NewtonPerMetrePerSecondAtHover) {
  IrisParams params;
  IrisPlant plant(params, kGravity);
  plant.ResetHover(Eigen::Vector3d(0, 0, 2), 0);
  Eigen::Vector3d force, torque;
  plant.Wrench(Eigen::Vector3d(1, 0, 0), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
               Eigen::Vector3d::Zero(), &force, &torque);
  const double expected = 4 * plant.HoverRotorSpeedRadps() * params.rotor_drag_coefficient;
  EXPECT_NEAR(-force.x(), expected, 1e-9);
  EXPECT_NEAR(expected, 0.566, 0.01);
  // Wind from behind at the vehicle's speed: no air speed, no drag.
  plant.Wrench(Eigen::Vector3d(1, 0, 0), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
               Eigen::Vector3d(1, 0, 0), &force, &torque);
  EXPECT_NEAR(force.x(), 0, 1e-12);
}

TEST(Px4CascadeTest, HoverTrimHoldsPositionWithTheHoverOutput) {
  ClosedLoop loop;
  const Eigen::Vector3d start(0, 0, 2);
  loop.Fly(10, [&](double) { return HoldAt(start); });
  EXPECT_LT((loop.plant.state().position_m - start).norm(), 1e-3);
  EXPECT_LT(loop.plant.state().velocity_mps.norm(), 1e-3);
  for (double u : loop.last_outputs) EXPECT_NEAR(u, loop.plant.HoverOutput(), 0.01);
  for (double w : loop.plant.rotor_speeds_radps()) {
    EXPECT_NEAR(w, loop.plant.HoverRotorSpeedRadps(), 10);
  }
  EXPECT_LT(loop.cascade.velocity_integral().norm(), 0.05);
  EXPECT_LT(loop.cascade.rate_integral().norm(), 0.05);
}

// The 63% rise time and the overshoot of a step of `roll_rad` in the attitude set-point.
void RollStep(double roll_rad, double* rise_s, double* overshoot) {
  IrisPlant plant(IrisParams{}, kGravity);
  plant.ResetHover(Eigen::Vector3d(0, 0, 50), 0);
  Px4Cascade cascade(Px4Params{}, plant.HoverOutput(), kGravity, kDt);
  const Eigen::Quaterniond target(Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
  *rise_s = -1;
  double peak = 0;
  for (int i = 0; i < 1000; ++i) {
    const MotorOutputs u =
        cascade.StepAttitude(i * kDt, target, plant.HoverOutput() / std::cos(roll_rad), TruthOf(plant));
    plant.Step(u, kDt);
    const double roll = RollOf(plant.state().attitude);
    if (*rise_s < 0 && roll >= 0.632 * roll_rad) *rise_s = (i + 1) * kDt;
    peak = std::max(peak, roll);
  }
  *overshoot = peak / roll_rad - 1;
}

TEST(Px4CascadeTest, TiltStepRises63PercentWithinPoint15ToPoint25Seconds) {
  for (double degrees : {5.0, 10.0}) {
    double rise_s, overshoot;
    RollStep(degrees * kPi / 180, &rise_s, &overshoot);
    EXPECT_GE(rise_s, 0.15) << degrees;
    EXPECT_LE(rise_s, 0.25) << degrees;
    EXPECT_LT(overshoot, 0.10) << degrees;
  }
}

TEST(Px4CascadeTest, PitchAndRollStepsAgreeInSign) {
  IrisPlant plant(IrisParams{}, kGravity);
  plant.ResetHover(Eigen::Vector3d(0, 0, 50), 0);
  Px4Cascade cascade(Px4Params{}, plant.HoverOutput(), kGravity, kDt);
  const Eigen::Quaterniond target(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
  for (int i = 0; i < 500; ++i) {
    plant.Step(cascade.StepAttitude(i * kDt, target, plant.HoverOutput(), TruthOf(plant)), kDt);
  }
  const Eigen::Vector3d x_body = plant.state().attitude * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::asin(-x_body.z()), 0.1, 0.01);  // nose down by 0.1 rad
}

TEST(Px4CascadeTest, RateStepRisesWithinTheRateLoopBandwidth) {
  IrisPlant plant(IrisParams{}, kGravity);
  plant.ResetHover(Eigen::Vector3d(0, 0, 50), 0);
  Px4Cascade cascade(Px4Params{}, plant.HoverOutput(), kGravity, kDt);
  const Eigen::Vector3d target(1.0, 0, 0);
  double rise_s = -1;
  for (int i = 0; i < 200 && rise_s < 0; ++i) {
    plant.Step(cascade.StepRates(i * kDt, target, plant.HoverOutput(), TruthOf(plant)), kDt);
    if (plant.state().angular_velocity_radps.x() >= 0.632) rise_s = (i + 1) * kDt;
  }
  // P 0.15 on a normalised torque of about 3.9 N m per unit on J_x 0.029: a loop of about
  // 20 rad/s before the filters and the motor lag slow it.
  EXPECT_GT(rise_s, 0.03);
  EXPECT_LT(rise_s, 0.12);
}

double TiltOf(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

TEST(Px4CascadeTest, SaturationKeepsTheTiltLimitAndTheClimbAndWindsNothingUp) {
  ClosedLoop loop;
  double max_tilt = 0, max_output = 0;
  // A set-point 30 m away and 20 m up: every loop saturates.
  loop.Fly(3, [](double) { return HoldAt(Eigen::Vector3d(30, 0, 22)); },
           [&](double) {
             max_tilt = std::max(max_tilt, TiltOf(loop.plant.state().attitude));
             for (double u : loop.last_outputs) max_output = std::max(max_output, u);
           });
  EXPECT_NEAR(max_output, 1.0, 1e-9);              // the motors do saturate
  // The true tilt: the set-point is limited to 45 degrees; the attitude loop overshoots it a little
  // under the rate limits.
  EXPECT_LE(max_tilt, (45 + 8) * kPi / 180);
  EXPECT_GT(loop.plant.state().velocity_mps.z(), 1.0);  // vertical first: it climbs
  // Then a set-point where the vehicle is: without wound-up integrators it settles quickly.
  const Eigen::Vector3d here = loop.plant.state().position_m;
  loop.Fly(8, [&](double) { return HoldAt(here); });
  EXPECT_LT(loop.plant.state().velocity_mps.norm(), 0.1);
  EXPECT_LT((loop.plant.state().position_m - here).norm(), 3.0);
}

TEST(Px4CascadeTest, SteadyWindIsRejectedByTheVelocityIntegral) {
  ClosedLoop loop;
  const Eigen::Vector3d start(0, 0, 2), wind(3, 0, 0);
  double max_drift = 0;
  const int steps = static_cast<int>(20 / kDt);
  for (int i = 0; i < steps; ++i, loop.t += kDt) {
    const MotorOutputs u = loop.cascade.StepPosition(loop.t, HoldAt(start), TruthOf(loop.plant));
    loop.plant.Step(u, kDt, wind);
    max_drift = std::max(max_drift, loop.plant.state().position_m.x() - start.x());
  }
  EXPECT_GT(max_drift, 0.05);  // blown downwind first
  EXPECT_LT((loop.plant.state().position_m - start).norm(), 0.02);
  // The integral holds the drag of a 3 m/s air speed: about 3 x 0.566 N / 1.56 kg, upwind (-x).
  EXPECT_NEAR(loop.cascade.velocity_integral().x(), -3 * 0.566 / 1.56, 0.15);
}

TEST(Px4CascadeTest, SteadyFlightAbsorbsRotorDragInTheIntegral) {
  ClosedLoop loop;
  const double speed = 1.0;
  loop.Fly(20, [&](double t) {
    Setpoint sp = HoldAt(Eigen::Vector3d(speed * t, 0, 2));
    sp.velocity_mps = Eigen::Vector3d(speed, 0, 0);
    return sp;
  });
  const double error = speed * loop.t - loop.plant.state().position_m.x();
  EXPECT_LT(std::abs(error), 0.02);
  // The integral supplies the acceleration that cancels the drag: about 0.566 N / 1.56 kg.
  EXPECT_NEAR(loop.cascade.velocity_integral().x(), 0.566 / 1.56, 0.05);
}

// The x error of tracking x_sp = A sin(W t) (position set-point only), with drag, the D term and
// noise off, against the linear cascade: position P, velocity PI, and the attitude loop as a
// first-order lag of 1 / MC_ROLL_P between the commanded and the produced acceleration:
//   E / X_sp = (s^2 + G C_v s) / (s^2 + G C_v (s + K_p)),  C_v = K_vp + K_vi / s,
//   G = 1 / (s / K_att + 1).
TEST(Px4CascadeTest, SinusoidErrorMatchesTheLinearCascadeWithin10Percent) {
  IrisParams iris;
  iris.rotor_drag_coefficient = 0;
  iris.rolling_moment_coefficient = 0;
  Px4Params px4;
  px4.mpc_xy_vel_d_acc = 0;
  const double amplitude = 0.3;
  for (double w : {0.5, 1.0, 2.0}) {
    ClosedLoop loop(iris, px4);
    const double period = 2 * kPi / w;
    const double settle = std::ceil(30 / period) * period, measured = 2 * period;
    double in_phase = 0, quadrature = 0;
    int samples = 0;
    loop.Fly(settle + measured,
             [&](double t) { return HoldAt(Eigen::Vector3d(amplitude * std::sin(w * t), 0, 2)); },
             [&](double t) {
               if (t <= settle) return;
               const double error = amplitude * std::sin(w * t) - loop.plant.state().position_m.x();
               in_phase += error * std::sin(w * t);
               quadrature += error * std::cos(w * t);
               ++samples;
             });
    const double simulated = 2 * std::hypot(in_phase, quadrature) / samples;
    const std::complex<double> s(0, w);
    const std::complex<double> velocity_pi = px4.mpc_xy_vel_p_acc + px4.mpc_xy_vel_i_acc / s;
    const std::complex<double> g = 1.0 / (s / px4.mc_roll_p + 1.0);
    const std::complex<double> ratio =
        (s * s + g * velocity_pi * s) / (s * s + g * velocity_pi * (s + px4.mpc_xy_p));
    const double linear = amplitude * std::abs(ratio);
    EXPECT_NEAR(simulated / linear, 1.0, 0.10) << "w = " << w << " rad/s: simulated "
                                               << simulated << " m, linear " << linear << " m";
  }
}

}  // namespace
}  // namespace warmstart::sim
