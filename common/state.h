#pragma once

// Basic geometric value types: the vehicle's kinematic state and an axis-aligned box.

#include <Eigen/Core>

namespace warmstart {

// Kinematic state of the vehicle's centre of mass, world frame.
struct State {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2
};

// Axis-aligned box, world frame, metres.
struct AlignedBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

}  // namespace warmstart
