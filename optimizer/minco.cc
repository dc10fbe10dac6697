#include "optimizer/minco.h"

#include <cassert>

#include "common/trajectory.h"

namespace warmstart::optimizer {
namespace {

// Derivative order constrained by each row of joint i's block (rows 6i+3 .. 6i+8): jerk and
// snap continuity, waypoint position, then position, velocity, acceleration continuity. This
// order keeps every pivot of the LU non-zero.
constexpr int kJointRowOrder[6] = {3, 4, 0, 0, 1, 2};
constexpr int kWaypointRow = 2;  // offset of the "position = waypoint" row in a joint block

// Falling factorials k! / (k - order)! for k, order in 0..5.
constexpr double kFalling[6][6] = {{1, 1, 1, 1, 1, 1},     {0, 1, 2, 3, 4, 5},
                                   {0, 0, 2, 6, 12, 20},   {0, 0, 0, 6, 24, 60},
                                   {0, 0, 0, 0, 24, 120},  {0, 0, 0, 0, 0, 120}};

// Powers t^0 .. t^5.
struct Powers {
  explicit Powers(double t) {
    p[0] = 1;
    for (int k = 1; k < 6; ++k) p[k] = p[k - 1] * t;
  }
  // Entry k of the order-th derivative of the monomial basis.
  double Basis(int order, int k) const { return k < order ? 0.0 : kFalling[order][k] * p[k - order]; }
  double p[6];
};

}  // namespace

void Minco::SetConditions(const Eigen::MatrixXd& head, const Eigen::MatrixXd& tail,
                          int piece_count) {
  assert(piece_count >= 1 && head.cols() == 3 && tail.cols() == 3 && head.rows() == tail.rows());
  head_ = head;
  tail_ = tail;
  piece_count_ = piece_count;
}

void Minco::SetParameters(const Eigen::MatrixXd& waypoints, const Eigen::VectorXd& durations_s) {
  assert(waypoints.rows() == dimension() && waypoints.cols() == piece_count_ - 1);
  assert(durations_s.size() == piece_count_);
  waypoints_ = waypoints;
  durations_s_ = durations_s;
  BuildSystem();
  FillRightHandSide(&coefficients_);
  system_.Solve(&coefficients_);
}

namespace {

// Calls set(row, col, value) for every non-zero of the 6M x 6M system matrix.
template <typename Setter>
void ForEachSystemEntry(const Eigen::VectorXd& durations_s, Setter set) {
  const int m = static_cast<int>(durations_s.size());
  set(0, 0, 1.0);  // head position, velocity, acceleration of piece 0 at t = 0
  set(1, 1, 1.0);
  set(2, 2, 2.0);
  for (int i = 0; i + 1 < m; ++i) {
    for (int r = 0; r < 6; ++r) {
      const int row = 6 * i + 3 + r;
      const int order = kJointRowOrder[r];
      const Powers powers(durations_s(i));
      for (int k = order; k < 6; ++k) set(row, 6 * i + k, powers.Basis(order, k));
      if (r != kWaypointRow) {  // continuity: minus the next piece's derivative at t = 0
        set(row, 6 * (i + 1) + order, -kFalling[order][order]);
      }
    }
  }
  for (int order = 0; order < 3; ++order) {
    const Powers powers(durations_s(m - 1));
    for (int k = order; k < 6; ++k) set(6 * m - 3 + order, 6 * (m - 1) + k, powers.Basis(order, k));
  }
}

}  // namespace

void Minco::BuildSystem() {
  system_.Reset(6 * piece_count_, 6, 6);
  ForEachSystemEntry(durations_s_, [this](int r, int c, double v) { system_(r, c) = v; });
  system_.Factorize();
}

void Minco::FillRightHandSide(Eigen::MatrixXd* b) const {
  const int m = piece_count_;
  b->setZero(6 * m, dimension());
  b->topRows(3) = head_.transpose();
  for (int i = 0; i + 1 < m; ++i) b->row(6 * i + 3 + kWaypointRow) = waypoints_.col(i).transpose();
  b->bottomRows(3) = tail_.transpose();
}

Eigen::MatrixXd Minco::RightHandSide() const {
  Eigen::MatrixXd b;
  FillRightHandSide(&b);
  return b;
}

Eigen::MatrixXd Minco::DenseSystemMatrix() const {
  const int n = 6 * piece_count_;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  ForEachSystemEntry(durations_s_, [&dense](int r, int c, double v) { dense(r, c) = v; });
  return dense;
}

double Minco::Energy() const {
  double energy = 0;
  for (int i = 0; i < piece_count_; ++i) {
    const double t1 = durations_s_(i), t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const auto c3 = coefficients_.row(6 * i + 3), c4 = coefficients_.row(6 * i + 4),
               c5 = coefficients_.row(6 * i + 5);
    energy += 36 * c3.squaredNorm() * t1 + 144 * c3.dot(c4) * t2 +
              (192 * c4.squaredNorm() + 240 * c3.dot(c5)) * t3 + 720 * c4.dot(c5) * t4 +
              720 * c5.squaredNorm() * t5;
  }
  return energy;
}

void Minco::AddEnergyGradient(Eigen::MatrixXd* grad_coefficients,
                              Eigen::VectorXd* grad_durations) const {
  for (int i = 0; i < piece_count_; ++i) {
    const double t1 = durations_s_(i), t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const auto c3 = coefficients_.row(6 * i + 3), c4 = coefficients_.row(6 * i + 4),
               c5 = coefficients_.row(6 * i + 5);
    grad_coefficients->row(6 * i + 3) += 72 * c3 * t1 + 144 * c4 * t2 + 240 * c5 * t3;
    grad_coefficients->row(6 * i + 4) += 144 * c3 * t2 + 384 * c4 * t3 + 720 * c5 * t4;
    grad_coefficients->row(6 * i + 5) += 240 * c3 * t3 + 720 * c4 * t4 + 1440 * c5 * t5;
    // d/dT of the integral is the squared jerk at the end of the piece.
    (*grad_durations)(i) += (6 * c3 + 24 * c4 * t1 + 60 * c5 * t2).squaredNorm();
  }
}

void Minco::PropagateGradient(const Eigen::MatrixXd& grad_coefficients,
                              const Eigen::VectorXd& grad_durations_explicit,
                              Eigen::MatrixXd* grad_waypoints,
                              Eigen::VectorXd* grad_durations,
                              bool last_piece_at_previous_duration) const {
  const int m = piece_count_;
  const int dim = dimension();
  // Adjoint: G = A^{-T} dK/dC; then dK/dQ_i = G(waypoint row of joint i) and
  // dK/dT_i = explicit - sum over the rows r that depend on T_i of G_r . (dA_r/dT_i C).
  adjoint_ = grad_coefficients;
  system_.SolveTransposed(&adjoint_);
  grad_waypoints->resize(dim, m - 1);
  *grad_durations = grad_durations_explicit;
  // (dA_r/dT_i C) for a row constraining derivative `order` of piece i is derivative order + 1
  // of piece i at its end.
  auto end_derivative_dot = [&](int piece, const Powers& powers, int order, int adjoint_row) {
    double dot = 0;
    for (int d = 0; d < dim; ++d) {
      double value = 0;
      for (int k = order + 1; k < 6; ++k) {
        value += powers.Basis(order + 1, k) * coefficients_(6 * piece + k, d);
      }
      dot += adjoint_(adjoint_row, d) * value;
    }
    return dot;
  };
  for (int i = 0; i < m; ++i) {
    const bool slip = last_piece_at_previous_duration && i + 1 == m && m >= 2;
    const Powers powers(durations_s_(slip ? i - 1 : i));
    if (i + 1 < m) {
      grad_waypoints->col(i) = adjoint_.row(6 * i + 3 + kWaypointRow).transpose();
      for (int r = 0; r < 6; ++r) {
        (*grad_durations)(i) -= end_derivative_dot(i, powers, kJointRowOrder[r], 6 * i + 3 + r);
      }
    } else {
      for (int order = 0; order < 3; ++order) {
        (*grad_durations)(i) -= end_derivative_dot(i, powers, order, 6 * m - 3 + order);
      }
    }
  }
}

}  // namespace warmstart::optimizer
