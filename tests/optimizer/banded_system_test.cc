#include "optimizer/banded_system.h"

#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace warmstart::optimizer {
namespace {

TEST(BandedSystemTest, SolvesAndTransposedSolvesMatchDense) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const int n = 30, lower = 3, upper = 2;
  BandedSystem band;
  band.Reset(n, lower, upper);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - lower); j <= std::min(n - 1, i + upper); ++j) {
      dense(i, j) = uniform(rng) + (i == j ? 5.0 : 0.0);  // diagonally dominant
      band(i, j) = dense(i, j);
    }
  }
  band.Factorize();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Random(n, 2);
  Eigen::MatrixXd x = rhs;
  band.Solve(&x);
  EXPECT_LT((dense * x - rhs).norm(), 1e-10);
  Eigen::MatrixXd y = rhs;
  band.SolveTransposed(&y);
  EXPECT_LT((dense.transpose() * y - rhs).norm(), 1e-10);
}

}  // namespace
}  // namespace warmstart::optimizer
