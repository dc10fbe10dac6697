#pragma once

// The cost of one guess in the solver's packed variables, for external solvers and tests.

#include <memory>

#include <Eigen/Core>

#include "optimizer/optimizer.h"

namespace warmstart::optimizer {

// The function MincoOptimizer::Solve hands to L-BFGS for one guess, in the solver's variables
// x = [vec(Q); tau], with everything Solve sets up first (durations moved inside the bounds, the
// reference grid). For external solvers and tests (tests/optimizer/scipy_bridge.cc).
class PackedObjective {
 public:
  // Throws std::invalid_argument for a guess Solve would call invalid_input.
  PackedObjective(const OptimizerConfig& config, const PlanningProblem& problem,
                  const InitialGuess& guess);
  ~PackedObjective();
  PackedObjective(const PackedObjective&) = delete;
  PackedObjective& operator=(const PackedObjective&) = delete;

  const Eigen::VectorXd& x0() const;
  // Cost at x, gradient into *gradient; +inf (and a zero gradient) where either is not finite.
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd* gradient);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace warmstart::optimizer
