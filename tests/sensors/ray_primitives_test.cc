#include "sensors/ray_primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/math_constants.h"

namespace warmstart::sensors {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-12;

// The nearest FirstHit over the primitives of a world of one obstacle.
double HitOf(const worlds::Obstacle& obstacle, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
             double tnear = 0, double tfar = kInf) {
  worlds::World world;
  world.obstacles.push_back(obstacle);
  double t = kInf;
  for (const Primitive& p : Primitives(world)) t = std::min(t, FirstHit(p, o, d, tnear, tfar));
  return t;
}

TEST(RayPrimitivesTest, UprightBox) {
  worlds::BoxObstacle box;
  box.center = Eigen::Vector3d(5, 0, 1);
  box.size = Eigen::Vector3d(2, 2, 2);  // x in [4, 6], y in [-1, 1], z in [0, 2]
  EXPECT_NEAR(HitOf(box, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0)), 4, kTol);
  // t is the ray parameter: a direction twice as long halves it.
  EXPECT_NEAR(HitOf(box, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(2, 0, 0)), 2, kTol);
  // From above, onto the top face z = 2.
  EXPECT_NEAR(HitOf(box, Eigen::Vector3d(5, 0.5, 7), Eigen::Vector3d(0, 0, -1)), 5, kTol);
  // From inside, the first crossing is the way out.
  EXPECT_NEAR(HitOf(box, Eigen::Vector3d(5, 0, 1), Eigen::Vector3d(1, 0, 0)), 1, kTol);
  // Misses: sideways, above, and a box behind the ray.
  EXPECT_EQ(HitOf(box, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 1, 0)), kInf);
  EXPECT_EQ(HitOf(box, Eigen::Vector3d(0, 0, 2.5), Eigen::Vector3d(1, 0, 0)), kInf);
  EXPECT_EQ(HitOf(box, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-1, 0, 0)), kInf);
}

TEST(RayPrimitivesTest, YawedBox) {
  worlds::BoxObstacle box;
  box.center = Eigen::Vector3d(5, 0, 0);
  box.size = Eigen::Vector3d(2, 2, 2);
  box.yaw_rad = kPi / 4;  // seen from above a diamond: |x - 5| + |y| <= sqrt(2)
  EXPECT_NEAR(HitOf(box, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)), 5 - std::sqrt(2.0),
              kTol);
  EXPECT_NEAR(HitOf(box, Eigen::Vector3d(0, 1.2, 0), Eigen::Vector3d(1, 0, 0)),
              5 - (std::sqrt(2.0) - 1.2), kTol);
  // Inside the unrotated box's footprint (|y| <= 1) would be y <= 1; the diamond ends at 1.414.
  EXPECT_EQ(HitOf(box, Eigen::Vector3d(0, 1.5, 0), Eigen::Vector3d(1, 0, 0)), kInf);
}

TEST(RayPrimitivesTest, TiltedBox) {
  worlds::BoxObstacle box;
  box.center = Eigen::Vector3d(5, 0, 0);
  box.size = Eigen::Vector3d(1, 1, 4);
  box.pitch_rad = kPi / 2;  // its long z axis along world x: x in [3, 7], y and z in [-0.5, 0.5]
  EXPECT_NEAR(HitOf(box, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)), 3, kTol);
  EXPECT_NEAR(HitOf(box, Eigen::Vector3d(6.5, 0, 10), Eigen::Vector3d(0, 0, -1)), 9.5, kTol);
  EXPECT_EQ(HitOf(box, Eigen::Vector3d(0, 0, 0.8), Eigen::Vector3d(1, 0, 0)), kInf);
}

TEST(RayPrimitivesTest, UprightCylinder) {
  worlds::CylinderObstacle cylinder;
  cylinder.center = Eigen::Vector3d(0, 5, 0);
  cylinder.radius = 1;
  cylinder.height = 2;  // z in [-1, 1]
  EXPECT_NEAR(HitOf(cylinder, Eigen::Vector3d(0, 0, 0.9), Eigen::Vector3d(0, 1, 0)), 4, kTol);
  // Off the axis by 0.6: the surface is 0.8 short of the axis in y.
  EXPECT_NEAR(HitOf(cylinder, Eigen::Vector3d(0.6, 0, 0), Eigen::Vector3d(0, 1, 0)), 4.2, kTol);
  // Onto the top cap z = 1, and along the axis from below onto the bottom cap.
  EXPECT_NEAR(HitOf(cylinder, Eigen::Vector3d(0, 5, 10), Eigen::Vector3d(0, 0, -1)), 9, kTol);
  EXPECT_NEAR(HitOf(cylinder, Eigen::Vector3d(0.5, 5, -3), Eigen::Vector3d(0, 0, 1)), 2, kTol);
  EXPECT_EQ(HitOf(cylinder, Eigen::Vector3d(0, 0, 1.1), Eigen::Vector3d(0, 1, 0)), kInf);
  EXPECT_EQ(HitOf(cylinder, Eigen::Vector3d(1.1, 0, 0), Eigen::Vector3d(0, 1, 0)), kInf);
}

