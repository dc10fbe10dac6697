#include "optimizer/cost.h"

#include <random>

#include <gtest/gtest.h>

#include "optimizer/time_map.h"
#include "tests/support/disc_map.h"

namespace warmstart::optimizer {
namespace {

// A random problem whose straight line crosses discs and whose durations are short enough to
// break the speed limit, so that every term is active.
struct RandomProblem {
  Eigen::MatrixXd head, tail, waypoints;
  Eigen::VectorXd tau;
  testing::DiscMap map{{}};
};

RandomProblem MakeProblem(int pieces, int dim, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  RandomProblem p;
  p.head = Eigen::MatrixXd::Zero(dim, 3);
  p.tail = Eigen::MatrixXd::Zero(dim, 3);
  p.head.col(0)(0) = 0;
  p.tail.col(0)(0) = 2.0 * pieces;
  p.head.col(1)(0) = 0.8;
  p.tail.col(1)(0) = 0.5;
  for (int d = 1; d < dim; ++d) p.head(d, 0) = 2.0 + 0.3 * unit(rng);
  for (int d = 1; d < dim; ++d) p.tail(d, 0) = 2.0 + 0.3 * unit(rng);
  p.waypoints.resize(dim, pieces - 1);
  for (int i = 0; i + 1 < pieces; ++i) {
    p.waypoints(0, i) = 2.0 * (i + 1) + 0.3 * unit(rng);
    for (int d = 1; d < dim; ++d) p.waypoints(d, i) = 2.0 + 0.5 * unit(rng);
  }
  p.tau.resize(pieces);
  for (int i = 0; i < pieces; ++i) p.tau(i) = 0.5 * unit(rng) - 1.0;  // ~1.3 s for 2 m
  std::vector<testing::DiscMap::Disc> discs;
  for (int i = 0; i < pieces; ++i) discs.push_back({2.0 * i + 1.0, 2.0 + 0.6 * unit(rng), 0.3});
  p.map = testing::DiscMap(discs);
  return p;
}

struct Gradient {
  double value;
  Eigen::MatrixXd q;
  Eigen::VectorXd tau;
};

Gradient CostAndGradient(const RandomProblem& p, const CostConfig& config,
                         const Eigen::MatrixXd& q, const Eigen::VectorXd& tau) {
  TimeMap time_map;
  Eigen::VectorXd durations(tau.size());
  for (int i = 0; i < tau.size(); ++i) durations(i) = time_map.Duration(tau(i));
  Minco minco;
  minco.SetConditions(p.head, p.tail, static_cast<int>(tau.size()));
  minco.SetParameters(q, durations);
  CostEvaluator evaluator(config, &p.map, 2.0);
  Eigen::MatrixXd grad_c;
  Eigen::VectorXd grad_t_explicit, grad_t;
  Gradient g;
  g.value = evaluator.Evaluate(minco, &grad_c, &grad_t_explicit).total;
  minco.PropagateGradient(grad_c, grad_t_explicit, &g.q, &grad_t);
  g.tau.resize(tau.size());
  for (int i = 0; i < tau.size(); ++i) g.tau(i) = grad_t(i) * time_map.Derivative(tau(i));
  return g;
}

CostConfig OnlyTerm(int term) {
  CostConfig c;
  c.weight_effort = term == 0 ? 1 : 0;
  c.weight_time = term == 1 ? 1 : 0;
  c.weight_obstacle = term == 2 ? 10000 : 0;
  c.weight_dynamics = term == 3 ? 1 : 0;
  c.max_acceleration_mps2 = 1.0;  // exercise the optional acceleration penalty too
  return c;
}

void ExpectGradientMatchesFiniteDifferences(const RandomProblem& p, const CostConfig& config,
                                            const std::string& label) {
  const Gradient analytic = CostAndGradient(p, config, p.waypoints, p.tau);
  const double h = 1e-6;
  Eigen::VectorXd fd_q(p.waypoints.size()), fd_tau(p.tau.size());
  for (int k = 0; k < p.waypoints.size(); ++k) {
    Eigen::MatrixXd qp = p.waypoints, qm = p.waypoints;
    qp(k) += h;
    qm(k) -= h;
    fd_q(k) = (CostAndGradient(p, config, qp, p.tau).value -
               CostAndGradient(p, config, qm, p.tau).value) / (2 * h);
  }
  for (int i = 0; i < p.tau.size(); ++i) {
    Eigen::VectorXd tp = p.tau, tm = p.tau;
    tp(i) += h;
    tm(i) -= h;
    fd_tau(i) = (CostAndGradient(p, config, p.waypoints, tp).value -
                 CostAndGradient(p, config, p.waypoints, tm).value) / (2 * h);
  }
  const Eigen::VectorXd analytic_q =
      Eigen::Map<const Eigen::VectorXd>(analytic.q.data(), analytic.q.size());
  Eigen::VectorXd fd(fd_q.size() + fd_tau.size()), an(fd.size());
  fd << fd_q, fd_tau;
  an << analytic_q, analytic.tau;
  ASSERT_GT(fd.norm(), 1e-6) << label << ": term inactive, the test would prove nothing";
  EXPECT_LE((an - fd).norm() / fd.norm(), 1e-5) << label << "\nanalytic " << an.transpose()
                                                << "\nfinite   " << fd.transpose();
}

TEST(CostGradientTest, EveryTermAndTotalMatchFiniteDifferences) {
  const char* names[] = {"effort", "time", "obstacle", "dynamics"};
  for (int pieces : {1, 3, 8}) {
    for (int dim : {2, 3}) {
      const RandomProblem p = MakeProblem(pieces, dim, 31 * pieces + dim);
      const std::string where = " M=" + std::to_string(pieces) + " D=" + std::to_string(dim);
      for (int term = 0; term < 4; ++term) {
        ExpectGradientMatchesFiniteDifferences(p, OnlyTerm(term), names[term] + where);
      }
      CostConfig total;
      total.max_acceleration_mps2 = 1.0;
      ExpectGradientMatchesFiniteDifferences(p, total, "total" + where);
      CostConfig smoothed = total;
      smoothed.penalty = PenaltyKind::kSmoothedL1;
      smoothed.smoothing = 0.05;
      ExpectGradientMatchesFiniteDifferences(p, smoothed, "smoothed-L1 total" + where);
    }
  }
}

TEST(CostTest, SampledCostIsContinuousInDuration) {
  // Fixed sample count per piece: a tiny change of T makes a tiny change of the cost.
  const RandomProblem p = MakeProblem(3, 2, 4);
  CostConfig config;
  Eigen::VectorXd tau = p.tau;
  const double base = CostAndGradient(p, config, p.waypoints, tau).value;
  tau(1) += 1e-9;
  EXPECT_NEAR(CostAndGradient(p, config, p.waypoints, tau).value, base, 1e-4 * std::abs(base));
}

TEST(CostGradientTest, FixedStepSamplesHaveTheExactGradientAwayFromTheCountJumps) {
  // N_i = int(T_i / 0.1) is constant near the test point (checked), so the cost is smooth there.
  for (int pieces : {1, 3}) {
    RandomProblem p = MakeProblem(pieces, 2, 11 + pieces);
    TimeMap time_map;
    for (int i = 0; i < pieces; ++i) {
      const double t = time_map.Duration(p.tau(i));
      const double frac = t / 0.1 - std::floor(t / 0.1);
      if (frac < 0.01 || frac > 0.99) p.tau(i) += 0.05;  // keep away from a jump of N_i
    }
    CostConfig config;
    config.sampling = SampleRule::kFixedStep;
    config.max_acceleration_mps2 = 1.0;
    ExpectGradientMatchesFiniteDifferences(p, config, "fixed_step M=" + std::to_string(pieces));
  }
}

TEST(CostTest, FixedStepSamplingIsTheReferencesSum) {
  // One piece of T = 1.27 s: int(12.7) = 12 samples at 0, 0.1, ..., 1.1 s, weights 0.05 at the
  // first and last, 0.1 between; the speed penalty summed by hand.
  RandomProblem p = MakeProblem(1, 2, 5);
  TimeMap time_map;
  Eigen::VectorXd tau(1);
  tau(0) = time_map.Tau(1.27);
  CostConfig config;
  config.sampling = SampleRule::kFixedStep;
  config.weight_obstacle = 0;
  config.max_speed_mps = 0.5;
  Minco minco;
  minco.SetConditions(p.head, p.tail, 1);
  minco.SetParameters(p.waypoints, Eigen::VectorXd::Constant(1, time_map.Duration(tau(0))));
  const CostTerms terms = CostEvaluator(config, &p.map, 2.0).Evaluate(minco, nullptr, nullptr);
  double expected = 0;
  for (int j = 0; j < 12; ++j) {
    Eigen::Matrix<double, 6, 1> b1;
    const double t = j * 0.1;
    b1 << 0, 1, 2 * t, 3 * t * t, 4 * t * t * t, 5 * t * t * t * t;
    const Eigen::Vector2d v = minco.coefficients().topRows(6).transpose() * b1;
    const double violation = std::max(0.0, v.squaredNorm() - 0.25);
    expected += (j == 0 || j == 11 ? 0.05 : 0.1) * violation * violation * violation;
  }
  ASSERT_GT(expected, 0);
  EXPECT_NEAR(terms.dynamics, expected, 1e-12 * expected);
}

TEST(CostGradientTest, TheReferenceTimeGradientIsTheTrapezoidFormulaWithTheStep) {
  // Same cost as fixed_step; only the duration gradient differs, by the reference's formula.
  const RandomProblem p = MakeProblem(3, 2, 17);
  CostConfig exact;
  exact.sampling = SampleRule::kFixedStep;
  CostConfig reference = exact;
  reference.time_gradient = TimeGradient::kReference;
  const Gradient a = CostAndGradient(p, exact, p.waypoints, p.tau);
  const Gradient b = CostAndGradient(p, reference, p.waypoints, p.tau);
  EXPECT_EQ(a.value, b.value);
  EXPECT_LE((a.q - b.q).norm(), 1e-12 * (1 + a.q.norm()));
  EXPECT_GT((a.tau - b.tau).norm(), 1e-6 * (1 + a.tau.norm()));
}

TEST(TimeMapTest, MapsEveryRealIntoTheBoundsAndInverts) {
  TimeMap map;
  for (double tau : {-50.0, -3.0, 0.0, 2.5, 50.0}) {
    const double t = map.Duration(tau);
    EXPECT_GE(t, map.min_s);
    EXPECT_LE(t, map.max_s);
  }
  EXPECT_NEAR(map.Tau(map.Duration(1.3)), 1.3, 1e-12);
  EXPECT_NEAR(map.Derivative(0.4), (map.Duration(0.4 + 1e-6) - map.Duration(0.4 - 1e-6)) / 2e-6,
              1e-8);
}

}  // namespace
}  // namespace warmstart::optimizer
