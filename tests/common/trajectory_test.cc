#include "common/trajectory.h"

#include <gtest/gtest.h>

namespace warmstart {
namespace {

TEST(TrajectoryTest, EvaluatesPiecesInSequence) {
  PolynomialPiece a, b;
  a.duration_s = 1;
  a.coefficients.col(1) = Eigen::Vector3d(1, 0, 0);  // x = t
  b.duration_s = 2;
  b.coefficients.col(0) = Eigen::Vector3d(1, 0, 0);
  b.coefficients.col(2) = Eigen::Vector3d(0, 1, 0);  // y = t^2
  Trajectory traj({a, b});
  EXPECT_DOUBLE_EQ(traj.duration_s(), 3);
  EXPECT_DOUBLE_EQ(traj.Evaluate(0.5, 0).x(), 0.5);
  EXPECT_DOUBLE_EQ(traj.Evaluate(2.0, 0).y(), 1.0);
  EXPECT_DOUBLE_EQ(traj.Evaluate(2.0, 1).y(), 2.0);
  EXPECT_DOUBLE_EQ(traj.Evaluate(2.0, 2).y(), 2.0);
  EXPECT_DOUBLE_EQ(traj.Evaluate(10.0, 0).y(), 4.0);  // clamped to the end
  EXPECT_EQ(traj.JointPositions().cols(), 1);
  EXPECT_DOUBLE_EQ(traj.JointPositions()(0, 0), 1.0);
}

TEST(MonomialBasisTest, Derivatives) {
  auto b = MonomialBasis(2.0, 3);
  EXPECT_DOUBLE_EQ(b(3), 6);
  EXPECT_DOUBLE_EQ(b(4), 48);
  EXPECT_DOUBLE_EQ(b(5), 240);
  EXPECT_DOUBLE_EQ(b(2), 0);
}

}  // namespace
}  // namespace warmstart
