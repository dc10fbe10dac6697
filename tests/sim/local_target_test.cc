#include "sim/local_target.h"

#include <gtest/gtest.h>

#include "tests/support/disc_map.h"

namespace warmstart::sim {
namespace {

const Eigen::Vector3d kGoal(30, 0, 2);

TEST(LocalTargetTest, AheadTowardTheGoalWhenClear) {
  const testing::DiscMap map({});
  const LocalTarget t =
      SelectLocalTarget(Eigen::Vector3d(0, 0, 2), kGoal, 2.0, 1.0, map, LocalTargetConfig());
  EXPECT_TRUE(t.clear);
  EXPECT_FALSE(t.is_goal);
  EXPECT_LT((t.state.position - Eigen::Vector3d(5, 0, 2)).norm(), 1e-12);
  EXPECT_LT((t.state.velocity - Eigen::Vector3d(0.8, 0, 0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(t.shift_m, 0.0);
}

TEST(LocalTargetTest, ShiftsLeftFirstThenRight) {
  // Blocks (5, 0) and (5, 1); (5, -1) is clear.
  const testing::DiscMap map({{5.0, 0.6, 0.8}});
  const LocalTarget t =
      SelectLocalTarget(Eigen::Vector3d(0, 0, 2), kGoal, 2.0, 1.0, map, LocalTargetConfig());
  EXPECT_TRUE(t.clear);
  EXPECT_DOUBLE_EQ(t.shift_m, -1.0);
  EXPECT_NEAR(t.state.position.y(), -1.0, 1e-12);
  EXPECT_GE(t.clearance_m, 0.5);
  // The velocity points from the target to the goal, 0.8 v_max.
  EXPECT_NEAR(t.state.velocity.norm(), 0.8 * 2.0 / 2.0, 1e-12);
  EXPECT_GT(t.state.velocity.y(), 0.0);

  const testing::DiscMap left_clear({{5.0, -0.2, 0.6}});
  const LocalTarget l =
      SelectLocalTarget(Eigen::Vector3d(0, 0, 2), kGoal, 2.0, 1.0, left_clear, LocalTargetConfig());
  EXPECT_DOUBLE_EQ(l.shift_m, 1.0);
}

TEST(LocalTargetTest, FallsBackToTheClearestWhenNothingIsClear) {
  LocalTargetConfig config;
  config.max_shift_m = 2.0;
  const testing::DiscMap wall({{5.0, 0.0, 3.0}});  // covers every shift up to 2 m
  const LocalTarget t = SelectLocalTarget(Eigen::Vector3d(0, 0, 2), kGoal, 2.0, 1.0, wall, config);
  EXPECT_FALSE(t.clear);
  EXPECT_NEAR(std::abs(t.shift_m), 2.0, 1e-12);
}

TEST(LocalTargetTest, GoalItselfAtRestWhenWithinDistance) {
  const testing::DiscMap map({{29.0, 0.0, 0.3}});
  const LocalTarget t =
      SelectLocalTarget(Eigen::Vector3d(26, 0.5, 2.1), kGoal, 2.1, 1.0, map, LocalTargetConfig());
  EXPECT_TRUE(t.is_goal);
  EXPECT_LT((t.state.position - Eigen::Vector3d(30, 0, 2.1)).norm(), 1e-12);
  EXPECT_EQ(t.state.velocity, Eigen::Vector3d::Zero());
}

TEST(LocalTargetTest, DirectionFollowsTheGoalBearing) {
  const testing::DiscMap map({});
  const LocalTarget t =
      SelectLocalTarget(Eigen::Vector3d(10, -10, 2), kGoal, 2.0, 1.0, map, LocalTargetConfig());
  const Eigen::Vector3d expected =
      Eigen::Vector3d(10, -10, 2) + 5.0 * Eigen::Vector3d(20, 10, 0).normalized();
  EXPECT_LT((t.state.position - expected).norm(), 1e-12);
}

}  // namespace
}  // namespace warmstart::sim
