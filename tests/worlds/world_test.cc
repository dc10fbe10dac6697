#include "worlds/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/math_constants.h"

namespace warmstart::worlds {
namespace {

TEST(SignedDistanceTest, YawedBox) {
  BoxObstacle b;
  b.center = Eigen::Vector3d(1, 2, 3);
  b.size = Eigen::Vector3d(2, 1, 4);
  b.yaw_rad = kPi / 2;  // local x along world y
  // Along world y the half extent is 1 (local x), along world x it is 0.5.
  EXPECT_NEAR(SignedDistance(b, Eigen::Vector3d(1, 2 + 3, 3)), 2.0, 1e-12);
  EXPECT_NEAR(SignedDistance(b, Eigen::Vector3d(1 + 3, 2, 3)), 2.5, 1e-12);
  EXPECT_NEAR(SignedDistance(b, Eigen::Vector3d(1, 2, 3 + 2.5)), 0.5, 1e-12);
  EXPECT_NEAR(SignedDistance(b, Eigen::Vector3d(1, 2, 3)), -0.5, 1e-12);
  // Corner region: distance to the edge/corner point.
  EXPECT_NEAR(SignedDistance(b, Eigen::Vector3d(1 + 0.5 + 3, 2 + 1 + 4, 3)), 5.0, 1e-12);
  EXPECT_TRUE(ContainsPoint(b, Eigen::Vector3d(1.4, 2.9, 1.1)));
  EXPECT_FALSE(ContainsPoint(b, Eigen::Vector3d(1.6, 2.0, 3)));
}

TEST(SignedDistanceTest, CylinderSideCapAndRim) {
  CylinderObstacle c;
  c.center = Eigen::Vector3d(0, 0, 2);
  c.radius = 0.5;
  c.height = 4;
  EXPECT_NEAR(SignedDistance(c, Eigen::Vector3d(2, 0, 2)), 1.5, 1e-12);
  EXPECT_NEAR(SignedDistance(c, Eigen::Vector3d(0, 0.2, 5)), 1.0, 1e-12);
  EXPECT_NEAR(SignedDistance(c, Eigen::Vector3d(3.5, 0, 8)), 5.0, 1e-12);  // (3, 4) from the rim
  EXPECT_NEAR(SignedDistance(c, Eigen::Vector3d(0.1, 0, 2)), -0.4, 1e-12);
}

TEST(SignedDistanceTest, TreeTrunkAndCrown) {
  TreeObstacle t;
  t.base = Eigen::Vector3d(0, 0, 0);
  t.trunk_radius = 0.2;
  t.height = 10;
  t.crown_radius = 2;
  // Crown base at z = 3.5, apex at 10. Below the crown only the trunk counts.
  EXPECT_NEAR(SignedDistance(t, Eigen::Vector3d(1.2, 0, 1)), 1.0, 1e-12);
  // Straight above the apex.
  EXPECT_NEAR(SignedDistance(t, Eigen::Vector3d(0, 0, 11)), 1.0, 1e-12);
  // Perpendicular to the slant from a point outside the crown at mid-height.
  Eigen::Vector2d slant = Eigen::Vector2d(-2, 6.5).normalized();  // base rim -> apex
  Eigen::Vector2d normal(slant.y(), -slant.x());                  // outward
  Eigen::Vector2d on = Eigen::Vector2d(2, 3.5) + 0.5 * std::hypot(2, 6.5) * slant;
  Eigen::Vector2d q = on + 0.3 * normal;
  EXPECT_NEAR(SignedDistance(t, Eigen::Vector3d(q.x(), 0, q.y())), 0.3, 1e-12);
  // Below the crown's rim, diagonal to the rim.
  EXPECT_NEAR(SignedDistance(t, Eigen::Vector3d(0, 2.3, 3.1)), 0.5, 1e-12);
  EXPECT_TRUE(ContainsPoint(t, Eigen::Vector3d(1.0, 0, 4)));
  EXPECT_FALSE(ContainsPoint(t, Eigen::Vector3d(1.0, 0, 3.4)));
}

TEST(SignedDistanceTest, Sphere) {
  SphereObstacle s{Eigen::Vector3d(1, 1, 1), 0.5};
  EXPECT_NEAR(SignedDistance(s, Eigen::Vector3d(1, 1, 3)), 1.5, 1e-12);
  EXPECT_NEAR(SignedDistance(s, Eigen::Vector3d(1, 1, 1)), -0.5, 1e-12);
}

TEST(SignedDistanceAtAltitudeTest, CrossSections) {
  TreeObstacle t;
  t.height = 10;
  t.crown_radius = 2;
  t.trunk_radius = 0.2;
  EXPECT_NEAR(SignedDistanceAtAltitude(t, {1, 0}, 2.0), 0.8, 1e-12);  // trunk only
  // At z = 6.75 (half-way up the crown) the crown radius is 1.
  EXPECT_NEAR(SignedDistanceAtAltitude(t, {2, 0}, 6.75), 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(SignedDistanceAtAltitude(t, {0, 0}, 10.5)));
  BoxObstacle b;
  b.center = Eigen::Vector3d(0, 0, 1);
  b.size = Eigen::Vector3d(2, 2, 2);
  b.yaw_rad = kPi / 4;
  EXPECT_NEAR(SignedDistanceAtAltitude(b, {std::sqrt(2.0) + 1, 0}, 1.0), 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(SignedDistanceAtAltitude(b, {0, 0}, 2.5)));
  SphereObstacle s{Eigen::Vector3d(0, 0, 2), 1.0};
  EXPECT_NEAR(SignedDistanceAtAltitude(s, {2, 0}, 2.6), 2 - 0.8, 1e-12);
}

TEST(WorldQueriesTest, OccupiedAndDistanceUseAllObstacles) {
  World w;
  CylinderObstacle c;
  c.center = Eigen::Vector3d(5, 0, 2);
  c.radius = 0.5;
  c.height = 4;
  BoxObstacle b;
  b.center = Eigen::Vector3d(10, 0, 1);
  b.size = Eigen::Vector3d(1, 1, 2);
  w.obstacles = {c, b};
  EXPECT_TRUE(Occupied(w, Eigen::Vector3d(5.2, 0, 2)));
  EXPECT_TRUE(Occupied(w, Eigen::Vector3d(10.4, 0.4, 1.9)));
  EXPECT_FALSE(Occupied(w, Eigen::Vector3d(10.4, 0.4, 2.1)));
  EXPECT_FALSE(Occupied(w, Eigen::Vector3d(7, 0, 2)));
  EXPECT_NEAR(SignedDistance(w, Eigen::Vector3d(7.5, 0, 1)), 2.0, 1e-12);
  EXPECT_NEAR(SignedDistanceAtAltitude(w, {7.5, 0}, 2.0), 2.0, 1e-12);
  EXPECT_NEAR(SignedDistanceAtAltitude(w, {9.0, 0}, 2.5), 3.5, 1e-12);  // box does not reach
  EXPECT_TRUE(std::isinf(SignedDistance(World{}, Eigen::Vector3d::Zero())));
}

TEST(FootprintTest, GapsBetweenDiscsAndRectangles) {
  Footprint disc;
  disc.center = {0, 0};
  disc.radius_m = 1;
  Footprint rect;
  rect.is_disc = false;
  rect.center = {4, 0};
  rect.half_size = {1, 0.5};
  EXPECT_NEAR(Gap(disc, rect), 2.0, 1e-12);
  Footprint rect2 = rect;
  rect2.center = {4, 3};
  rect2.yaw_rad = kPi / 2;  // half extents now 0.5 in x, 1 in y
  EXPECT_NEAR(Gap(rect, rect2), 1.5, 1e-12);
  // A cross: overlapping rectangles with no corner inside the other.
  Footprint a = rect, b = rect;
  a.half_size = {3, 0.2};
  b.half_size = {0.2, 3};
  EXPECT_EQ(Gap(a, b), 0.0);
  // Rotated by 45 deg: corner-to-edge distance.
  Footprint c;
  c.is_disc = false;
  c.center = {0, 0};
  c.half_size = {1, 1};
  c.yaw_rad = kPi / 4;
  Footprint d = c;
  d.yaw_rad = 0;
  d.center = {std::sqrt(2.0) + 1 + 0.7, 0};
  EXPECT_NEAR(Gap(c, d), 0.7, 1e-12);
}

TEST(BoundingBoxTest, YawedBoxAndTree) {
  BoxObstacle b;
  b.size = Eigen::Vector3d(2, 2, 2);
  b.yaw_rad = kPi / 4;
  AlignedBox box = BoundingBox(b);
  EXPECT_NEAR(box.max.x(), std::sqrt(2.0), 1e-12);
  TreeObstacle t;
  t.base = Eigen::Vector3d(1, 1, 0);
  t.crown_radius = 1.5;
  t.height = 6;
  box = BoundingBox(t);
  EXPECT_NEAR(box.min.x(), -0.5, 1e-12);
  EXPECT_NEAR(box.max.z(), 6, 1e-12);
  EXPECT_EQ(TypeName(t), "tree");
}

}  // namespace
}  // namespace warmstart::worlds
