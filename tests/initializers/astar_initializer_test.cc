#include "initializers/astar_initializer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/disc_map.h"
#include "tests/support/grid_map.h"

namespace warmstart {
namespace {

Observation GridObservation(const MapView* map, Eigen::Vector2d start, Eigen::Vector2d target) {
  Observation obs;
  obs.map = map;
  obs.start.position << start, 2.0;
  obs.target.position << target, 2.0;
  return obs;
}

AstarConfig ExactGridConfig() {
  AstarConfig config;
  config.resolution_m = 0.1;
  config.clearance_m = 0.05;  // exactly the occupied cells are blocked
  config.margin_m = 100;      // the search grid is the map grid
  config.shortcut = false;
  return config;
}

TEST(AstarTest, FreeGridPathIsTheOctileDistance) {
  const testing::GridMap map(20, 20, {});
  AstarInitializer astar(ExactGridConfig());
  // Cell (1,1) to cell (13,6): 5 diagonal and 7 straight steps.
  const auto path = astar.FindPath(
      GridObservation(&map, map.Centre(1, 1), map.Centre(13, 6)), Deadline::Never());
  ASSERT_EQ(path.status, InitStatus::kOk);
  EXPECT_NEAR(path.grid_length_m, 0.1 * (5 * std::sqrt(2.0) + 7), 1e-9);
}

TEST(AstarTest, WallWithAGapMatchesAnIndependentShortestPath) {
  // A wall at x = 10 from y = 0 to 15, open above; start left, target right, both low.
  std::vector<std::pair<int, int>> wall;
  for (int y = 0; y <= 15; ++y) wall.emplace_back(10, y);
  const testing::GridMap map(20, 20, wall);
  AstarInitializer astar(ExactGridConfig());
  const auto path = astar.FindPath(
      GridObservation(&map, map.Centre(5, 2), map.Centre(15, 2)), Deadline::Never());
  ASSERT_EQ(path.status, InitStatus::kOk);
  EXPECT_NEAR(path.grid_length_m, map.ShortestPathLength(5, 2, 15, 2), 1e-9);
  EXPECT_GT(path.grid_length_m, 2.8);  // it had to go around
}

TEST(AstarTest, EnclosedTargetIsNoPath) {
  std::vector<std::pair<int, int>> ring;
  for (int i = 12; i <= 16; ++i) {
    ring.emplace_back(i, 12);
    ring.emplace_back(i, 16);
    ring.emplace_back(12, i);
    ring.emplace_back(16, i);
  }
  const testing::GridMap map(20, 20, ring);
  AstarInitializer astar(ExactGridConfig());
  const Observation obs = GridObservation(&map, map.Centre(2, 2), map.Centre(14, 14));
  const InitResult result = astar.Initialize(obs, Deadline::Never());
  EXPECT_EQ(result.status, InitStatus::kNoPath);
  EXPECT_TRUE(result.candidates.empty());
  EXPECT_GT(result.metrics.at("expanded_nodes"), 100);
}

TEST(AstarTest, ShortcutPathKeepsClearanceAndGivesWaypointsAroundAnObstacle) {
  const testing::DiscMap map({{2.5, 0.0, 0.5}});
  AstarConfig config;
  AstarInitializer astar(config);
  const Observation obs = GridObservation(&map, {0, 0}, {5, 0});
  const auto path = astar.FindPath(obs, Deadline::Never());
  ASSERT_EQ(path.status, InitStatus::kOk);
  EXPECT_LE(path.points.cols(), 5);  // shortcutting leaves few vertices
  for (int k = 0; k + 1 < path.points.cols(); ++k) {
    for (double s = 0; s <= 1; s += 0.01) {
      const Eigen::Vector2d p = path.points.col(k) + s * (path.points.col(k + 1) - path.points.col(k));
      EXPECT_GE(map.Distance(Eigen::Vector3d(p.x(), p.y(), 2), nullptr), config.clearance_m - 1e-9);
    }
  }
  const InitResult result = astar.Initialize(obs, Deadline::Never());
  ASSERT_EQ(result.status, InitStatus::kOk);
  const auto& guess = result.candidates.front();
  EXPECT_GT(std::abs(guess.waypoints(1, 0)) + std::abs(guess.waypoints(1, 1)), 0.5);  // bends
}

TEST(AstarTest, ThreeDimensionalSearchIs26Connected) {
  const testing::DiscMap map({});
  AstarConfig config = ExactGridConfig();
  config.margin_m = 0.55;
  AstarInitializer astar(config);
  Observation obs;
  obs.map = &map;
  obs.dimension = 3;
  obs.start.position = Eigen::Vector3d(0.0, 0.0, 1.0);
  obs.target.position = Eigen::Vector3d(0.5, 0.5, 1.5);
  const auto path = astar.FindPath(obs, Deadline::Never());
  ASSERT_EQ(path.status, InitStatus::kOk);
  EXPECT_NEAR(path.grid_length_m, 5 * std::sqrt(3.0) * 0.1, 1e-9);
}

}  // namespace
}  // namespace warmstart
