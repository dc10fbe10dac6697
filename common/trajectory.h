#pragma once

// Piecewise polynomial trajectories: what the optimizer produces and the controller tracks.

#include <vector>

#include <Eigen/Core>

#include "common/state.h"

namespace warmstart {

// One polynomial piece: position(t) = sum_k coefficients.col(k) * t^k for t in [0, duration_s].
struct PolynomialPiece {
  double duration_s = 0;
  Eigen::Matrix<double, 3, 6> coefficients = Eigen::Matrix<double, 3, 6>::Zero();
};

// A piecewise degree-5 trajectory in world coordinates; time runs from 0 to duration_s().
class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<PolynomialPiece> pieces);

  int piece_count() const { return static_cast<int>(pieces_.size()); }
  const std::vector<PolynomialPiece>& pieces() const { return pieces_; }
  double duration_s() const { return duration_s_; }
  bool empty() const { return pieces_.empty(); }

  // Derivative of the given order (0 position, 1 velocity, ... 5) at time t, clamped to
  // [0, duration_s()].
  Eigen::Vector3d Evaluate(double t_s, int derivative_order) const;
  State StateAt(double t_s) const;
  // Positions at the joints between pieces (M - 1 of them).
  Eigen::Matrix3Xd JointPositions() const;

 private:
  std::vector<PolynomialPiece> pieces_;
  double duration_s_ = 0;
};

// Value of the order-th derivative of the monomial basis [1, t, ..., t^5] at t.
Eigen::Matrix<double, 6, 1> MonomialBasis(double t, int derivative_order);

}  // namespace warmstart
