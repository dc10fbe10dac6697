#pragma once

// An initial guess for the MINCO optimizer: what every initializer produces.

#include <Eigen/Core>

namespace warmstart {

// An initial guess for the MINCO optimizer: intermediate waypoints (D x (M-1), world frame,
// D = planning dimension) and piece durations (M, seconds, > 0).
struct InitialGuess {
  Eigen::MatrixXd waypoints;
  Eigen::VectorXd durations_s;
  int piece_count() const { return static_cast<int>(durations_s.size()); }
};

}  // namespace warmstart
