#include "worlds/collision_world.h"

#include <gtest/gtest.h>

#include <random>

#include "worlds/scene_generator.h"

namespace warmstart::worlds {
namespace {

World MixedWorld() {
  World w;
  BoxObstacle b;
  b.center = Eigen::Vector3d(5, 0, 1.5);
  b.size = Eigen::Vector3d(2, 1, 3);
  b.yaw_rad = 0.6;
  CylinderObstacle c;
  c.center = Eigen::Vector3d(10, 2, 2.5);
  c.radius = 0.4;
  c.height = 5;
  TreeObstacle t;
  t.base = Eigen::Vector3d(15, -1, 0);
  t.trunk_radius = 0.2;
  t.height = 6;
  t.crown_radius = 1.3;
  SphereObstacle s{Eigen::Vector3d(20, 0, 2), 0.8};
  w.obstacles = {b, c, t, s};
  return w;
}

TEST(CollisionWorldTest, PartsPerObstacle) {
  CollisionWorld cw(MixedWorld());
  EXPECT_EQ(cw.part_count(), 5u);  // the tree is a trunk and a crown
}

TEST(CollisionWorldTest, FclDistanceMatchesAnalyticDistance) {
  World w = MixedWorld();
  CollisionWorld cw(w);
  std::mt19937_64 rng(3);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d p(UniformReal(rng, 2, 23), UniformReal(rng, -4, 4), UniformReal(rng, 0, 7));
    double analytic = SignedDistance(w, p);
    EXPECT_NEAR(cw.Clearance(p), analytic, 1e-12);
    if (analytic < 0.01) continue;  // FCL's distance is compared outside the obstacles
    // GJK on the cone converges to ~1e-4; the other primitives are analytic in FCL.
    EXPECT_NEAR(cw.FclDistance(p), analytic, 2e-4) << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(CollisionWorldTest, PerTypeClearanceAgainstHandComputedDistances) {
  CollisionWorld cw(MixedWorld());
  // Cylinder side, 1 m away.
  EXPECT_NEAR(cw.Clearance(Eigen::Vector3d(10, 3.4, 2)), 1.0, 1e-12);
  EXPECT_NEAR(cw.FclDistance(Eigen::Vector3d(10, 3.4, 2)), 1.0, 1e-6);
  // Tree trunk below the crown (crown base at 2.1 m).
  EXPECT_NEAR(cw.Clearance(Eigen::Vector3d(15, -0.3, 1)), 0.5, 1e-12);
  EXPECT_NEAR(cw.FclDistance(Eigen::Vector3d(15, -0.3, 1)), 0.5, 1e-6);
  // Above the apex.
  EXPECT_NEAR(cw.Clearance(Eigen::Vector3d(15, -1, 7)), 1.0, 1e-12);
  EXPECT_NEAR(cw.FclDistance(Eigen::Vector3d(15, -1, 7)), 1.0, 2e-4);
  // Box face along its local y axis (yaw 0.6).
  Eigen::Vector3d ny(-std::sin(0.6), std::cos(0.6), 0);
  EXPECT_NEAR(cw.Clearance(Eigen::Vector3d(5, 0, 1.5) + 1.5 * ny), 1.0, 1e-12);
  EXPECT_NEAR(cw.FclDistance(Eigen::Vector3d(5, 0, 1.5) + 1.5 * ny), 1.0, 1e-6);
  EXPECT_NEAR(cw.Clearance(Eigen::Vector3d(5, 0, 1.5)), -0.5, 1e-12);
  EXPECT_TRUE(std::isinf(CollisionWorld(World{}).Clearance(Eigen::Vector3d::Zero())));
}

TEST(CollisionWorldTest, SphereCollisionAtTheBoundaryPlusMinusOneMillimetre) {
  World w = MixedWorld();
  CollisionWorld cw(w);
  const double r = 0.3, eps = 1e-3;
  struct Probe {
    Eigen::Vector3d surface_point, outward;
  };
  Eigen::Vector3d ny(-std::sin(0.6), std::cos(0.6), 0);
  const double slant_len = std::hypot(1.3, 6 * 0.65);
  Eigen::Vector2d slant_normal(6 * 0.65 / slant_len, 1.3 / slant_len);  // (rho, z) outward
  const Probe probes[] = {
      {Eigen::Vector3d(5, 0, 1.5) + 0.5 * ny, ny},                  // box face
      {Eigen::Vector3d(5, 0, 3.0), Eigen::Vector3d::UnitZ()},       // box top
      {Eigen::Vector3d(10.4, 2, 2.5), Eigen::Vector3d::UnitX()},    // cylinder side
      {Eigen::Vector3d(10, 2, 5), Eigen::Vector3d::UnitZ()},        // cylinder cap
      {Eigen::Vector3d(15, -1.2, 1.0), -Eigen::Vector3d::UnitY()},  // trunk
      {Eigen::Vector3d(15 + 0.65, -1, 2.1 + 0.5 * 3.9),             // crown slant
       Eigen::Vector3d(slant_normal.x(), 0, slant_normal.y())},
      {Eigen::Vector3d(20, 0, 2.8), Eigen::Vector3d::UnitZ()},  // sphere
  };
  for (const auto& probe : probes) {
    ASSERT_NEAR(SignedDistance(w, probe.surface_point), 0.0, 1e-9)
        << probe.surface_point.transpose();
    Eigen::Vector3d out = probe.surface_point + (r + eps) * probe.outward;
    Eigen::Vector3d in = probe.surface_point + (r - eps) * probe.outward;
    EXPECT_FALSE(cw.SphereCollides(out, r)) << probe.surface_point.transpose();
    EXPECT_TRUE(cw.SphereCollides(in, r)) << probe.surface_point.transpose();
  }
  EXPECT_FALSE(cw.SphereCollides(Eigen::Vector3d(0, 0, 2), 0.5));
}

TEST(CollisionWorldTest, SweptCheckReturnsFirstCollidingSample) {
  CollisionWorld cw(MixedWorld());
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i <= 100; ++i) line.emplace_back(0.1 * i, 0, 2);  // x 0..10 hits the box
  auto hit = cw.SweptCheck(line, 0.2);
  ASSERT_TRUE(hit.has_value());
  Eigen::Vector3d p = line[*hit];
  EXPECT_LE(cw.Clearance(p), 0.2);
  EXPECT_GT(cw.Clearance(line[*hit - 1]), 0.2);
  std::vector<Eigen::Vector3d> clear = {Eigen::Vector3d(0, -5, 2), Eigen::Vector3d(25, -5, 2)};
  EXPECT_FALSE(cw.SweptCheck(clear, 0.2).has_value());
  EXPECT_FALSE(cw.SweptCheck({}, 0.2).has_value());
}

TEST(CollisionWorldTest, CollisionAgreesWithClearanceOnGeneratedScenes) {
  for (const char* scene : {"poles", "forest", "bricks", "random-9"}) {
    World w = GenerateScene(scene, 11);
    CollisionWorld cw(w);
    std::mt19937_64 rng(5);
    for (int i = 0; i < 3000; ++i) {
      Eigen::Vector3d p(UniformReal(rng, 0, 30), UniformReal(rng, -9, 9), UniformReal(rng, 0, 6));
      double d = cw.Clearance(p);
      const double r = 0.3;
      if (std::abs(d - r) < 1e-3) continue;  // too close to call for GJK
      EXPECT_EQ(cw.Occupied(p), Occupied(w, p));
      EXPECT_EQ(cw.SphereCollides(p, r), d < r) << scene << " " << p.transpose() << " d=" << d;
    }
  }
}

}  // namespace
}  // namespace warmstart::worlds
