#include "worlds/world_stats.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace warmstart::worlds {
namespace {

// 10 x 10 m, flight plane z = 2: a 2 x 2 m box on a cell boundary of the 0.1 m grid (400 of the
// 10000 samples), a cylinder below the plane and a sphere above it (neither cuts it).
World SmallWorld() {
  World w;
  w.name = "small";
  w.start = Eigen::Vector3d(1, 1, 2);
  w.goal = Eigen::Vector3d(9, 9, 2);
  w.bounds.min = Eigen::Vector3d(0, 0, 0);
  w.bounds.max = Eigen::Vector3d(10, 10, 5);
  BoxObstacle box;
  box.center = Eigen::Vector3d(5, 5, 2);
  box.size = Eigen::Vector3d(2, 2, 4);
  CylinderObstacle low;
  low.center = Eigen::Vector3d(8, 2, 0.5);
  low.radius = 0.5;
  low.height = 1;
  SphereObstacle high;
  high.center = Eigen::Vector3d(2, 8, 4);
  high.radius = 0.5;
  w.obstacles = {box, low, high};
  return w;
}

TEST(WorldStatsTest, CountsBoundsAndTheFreeFractionOfTheFlightPlane) {
  const WorldStats s = ComputeWorldStats(SmallWorld());
  EXPECT_EQ(s.obstacle_count, 3);
  EXPECT_EQ(s.obstacles_by_type,
            (std::map<std::string, int>{{"box", 1}, {"cylinder", 1}, {"sphere", 1}}));
  ASSERT_TRUE(s.obstacle_extent.has_value());
  EXPECT_NEAR((s.obstacle_extent->min - Eigen::Vector3d(1.5, 1.5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((s.obstacle_extent->max - Eigen::Vector3d(8.5, 8.5, 4.5)).norm(), 0, 1e-12);
  EXPECT_EQ(s.altitude_m, 2);
  EXPECT_EQ(s.grid_cells_x, 100);
  EXPECT_EQ(s.grid_cells_y, 100);
  EXPECT_EQ(s.samples, 10000);
  EXPECT_EQ(s.free_samples, 9600);
  EXPECT_DOUBLE_EQ(s.free_fraction, 0.96);
}

TEST(WorldStatsTest, AnEmptyWorldIsAllFreeAndAPartialCellCounts) {
  World w = SmallWorld();
  w.obstacles.clear();
  w.bounds.max.x() = 10.05;  // 101 cells of 0.0995 m across
  const WorldStats s = ComputeWorldStats(w);
  EXPECT_FALSE(s.obstacle_extent.has_value());
  EXPECT_EQ(s.grid_cells_x, 101);
  EXPECT_EQ(s.free_fraction, 1.0);
  EXPECT_TRUE(s.obstacles_by_type.empty());
}

TEST(WorldStatsTest, DiffOfAWorldWithOneBoxMoved2mReports2m) {
  const World a = SmallWorld();
  World b = a;
  std::get<BoxObstacle>(b.obstacles[0]).center.x() += 2;
  const WorldDiff d = DiffWorlds(a, b);
  EXPECT_TRUE(d.matched_by_order);
  ASSERT_EQ(d.matches.size(), 3u);
  ASSERT_EQ(d.largest_displacement, 0);
  EXPECT_DOUBLE_EQ(d.matches[0].displacement_m, 2.0);
  EXPECT_EQ(d.matches[1].displacement_m, 0.0);
  for (const auto& m : d.matches) EXPECT_FALSE(m.size_changed);
  EXPECT_TRUE(d.unmatched_a.empty());
  EXPECT_TRUE(d.unmatched_b.empty());

  const WorldDiff same = DiffWorlds(a, a);
  EXPECT_EQ(same.matches[same.largest_displacement].displacement_m, 0.0);
}

TEST(WorldStatsTest, DiffMatchesByNearestCentreWhenTheOrderDiffers) {
  const World a = SmallWorld();
  World b;
  // B: the sphere first, the box grown and moved 0.5 m, an extra box far away; no cylinder.
  BoxObstacle grown = std::get<BoxObstacle>(a.obstacles[0]);
  grown.size = Eigen::Vector3d(3, 2, 4);
  grown.center.y() += 0.5;
  BoxObstacle extra;
  extra.center = Eigen::Vector3d(30, 0, 1);
  b.obstacles = {a.obstacles[2], extra, grown};
  const WorldDiff d = DiffWorlds(a, b);
  EXPECT_FALSE(d.matched_by_order);
  ASSERT_EQ(d.matches.size(), 2u);
  EXPECT_EQ(d.matches[0].index_a, 0);  // the box: nearest box of B is the grown one
  EXPECT_EQ(d.matches[0].index_b, 2);
  EXPECT_DOUBLE_EQ(d.matches[0].displacement_m, 0.5);
  EXPECT_TRUE(d.matches[0].size_changed);
  EXPECT_EQ(d.matches[1].index_a, 2);  // the sphere
  EXPECT_EQ(d.matches[1].index_b, 0);
  EXPECT_FALSE(d.matches[1].size_changed);
  EXPECT_EQ(d.largest_displacement, 0);
  EXPECT_EQ(d.unmatched_a, std::vector<int>{1});
  EXPECT_EQ(d.unmatched_b, std::vector<int>{1});
}

TEST(WorldStatsTest, ABoxTurnedByHalfATurnIsUnchanged) {
  World a = SmallWorld(), b = SmallWorld();
  std::get<BoxObstacle>(b.obstacles[0]).yaw_rad = M_PI;
  EXPECT_NEAR(DiffWorlds(a, b).matches[0].yaw_change_rad, 0, 1e-12);
  std::get<BoxObstacle>(b.obstacles[0]).yaw_rad = 0.3;
  EXPECT_NEAR(DiffWorlds(a, b).matches[0].yaw_change_rad, 0.3, 1e-12);
  EXPECT_EQ(Dimensions(a.obstacles[1]), (std::vector<double>{0.5, 1}));
  EXPECT_EQ(ReferencePoint(a.obstacles[2]), Eigen::Vector3d(2, 8, 4));
}

}  // namespace
}  // namespace warmstart::worlds
