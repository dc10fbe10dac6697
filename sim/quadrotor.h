#pragma once

// Rigid-body quadrotor dynamics: four rotors in an X configuration, each with a first-order lag
// from its commanded to its actual thrust, thrust limits per rotor, reaction (yaw) torque
// proportional to thrust, and linear drag in the body frame. Integrated with classical RK4 at a
// fixed step. World frame: z up, gravity -z. Body frame: x forward, y left, z up.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "common/config_archive.h"

namespace warmstart::sim {

// Which vehicle a flight flies (key vehicle.model).
enum class VehicleModel {
  kIdeal,    // "ideal": this file's Quadrotor with sim/controller.h's geometric tracker
  kPx4Iris,  // "px4-iris": sim/iris_plant.h with sim/px4_cascade.h (sections "iris", "px4")
};
const EnumNames<VehicleModel>& VehicleModelNames();

// Physical parameters of the ideal vehicle; the defaults describe a 1.5 kg Iris-class vehicle.
// `model` and `gravity_mps2` apply to both vehicles.
struct VehicleParams {
  VehicleModel model = VehicleModel::kIdeal;
  double mass_kg = 1.5;                                        // total mass
  Eigen::Vector3d inertia_kgm2{0.029125, 0.029125, 0.055225};  // principal moments, body axes
  double arm_length_m = 0.25;                                  // centre to each rotor
  double max_rotor_thrust_n = 7.0;                             // per rotor (T/W ~ 1.9)
  double min_rotor_thrust_n = 0.0;                             // per rotor
  double yaw_torque_per_thrust_m = 0.06;                       // reaction torque / thrust
  double motor_time_constant_s = 0.02;                         // first-order rotor lag
  Eigen::Vector3d drag_coefficients_nspm{0.25, 0.25, 0.35};    // body-frame linear drag, N/(m/s)
  double gravity_mps2 = 9.81;                                  // magnitude, along -z

  template <class Archive>
  void Serialize(Archive* a) {
    VisitUnlessDefault(a, /*always=*/false, "model", &model, VehicleModel::kIdeal,
                       VehicleModelNames());
    a->Visit("mass_kg", &mass_kg, Positive());
    a->Visit("inertia_kgm2", &inertia_kgm2, Positive());
    a->Visit("arm_length_m", &arm_length_m, Positive());
    a->Visit("max_rotor_thrust_n", &max_rotor_thrust_n, Positive());
    a->Visit("min_rotor_thrust_n", &min_rotor_thrust_n, NonNegative());
    a->Visit("yaw_torque_per_thrust_m", &yaw_torque_per_thrust_m, Positive());
    a->Visit("motor_time_constant_s", &motor_time_constant_s, Positive());
    a->Visit("drag_coefficients_nspm", &drag_coefficients_nspm, NonNegative());
    a->Visit("gravity_mps2", &gravity_mps2, Positive());
  }
};

// Rotor thrusts (N), in the order front-left, rear-left, rear-right, front-right.
using RotorThrusts = std::array<double, 4>;

// Collective thrust (N, along body z) and body torques (N m).
struct Wrench {
  double thrust_n = 0;
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();
};

// Maps rotor thrusts to a body wrench and back (the X-configuration mixer).
class Mixer {
 public:
  explicit Mixer(const VehicleParams& params);
  Wrench ToWrench(const RotorThrusts& thrusts) const;
  // The rotor thrusts that produce `wrench`, each clamped to the rotor limits. When the torque
  // cannot be met within the limits, the collective thrust is kept as far as possible and the
  // torques are scaled down together (attitude before altitude would need a priority scheme;
  // scaling keeps the torque direction).
  RotorThrusts ToThrusts(const Wrench& wrench) const;

 private:
  Eigen::Matrix4d allocation_;  // [thrust; torque] = allocation_ * rotor thrusts
  Eigen::Matrix4d inverse_;
  double min_n_, max_n_;
};

struct QuadrotorState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();              // world
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();            // world
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();      // body to world
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  // body
  RotorThrusts rotor_thrusts_n{0, 0, 0, 0};                          // actual (lagged) thrusts
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();       // world, at the last step

  Eigen::Isometry3d Pose() const;
  double Yaw() const;  // heading of body x about world z
};

class Quadrotor {
 public:
  explicit Quadrotor(VehicleParams params = {});

  // Resets to a hover at `position_m` with heading `yaw_rad`: zero velocity, rotors at the
  // hover thrust.
  void ResetHover(const Eigen::Vector3d& position_m, double yaw_rad);
  // Advances the state by dt_s (RK4) with the rotor thrust commands held constant (clamped to
  // the rotor limits).
  void Step(const RotorThrusts& commanded_n, double dt_s);

  const QuadrotorState& state() const { return state_; }
  QuadrotorState& mutable_state() { return state_; }
  const VehicleParams& params() const { return params_; }
  const Mixer& mixer() const { return mixer_; }
  double HoverThrustPerRotorN() const { return params_.mass_kg * params_.gravity_mps2 / 4.0; }

 private:
  // Packed state: p(3) v(3) q(4: w x y z) omega(3) rotor thrusts(4).
  using Vector17 = Eigen::Matrix<double, 17, 1>;
  Vector17 Derivative(const Vector17& x, const RotorThrusts& commanded_n) const;
  static Vector17 Pack(const QuadrotorState& s);
  static void Unpack(const Vector17& x, QuadrotorState* s);

  VehicleParams params_;
  Mixer mixer_;
  QuadrotorState state_;
};

}  // namespace warmstart::sim
