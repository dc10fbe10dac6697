#include "sim/reference_buffer.h"

#include <gtest/gtest.h>

#include "optimizer/optimizer.h"
#include "tests/support/disc_map.h"

namespace warmstart::sim {
namespace {

// x(t) = x0 + v t along x, at z = 2, lasting duration_s.
std::shared_ptr<const Trajectory> Line(double x0, double v, double duration_s) {
  PolynomialPiece piece;
  piece.duration_s = duration_s;
  piece.coefficients.col(0) = Eigen::Vector3d(x0, 0, 2);
  piece.coefficients.col(1) = Eigen::Vector3d(v, 0, 0);
  return std::make_shared<Trajectory>(std::vector<PolynomialPiece>{piece});
}

TEST(ReferenceBufferTest, StartsAsHoverAndHoldsPastTheEnd) {
  ReferenceBuffer buffer(Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(buffer.At(0).position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(buffer.At(100).position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(buffer.At(100).velocity, Eigen::Vector3d::Zero());
  buffer.Splice(Line(1, 1.0, 2.0), 1.0, 1.0, 0);
  EXPECT_NEAR(buffer.At(2.0).position.x(), 2.0, 1e-12);
  EXPECT_NEAR(buffer.At(2.0).velocity.x(), 1.0, 1e-12);
  EXPECT_NEAR(buffer.At(10.0).position.x(), 3.0, 1e-12);  // held at the end, at rest
  EXPECT_EQ(buffer.At(10.0).velocity, Eigen::Vector3d::Zero());
  EXPECT_NEAR(buffer.At(0.5).position.x(), 1.0, 1e-12);  // still the hover before
}

TEST(ReferenceBufferTest, LaterSpliceSupersedesFromItsActivation) {
  ReferenceBuffer buffer(Eigen::Vector3d(0, 0, 2));
  buffer.Splice(Line(0, 1.0, 10.0), 0.0, 0.0, 0);
  buffer.Splice(Line(5, 2.0, 10.0), 3.0, 4.0, 1);
  EXPECT_NEAR(buffer.At(3.5).position.x(), 3.5, 1e-12);      // old one until 4
  EXPECT_NEAR(buffer.At(4.0).position.x(), 5 + 2.0, 1e-12);  // new one at 4 - 3 = 1 s
  // A splice that activates earlier drops the later one.
  buffer.Splice(Line(0, 0.5, 10.0), 2.0, 2.0, 2);
  EXPECT_EQ(buffer.segments().back().replan_index, 2);
  EXPECT_NEAR(buffer.At(6.0).position.x(), 2.0, 1e-12);
  buffer.Prune(5.0);
  EXPECT_EQ(buffer.segments().size(), 1u);
  EXPECT_NEAR(buffer.At(6.0).position.x(), 2.0, 1e-12);
}

TEST(ReferenceBufferTest, OnTimeSpliceOfAnOptimizedTrajectoryIsC2) {
  ReferenceBuffer buffer(Eigen::Vector3d(0, 0, 2));
  buffer.Splice(Line(0, 0.9, 20.0), 0.0, 0.0, 0);
  const testing::DiscMap map({{6.0, 0.3, 0.5}});
  const optimizer::MincoOptimizer optimizer{optimizer::OptimizerConfig()};
  const double t_x = 2.0, foresight = 1.0;
  optimizer::PlanningProblem problem;
  problem.start = buffer.At(t_x + foresight);
  problem.target.position = Eigen::Vector3d(8, 0, 2);
  problem.target.velocity = Eigen::Vector3d(0.8, 0, 0);
  problem.map = &map;
  InitialGuess guess;  // waypoints on the segment, durations [1.5, 1, 1.5] x 1.3 s
  guess.waypoints.resize(2, 2);
  const Eigen::Vector2d p0 = problem.start.position.head<2>(),
                        p1 = problem.target.position.head<2>();
  guess.waypoints.col(0) = p0 + (p1 - p0) / 3.0;
  guess.waypoints.col(1) = p0 + 2.0 * (p1 - p0) / 3.0;
  guess.durations_s = Eigen::Vector3d(1.5, 1.0, 1.5) * 1.3;
  const auto solved = optimizer.Solve(problem, guess);
  ASSERT_TRUE(solved.stats.ok());
  const SpliceOutcome outcome = buffer.SpliceWhenAvailable(
      std::make_shared<Trajectory>(solved.trajectory), t_x + foresight, t_x + 0.0, 1);
  EXPECT_FALSE(outcome.late);
  EXPECT_DOUBLE_EQ(outcome.activation_s, t_x + foresight);
  EXPECT_LT(outcome.jump_position_m.norm(), 1e-9);
  EXPECT_LT(outcome.jump_velocity_mps.norm(), 1e-9);
  EXPECT_LT(outcome.jump_acceleration_mps2.norm(), 1e-9);
  const double ts = outcome.activation_s, eps = 1e-7;
  const State a = buffer.At(ts - eps), b = buffer.At(ts + eps);
  EXPECT_LT((a.position - b.position).norm(), 1e-6);
  EXPECT_LT((a.velocity - b.velocity).norm(), 1e-6);
  EXPECT_LT((a.acceleration - b.acceleration).norm(), 1e-5);
}

TEST(ReferenceBufferTest, LateSpliceJumpsToTheNewTrajectoryAtArrival) {
  ReferenceBuffer buffer(Eigen::Vector3d(0, 0, 2));
  buffer.Splice(Line(0, 1.0, 20.0), 0.0, 0.0, 0);
  // Planned at t_x = 2 from the state at 3 (x = 3), but flying at 0.5 m/s; usable at 2 + 1.6.
  const SpliceOutcome outcome = buffer.SpliceWhenAvailable(Line(3, 0.5, 10.0), 3.0, 3.6, 1);
  EXPECT_TRUE(outcome.late);
  EXPECT_DOUBLE_EQ(outcome.activation_s, 3.6);
  // Old reference at 3.6: 3.6; new at 0.6 s: 3.3.
  EXPECT_NEAR(outcome.jump_position_m.x(), -0.3, 1e-12);
  EXPECT_NEAR(outcome.jump_velocity_mps.x(), -0.5, 1e-12);
  EXPECT_NEAR(buffer.At(3.59).position.x(), 3.59, 1e-12);
  EXPECT_NEAR(buffer.At(3.6).position.x(), 3.3, 1e-12);
}

}  // namespace
}  // namespace warmstart::sim
