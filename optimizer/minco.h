#pragma once

// MINCO (minimum-jerk piecewise polynomials through waypoints) and the gradient propagation from
// coefficients back to waypoints and durations.

#include <Eigen/Core>

#include "optimizer/banded_system.h"

namespace warmstart::optimizer {

// MINCO for integrator order S = 3 (minimum jerk): the unique piecewise degree-5 trajectory
// through waypoints Q with durations T and fixed head/tail position, velocity and acceleration
// that minimises the integral of squared jerk. Coefficients come from a banded 6M x 6M system
// solved in O(M); gradients of any cost K(C, T) propagate back to K(Q, T) through its adjoint.
//
// Layout: coefficients() is 6M x D; rows 6i..6i+5 are piece i's monomial coefficients
// c_0..c_5 (position_i(t) = sum_k c_k t^k, t in [0, T_i]), one column per dimension.
class Minco {
 public:
  // head, tail: D x 3 matrices with columns position, velocity, acceleration.
  void SetConditions(const Eigen::MatrixXd& head, const Eigen::MatrixXd& tail, int piece_count);
  // waypoints: D x (M - 1); durations_s: M, all > 0.
  void SetParameters(const Eigen::MatrixXd& waypoints, const Eigen::VectorXd& durations_s);

  int piece_count() const { return piece_count_; }
  int dimension() const { return static_cast<int>(head_.rows()); }
  const Eigen::MatrixXd& coefficients() const { return coefficients_; }
  const Eigen::VectorXd& durations_s() const { return durations_s_; }

  // Integral of squared jerk over the whole trajectory, closed form.
  double Energy() const;
  // Adds d(Energy)/dC to *grad_coefficients (6M x D) and d(Energy)/dT to *grad_durations (M).
  void AddEnergyGradient(Eigen::MatrixXd* grad_coefficients, Eigen::VectorXd* grad_durations) const;
  // Given the partial derivatives of a cost K with respect to C (6M x D) and T (M, explicit
  // dependence only), returns dK/dQ (D x (M-1)) and the total dK/dT (M) through C(Q, T).
  // `last_piece_at_previous_duration` reproduces the reference implementation's slip: the last
  // piece's term dA/dT_M C evaluated at T_{M-1} (its loop variable) instead of T_M (M >= 2).
  void PropagateGradient(const Eigen::MatrixXd& grad_coefficients,
                         const Eigen::VectorXd& grad_durations_explicit,
                         Eigen::MatrixXd* grad_waypoints, Eigen::VectorXd* grad_durations,
                         bool last_piece_at_previous_duration = false) const;

  // The dense 6M x 6M system matrix, for tests.
  Eigen::MatrixXd DenseSystemMatrix() const;
  // The right-hand side of the system (6M x D), for tests.
  Eigen::MatrixXd RightHandSide() const;

 private:
  void BuildSystem();
  void FillRightHandSide(Eigen::MatrixXd* b) const;

  int piece_count_ = 0;
  Eigen::MatrixXd head_, tail_;
  Eigen::MatrixXd waypoints_;
  Eigen::VectorXd durations_s_;
  BandedSystem system_;
  Eigen::MatrixXd coefficients_;
  mutable Eigen::MatrixXd adjoint_;  // scratch of PropagateGradient, kept to avoid reallocation
};

}  // namespace warmstart::optimizer
