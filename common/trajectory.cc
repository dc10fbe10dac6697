#include "common/trajectory.h"

#include <algorithm>
#include <cassert>

namespace warmstart {

Trajectory::Trajectory(std::vector<PolynomialPiece> pieces) : pieces_(std::move(pieces)) {
  for (const auto& piece : pieces_) duration_s_ += piece.duration_s;
}

Eigen::Matrix<double, 6, 1> MonomialBasis(double t, int derivative_order) {
  Eigen::Matrix<double, 6, 1> basis = Eigen::Matrix<double, 6, 1>::Zero();
  for (int k = derivative_order; k < 6; ++k) {
    double factor = 1;
    for (int j = 0; j < derivative_order; ++j) factor *= (k - j);
    double power = 1;
    for (int j = 0; j < k - derivative_order; ++j) power *= t;
    basis(k) = factor * power;
  }
  return basis;
}

Eigen::Vector3d Trajectory::Evaluate(double t_s, int derivative_order) const {
  assert(!pieces_.empty());
  double t = std::clamp(t_s, 0.0, duration_s_);
  size_t i = 0;
  while (i + 1 < pieces_.size() && t > pieces_[i].duration_s) {
    t -= pieces_[i].duration_s;
    ++i;
  }
  t = std::min(t, pieces_[i].duration_s);
  return pieces_[i].coefficients * MonomialBasis(t, derivative_order);
}

State Trajectory::StateAt(double t_s) const {
  State state;
  state.position = Evaluate(t_s, 0);
  state.velocity = Evaluate(t_s, 1);
  state.acceleration = Evaluate(t_s, 2);
  return state;
}

Eigen::Matrix3Xd Trajectory::JointPositions() const {
  Eigen::Matrix3Xd joints(3, std::max(0, piece_count() - 1));
  for (int i = 0; i + 1 < piece_count(); ++i) {
    joints.col(i) = pieces_[i].coefficients * MonomialBasis(pieces_[i].duration_s, 0);
  }
  return joints;
}

}  // namespace warmstart
