#include "optimizer/minco.h"

#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "common/trajectory.h"

namespace warmstart::optimizer {
namespace {

struct RandomMinco {
  Minco minco;
  Eigen::MatrixXd head, tail, waypoints;
  Eigen::VectorXd durations;
};

RandomMinco MakeRandom(int pieces, int dim, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-5, 5), duration(0.5, 3.0);
  RandomMinco r;
  r.head = Eigen::MatrixXd(dim, 3);
  r.tail = Eigen::MatrixXd(dim, 3);
  r.waypoints = Eigen::MatrixXd(dim, pieces - 1);
  r.durations = Eigen::VectorXd(pieces);
  for (int i = 0; i < r.head.size(); ++i) r.head(i) = coord(rng) * 0.3;
  for (int i = 0; i < r.tail.size(); ++i) r.tail(i) = coord(rng) * 0.3;
  for (int i = 0; i < r.waypoints.size(); ++i) r.waypoints(i) = coord(rng);
  for (int i = 0; i < pieces; ++i) r.durations(i) = duration(rng);
  r.minco.SetConditions(r.head, r.tail, pieces);
  r.minco.SetParameters(r.waypoints, r.durations);
  return r;
}

Eigen::VectorXd Derivative(const Minco& minco, int piece, double t, int order) {
  return minco.coefficients().middleRows(6 * piece, 6).transpose() * MonomialBasis(t, order);
}

TEST(MincoTest, BoundaryConditionsAndWaypointsHold) {
  for (int pieces : {1, 2, 3, 8}) {
    for (int dim : {2, 3}) {
      auto r = MakeRandom(pieces, dim, 10 * pieces + dim);
      for (int order = 0; order < 3; ++order) {
        EXPECT_LT((Derivative(r.minco, 0, 0, order) - r.head.col(order)).norm(), 1e-9);
        EXPECT_LT((Derivative(r.minco, pieces - 1, r.durations(pieces - 1), order) -
                   r.tail.col(order)).norm(), 1e-9);
      }
      for (int i = 0; i + 1 < pieces; ++i) {
        EXPECT_LT((Derivative(r.minco, i, r.durations(i), 0) - r.waypoints.col(i)).norm(), 1e-9);
      }
    }
  }
}

TEST(MincoTest, ContinuousUpToSnapAtJoints) {
  auto r = MakeRandom(6, 3, 3);
  for (int i = 0; i + 1 < 6; ++i) {
    for (int order = 0; order <= 4; ++order) {
      const Eigen::VectorXd end = Derivative(r.minco, i, r.durations(i), order);
      const Eigen::VectorXd begin = Derivative(r.minco, i + 1, 0, order);
      EXPECT_LT((end - begin).norm(), 1e-9 * std::max(1.0, end.norm())) << "order " << order;
    }
  }
}

TEST(MincoTest, BandedSolveEqualsDenseSolve) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> piece_count(1, 50);
  for (int trial = 0; trial < 20; ++trial) {
    const int pieces = piece_count(rng);
    auto r = MakeRandom(pieces, 3, 1000 + trial);
    const Eigen::MatrixXd dense =
        r.minco.DenseSystemMatrix().fullPivLu().solve(r.minco.RightHandSide());
    const double scale = std::max(1.0, dense.cwiseAbs().maxCoeff());
    EXPECT_LT((dense - r.minco.coefficients()).cwiseAbs().maxCoeff() / scale, 1e-9)
        << "pieces " << pieces;
  }
}

TEST(MincoTest, EnergyEqualsNumericIntegral) {
  auto r = MakeRandom(4, 2, 5);
  double integral = 0;
  for (int i = 0; i < 4; ++i) {
    const int n = 2000;  // Simpson's rule, exact enough for a degree-4 integrand
    const double h = r.durations(i) / n;
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      integral += w * h / 3 * Derivative(r.minco, i, k * h, 3).squaredNorm();
    }
  }
  EXPECT_NEAR(r.minco.Energy(), integral, 1e-8 * integral);
}

TEST(MincoTest, OnePieceIsTheMinimumJerkPolynomial) {
  // With one piece the quintic is fixed by the six boundary conditions alone.
  auto r = MakeRandom(1, 2, 8);
  for (int order = 0; order < 3; ++order) {
    EXPECT_LT((Derivative(r.minco, 0, r.durations(0), order) - r.tail.col(order)).norm(), 1e-9);
  }
}

TEST(MincoTest, EnergyGradientMatchesFiniteDifferences) {
  for (int pieces : {1, 3, 8}) {
    for (int dim : {2, 3}) {
      auto r = MakeRandom(pieces, dim, 77 + pieces * dim);
      Eigen::MatrixXd grad_c = Eigen::MatrixXd::Zero(6 * pieces, dim);
      Eigen::VectorXd grad_t = Eigen::VectorXd::Zero(pieces);
      r.minco.AddEnergyGradient(&grad_c, &grad_t);
      Eigen::MatrixXd grad_q;
      Eigen::VectorXd grad_total_t;
      r.minco.PropagateGradient(grad_c, grad_t, &grad_q, &grad_total_t);
      auto energy = [&](const Eigen::MatrixXd& q, const Eigen::VectorXd& t) {
        Minco m;
        m.SetConditions(r.head, r.tail, pieces);
        m.SetParameters(q, t);
        return m.Energy();
      };
      const double h = 1e-6;
      for (int k = 0; k < r.waypoints.size(); ++k) {
        Eigen::MatrixXd qp = r.waypoints, qm = r.waypoints;
        qp(k) += h;
        qm(k) -= h;
        const double fd = (energy(qp, r.durations) - energy(qm, r.durations)) / (2 * h);
        EXPECT_NEAR(grad_q(k), fd, 1e-5 * std::max(1.0, std::abs(fd)));
      }
      for (int i = 0; i < pieces; ++i) {
        Eigen::VectorXd tp = r.durations, tm = r.durations;
        tp(i) += h;
        tm(i) -= h;
        const double fd = (energy(r.waypoints, tp) - energy(r.waypoints, tm)) / (2 * h);
        EXPECT_NEAR(grad_total_t(i), fd, 1e-5 * std::max(1.0, std::abs(fd)));
      }
    }
  }
}

}  // namespace
}  // namespace warmstart::optimizer
