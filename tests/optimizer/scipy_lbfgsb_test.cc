#include "optimizer/scipy_lbfgsb.h"

#include <cmath>

#include <gtest/gtest.h>

namespace warmstart::optimizer {
namespace {

double Rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  g.setZero(x.size());
  double f = 0;
  for (int i = 0; i + 1 < x.size(); ++i) {
    const double a = x(i + 1) - x(i) * x(i), b = 1 - x(i);
    f += 100 * a * a + b * b;
    g(i) += -400 * a * x(i) - 2 * b;
    g(i + 1) += 200 * a;
  }
  return f;
}

TEST(ScipyLbfgsbTest, MinimisesRosenbrockAndStopsOnAGradientOrCostTest) {
  Eigen::VectorXd x = Eigen::VectorXd::Constant(6, -1.2);
  double f = 0;
  ScipyLbfgsbSettings tight;
  tight.ftol = 1e-14;
  tight.pgtol = 1e-8;
  tight.max_line_search = 40;
  const ScipyLbfgsbResult r = MinimizeScipyLbfgsb(Rosenbrock, tight, &x, &f);
  EXPECT_TRUE(r.reason == StopReason::kGradient || r.reason == StopReason::kRelativeCost)
      << ToString(r.reason);
  EXPECT_LT(f, 1e-8);
  EXPECT_NEAR(x(0), 1.0, 1e-3);
  EXPECT_GT(r.iterations, 10);
  EXPECT_GE(r.evaluations, r.iterations + 1);
}

TEST(ScipyLbfgsbTest, AStartAtTheMinimumTakesNoIteration) {
  Eigen::VectorXd x = Eigen::VectorXd::Ones(4);
  double f = -1;
  const ScipyLbfgsbResult r = MinimizeScipyLbfgsb(Rosenbrock, {}, &x, &f);
  EXPECT_EQ(r.reason, StopReason::kGradient);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.evaluations, 1);
  EXPECT_EQ(f, 0.0);
}

TEST(ScipyLbfgsbTest, TheIterationLimitIsTestedFirst) {
  Eigen::VectorXd x = Eigen::VectorXd::Constant(4, -1.2);
  double f = 0;
  ScipyLbfgsbSettings settings;
  settings.max_iterations = 3;
  const ScipyLbfgsbResult r = MinimizeScipyLbfgsb(Rosenbrock, settings, &x, &f);
  EXPECT_EQ(r.reason, StopReason::kMaxIterations);
  EXPECT_EQ(r.iterations, 3);
}

TEST(ScipyLbfgsbTest, AGradientThatIsNotTheCostsEndsInALineSearchFailure) {
  // The gradient points uphill: no step along -g decreases f, and with no correction pairs
  // L-BFGS-B ends with ABNORMAL_TERMINATION_IN_LNSRCH after max_line_search trials.
  auto wrong = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = -2 * x;
    return x.squaredNorm();
  };
  Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 1.0);
  double f = 0;
  const ScipyLbfgsbResult r = MinimizeScipyLbfgsb(wrong, {}, &x, &f);
  EXPECT_EQ(r.reason, StopReason::kLineSearchFailed);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.evaluations, 1 + 20);
  EXPECT_EQ(x, Eigen::VectorXd::Constant(3, 1.0));  // the iterate is restored
  EXPECT_EQ(f, 3.0);
}

TEST(ScipyLbfgsbTest, TheFirstTrialStepHasUnitLength) {
  // A quadratic whose first trial point x0 - g / |g| meets the strong Wolfe conditions at once.
  int calls = 0;
  Eigen::VectorXd first_trial;
  auto quadratic = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    if (++calls == 2) first_trial = x;
    g = 2 * x;
    return x.squaredNorm();
  };
  Eigen::VectorXd x(2);
  x << 3.0, 4.0;
  double f = 0;
  MinimizeScipyLbfgsb(quadratic, {}, &x, &f);
  Eigen::VectorXd expected(2);
  expected << 3.0 - 0.6, 4.0 - 0.8;
  EXPECT_NEAR((first_trial - expected).norm(), 0.0, 1e-12);
}

TEST(ScipyLbfgsbTest, AnExactQuadraticConvergesOnTheGradient) {
  // On f = sum c_i x_i^2, L-BFGS with exact line searches reaches the minimum in a few steps.
  auto quadratic = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g.resize(x.size());
    double f = 0;
    for (int i = 0; i < x.size(); ++i) {
      f += (i + 1) * x(i) * x(i);
      g(i) = 2 * (i + 1) * x(i);
    }
    return f;
  };
  Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 1.0);
  double f = 0;
  ScipyLbfgsbSettings settings;
  settings.ftol = 0;
  const ScipyLbfgsbResult r = MinimizeScipyLbfgsb(quadratic, settings, &x, &f);
  EXPECT_EQ(r.reason, StopReason::kGradient);
  EXPECT_LE(x.lpNorm<Eigen::Infinity>(), 1e-4);
}

}  // namespace
}  // namespace warmstart::optimizer
