#include "initializers/planner.h"

#include <gtest/gtest.h>

#include "initializers/astar_initializer.h"
#include "initializers/multistart_initializer.h"
#include "tests/support/disc_map.h"

namespace warmstart {
namespace {

Observation Problem(const MapView* map) {
  Observation obs;
  obs.map = map;
  obs.start.position = Eigen::Vector3d(0, 0, 2);
  obs.target.position = Eigen::Vector3d(5, 0, 2);
  return obs;
}

TEST(PlannerTest, EveryCandidateIsOptimizedAndTheCheapestWins) {
  const testing::DiscMap map({{2.5, 0.0, 0.4}});
  Planner planner("multistart", std::make_unique<MultistartInitializer>(MultistartConfig{}),
                  optimizer::MincoOptimizer(optimizer::OptimizerConfig{}));
  const PlanResult result = planner.Plan(Problem(&map), Deadline::Never());
  ASSERT_TRUE(result.ok);
  ASSERT_EQ(result.optimization.candidates.size(), 3u);
  for (const auto& c : result.optimization.candidates) {
    EXPECT_LE(result.optimization.best().stats.final.total, c.stats.final.total);
  }
  EXPECT_FALSE(result.used_fallback);
  EXPECT_GE(result.total_time_ms, result.opt_time_ms);
}

TEST(PlannerTest, FailedInitializerFallsBackToUniformAndSaysSo) {
  // The target sits inside a closed ring: A* finds no path.
  std::vector<testing::DiscMap::Disc> ring;
  for (int k = 0; k < 24; ++k) {
    ring.push_back({5 + 1.2 * std::cos(k * M_PI / 12), 1.2 * std::sin(k * M_PI / 12), 0.3});
  }
  const testing::DiscMap map(ring);
  Planner planner("astar", std::make_unique<AstarInitializer>(AstarConfig{}),
                  optimizer::MincoOptimizer(optimizer::OptimizerConfig{}));
  const PlanResult result = planner.Plan(Problem(&map), Deadline::Never());
  EXPECT_EQ(result.init.status, InitStatus::kNoPath);
  EXPECT_TRUE(result.used_fallback);
  EXPECT_EQ(result.guesses.size(), 1u);
  EXPECT_TRUE(result.ok);
}

TEST(PlannerTest, WithoutOptimizationTheGuessIsTheTrajectory) {
  const testing::DiscMap map({});
  Planner planner("raw", std::make_unique<MultistartInitializer>(MultistartConfig{}),
                  optimizer::MincoOptimizer(optimizer::OptimizerConfig{}), /*optimize=*/false);
  const PlanResult result = planner.Plan(Problem(&map), Deadline::Never());
  ASSERT_TRUE(result.ok);
  EXPECT_TRUE(result.optimization.candidates.empty());
  EXPECT_NEAR(result.trajectory.duration_s(), 10.0, 1e-9);
}

}  // namespace
}  // namespace warmstart