TEST(RayPrimitivesTest, TiltedCylinder) {
  worlds::CylinderObstacle cylinder;
  cylinder.center = Eigen::Vector3d(5, 0, 0);
  cylinder.radius = 1;
  cylinder.height = 4;
  cylinder.roll_rad = kPi / 2;  // its axis along world y: y in [-2, 2], x^2 + z^2 <= 1 about it
  EXPECT_NEAR(HitOf(cylinder, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)), 4, kTol);
  EXPECT_NEAR(HitOf(cylinder, Eigen::Vector3d(5, -10, 0.5), Eigen::Vector3d(0, 1, 0)), 8, kTol);
  // Upright it would reach z = 2; lying down it ends at z = 1.
  EXPECT_EQ(HitOf(cylinder, Eigen::Vector3d(0, 0, 1.5), Eigen::Vector3d(1, 0, 0)), kInf);
  EXPECT_EQ(HitOf(cylinder, Eigen::Vector3d(0, 2.5, 0), Eigen::Vector3d(1, 0, 0)), kInf);
}

TEST(RayPrimitivesTest, TreeTrunkAndCrown) {
  worlds::TreeObstacle tree;
  tree.base = Eigen::Vector3d(0, 0, 0);
  tree.trunk_radius = 0.2;
  tree.height = 10;
  tree.crown_radius = 2;  // crown from z = 3.5 (radius 2) to its apex z = 10: r = 2 (10 - z) / 6.5
  worlds::World world;
  world.obstacles.push_back(tree);
  const std::vector<Primitive> primitives = Primitives(world);
  ASSERT_EQ(primitives.size(), 2u);
  EXPECT_EQ(primitives[0].kind, Primitive::kCylinder);
  EXPECT_EQ(primitives[1].kind, Primitive::kCone);
  EXPECT_NEAR(primitives[1].bounds.min.z(), 3.5, kTol);
  EXPECT_NEAR(primitives[1].bounds.max.x(), 2, kTol);
  // Below the crown: the trunk.
  EXPECT_NEAR(HitOf(tree, Eigen::Vector3d(-5, 0, 2), Eigen::Vector3d(1, 0, 0)), 4.8, kTol);
  // The crown's side at z = 6.75, where its radius is 1.
  EXPECT_NEAR(HitOf(tree, Eigen::Vector3d(-5, 0, 6.75), Eigen::Vector3d(1, 0, 0)), 4, kTol);
  // From above at 0.5 off the axis: the side at z = 10 - 0.5 * 6.5 / 2 = 8.375.
  EXPECT_NEAR(HitOf(tree, Eigen::Vector3d(0.5, 0, 20), Eigen::Vector3d(0, 0, -1)), 11.625, kTol);
  // From below at 1.5 off the axis (beside the trunk): the crown's base disc at z = 3.5.
  EXPECT_NEAR(HitOf(tree, Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d(0, 0, 1)), 3.5, kTol);
  // Misses: above the apex, and beside the crown where the cone has narrowed.
  EXPECT_EQ(HitOf(tree, Eigen::Vector3d(-5, 0, 10.5), Eigen::Vector3d(1, 0, 0)), kInf);
  EXPECT_EQ(HitOf(tree, Eigen::Vector3d(-5, 1.1, 6.75), Eigen::Vector3d(1, 0, 0)), kInf);
}

TEST(RayPrimitivesTest, Sphere) {
  worlds::SphereObstacle sphere;
  sphere.center = Eigen::Vector3d(0, 0, 5);
  sphere.radius = 2;
  EXPECT_NEAR(HitOf(sphere, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1)), 3, kTol);
  EXPECT_NEAR(HitOf(sphere, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 2)), 1.5, kTol);
  // 1.2 off the centre line: 1.6 short of the centre.
  EXPECT_NEAR(HitOf(sphere, Eigen::Vector3d(1.2, 0, 0), Eigen::Vector3d(0, 0, 1)), 3.4, kTol);
  EXPECT_EQ(HitOf(sphere, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)), kInf);
  EXPECT_EQ(HitOf(sphere, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, -1)), kInf);  // behind
  EXPECT_EQ(HitOf(sphere, Eigen::Vector3d(2.1, 0, 0), Eigen::Vector3d(0, 0, 1)), kInf);
}

TEST(RayPrimitivesTest, HitsAreLimitedToTnearTfar) {
  worlds::SphereObstacle sphere;  // crossed at t = 3 (in) and t = 7 (out)
  sphere.center = Eigen::Vector3d(0, 0, 5);
  sphere.radius = 2;
  const Eigen::Vector3d o(0, 0, 0), d(0, 0, 1);
  EXPECT_EQ(HitOf(sphere, o, d, 0, 3), kInf);  // tfar is excluded
  EXPECT_NEAR(HitOf(sphere, o, d, 0, 3.001), 3, kTol);
  EXPECT_NEAR(HitOf(sphere, o, d, 4, kInf), 7, kTol);  // past the entry: the exit
  EXPECT_EQ(HitOf(sphere, o, d, 7.5, kInf), kInf);
}

TEST(RayPrimitivesTest, InsideIsTheIntervalWithinTheSolid) {
  worlds::World world;
  worlds::BoxObstacle box;
  box.center = Eigen::Vector3d(5, 0, 0);
  box.size = Eigen::Vector3d(2, 2, 2);
  world.obstacles.push_back(box);
  const Primitive p = Primitives(world).at(0);
  const Span s = Inside(p, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR(s.lo, 4, kTol);
  EXPECT_NEAR(s.hi, 6, kTol);
  EXPECT_TRUE(Inside(p, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0)).empty());
}

}  // namespace
}  // namespace warmstart::sensors
