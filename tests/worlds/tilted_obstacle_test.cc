// Tilted (6-DoF) boxes and cylinders through the world model, collision checking, the known map
// and world JSON. Each general path is checked against an independent one: FCL's distance, an
// upright box equal to a quarter-turned one, or a brute-force sampling of the solid.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "common/error.h"
#include "common/math_constants.h"
#include "worlds/collision_world.h"
#include "worlds/known_map.h"
#include "worlds/scene_generator.h"
#include "worlds/world.h"
#include "worlds/world_json.h"

namespace warmstart::worlds {
namespace {

BoxObstacle TiltedBox() {
  BoxObstacle b;
  b.center = Eigen::Vector3d(4, 1, 2);
  b.size = Eigen::Vector3d(2, 0.6, 1.2);
  b.roll_rad = 0.4;
  b.pitch_rad = -0.6;
  b.yaw_rad = 0.9;
  return b;
}

CylinderObstacle TiltedCylinder() {
  CylinderObstacle c;
  c.center = Eigen::Vector3d(5, -1.5, 2.2);
  c.radius = 0.35;
  c.height = 3;
  c.roll_rad = 1.1;
  c.pitch_rad = 0.3;
  c.yaw_rad = -0.4;
  return c;
}

Eigen::Vector3d RandomPointNear(const AlignedBox& box, std::mt19937_64& rng, double margin) {
  return Eigen::Vector3d(UniformReal(rng, box.min.x() - margin, box.max.x() + margin),
                         UniformReal(rng, box.min.y() - margin, box.max.y() + margin),
                         UniformReal(rng, box.min.z() - margin, box.max.z() + margin));
}

TEST(TiltedObstacleTest, RollPitchYawMatchesSdformatAndRoundTrips) {
  // SDFormat's rpy: fixed axes x, then y, then z.
  const Eigen::Matrix3d R = RotationFromRollPitchYaw(0.3, -0.5, 2.0);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_NEAR((R - expected).norm(), 0, 1e-15);
  EXPECT_NEAR((RollPitchYawFromRotation(R) - Eigen::Vector3d(0.3, -0.5, 2.0)).norm(), 0, 1e-12);
  // Gimbal lock: any roll/yaw split giving the same rotation is fine.
  const Eigen::Matrix3d locked = RotationFromRollPitchYaw(0.2, kPi / 2, 0.5);
  const Eigen::Vector3d rpy = RollPitchYawFromRotation(locked);
  EXPECT_NEAR((RotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z()) - locked).norm(), 0, 1e-9);
}

TEST(TiltedObstacleTest, QuarterTurnRollEqualsTheUprightBoxWithSwappedEdges) {
  BoxObstacle rolled;
  rolled.center = Eigen::Vector3d(1, 2, 3);
  rolled.size = Eigen::Vector3d(1.5, 2.5, 0.8);
  rolled.roll_rad = kPi / 2;
  rolled.yaw_rad = 0.5;
  BoxObstacle upright = rolled;
  upright.roll_rad = 0;
  upright.size = Eigen::Vector3d(1.5, 0.8, 2.5);
  std::mt19937_64 rng(1);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = RandomPointNear(BoundingBox(upright), rng, 1.0);
    ASSERT_NEAR(SignedDistance(rolled, p), SignedDistance(upright, p), 1e-12) << p.transpose();
    const double section = SignedDistanceAtAltitude(upright, p.head<2>(), p.z());
    if (std::isinf(section)) {
      ASSERT_TRUE(std::isinf(SignedDistanceAtAltitude(rolled, p.head<2>(), p.z())));
    } else {
      ASSERT_NEAR(SignedDistanceAtAltitude(rolled, p.head<2>(), p.z()), section, 1e-9)
          << p.transpose();
    }
  }
  EXPECT_NEAR((BoundingBox(rolled).min - BoundingBox(upright).min).norm(), 0, 1e-12);
  EXPECT_NEAR((BoundingBox(rolled).max - BoundingBox(upright).max).norm(), 0, 1e-12);
}

TEST(TiltedObstacleTest, SignedDistanceMatchesFcl) {
  World w;
  w.obstacles = {TiltedBox(), TiltedCylinder()};
  const CollisionWorld collision(w);
  std::mt19937_64 rng(2);
  int outside = 0, inside = 0;
  for (const auto& obstacle : w.obstacles) {
    World single;
    single.obstacles = {obstacle};
    const CollisionWorld fcl(single);
    for (int i = 0; i < 1500; ++i) {
      const Eigen::Vector3d p = RandomPointNear(BoundingBox(obstacle), rng, 1.0);
      const double analytic = SignedDistance(obstacle, p);
      if (analytic > 0.01) {
        // FCL's box distance is analytic; its cylinder goes through GJK (converges to ~1e-5).
        ASSERT_NEAR(fcl.FclDistance(p), analytic, 1e-4)
            << TypeName(obstacle) << " " << p.transpose();
        ++outside;
      } else if (analytic < -0.01) {
        ASSERT_TRUE(collision.Occupied(p));
        ++inside;
      }
      const double clearance = SignedDistance(w, p);
      if (std::abs(clearance - 0.1) > 1e-6) {
        ASSERT_EQ(fcl.SphereCollides(p, 0.1), analytic < 0.1) << p.transpose();
        ASSERT_EQ(collision.SphereCollides(p, 0.1), clearance < 0.1) << p.transpose();
      }
    }
  }
  EXPECT_GT(outside, 1000);
  EXPECT_GT(inside, 40);
}

TEST(TiltedObstacleTest, BoundingBoxesAreTight) {
  // Every surface sample lies inside the bounds, and each face of the bounds is reached.
  std::mt19937_64 rng(3);
  for (const Obstacle& obstacle : {Obstacle(TiltedBox()), Obstacle(TiltedCylinder())}) {
    const AlignedBox box = BoundingBox(obstacle);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (int i = 0; i < 200000; ++i) {
      const Eigen::Vector3d p = RandomPointNear(box, rng, 0.0);
      if (SignedDistance(obstacle, p) > 0) continue;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    EXPECT_TRUE((lo.array() >= box.min.array()).all()) << TypeName(obstacle);
    EXPECT_TRUE((hi.array() <= box.max.array()).all()) << TypeName(obstacle);
    EXPECT_LT((lo - box.min).cwiseAbs().maxCoeff(), 0.06) << TypeName(obstacle);
    EXPECT_LT((hi - box.max).cwiseAbs().maxCoeff(), 0.06) << TypeName(obstacle);
  }
}

// The 2-D section distance against brute force: the section sampled on a fine grid.
void ExpectSectionMatchesSampling(const Obstacle& obstacle, double z, double tolerance_m) {
  const AlignedBox box = BoundingBox(obstacle);
  constexpr double kStepM = 0.005;
  std::vector<Eigen::Vector2d> inside_samples;
  for (double x = box.min.x(); x <= box.max.x(); x += kStepM) {
    for (double y = box.min.y(); y <= box.max.y(); y += kStepM) {
      if (SignedDistance(obstacle, Eigen::Vector3d(x, y, z)) <= 0) inside_samples.push_back({x, y});
    }
  }
  ASSERT_GT(inside_samples.size(), 100u);
  std::mt19937_64 rng(4);
  int outside = 0, inside = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d q = RandomPointNear(box, rng, 0.5).head<2>();
    const double section = SignedDistanceAtAltitude(obstacle, q, z);
    const double solid = SignedDistance(obstacle, Eigen::Vector3d(q.x(), q.y(), z));
    // The section lies in the solid, so the 2-D distance is never below the 3-D one (up to the
    // inscribed polygon of a tilted cylinder's section, 1e-4 x radius / |cos tilt|).
    ASSERT_GE(std::abs(section), std::abs(solid) - 1e-4) << q.transpose();
    if (solid > 0) {
      double nearest = 1e9;
      for (const auto& s : inside_samples) nearest = std::min(nearest, (q - s).norm());
      ASSERT_NEAR(section, nearest, tolerance_m) << q.transpose();
      ++outside;
    } else if (solid < -0.01) {
      ASSERT_LT(section, 0) << q.transpose();
      ++inside;
    }
  }
  EXPECT_GT(outside, 50);
  EXPECT_GT(inside, 5);
}

TEST(TiltedObstacleTest, SectionDistanceMatchesSampling) {
  ExpectSectionMatchesSampling(TiltedBox(), 2.1, 0.01);
  ExpectSectionMatchesSampling(TiltedBox(), 1.6, 0.01);
  ExpectSectionMatchesSampling(TiltedCylinder(), 2.0, 0.01);
  ExpectSectionMatchesSampling(TiltedCylinder(), 2.9, 0.01);
  CylinderObstacle lying = TiltedCylinder();  // axis horizontal: the section is a rectangle
  lying.roll_rad = kPi / 2;
  ExpectSectionMatchesSampling(lying, 2.3, 0.01);
  EXPECT_TRUE(std::isinf(SignedDistanceAtAltitude(lying, {5, -1.5}, 2.2 + 0.36)));
  EXPECT_TRUE(std::isinf(SignedDistanceAtAltitude(TiltedBox(), {4, 1}, 10)));
}

TEST(TiltedObstacleTest, KnownMapSeesTheTiltedSection) {
  World w;
  w.bounds = AlignedBox{Eigen::Vector3d(0, -4, 0), Eigen::Vector3d(9, 4, 5)};
  w.obstacles = {TiltedBox(), TiltedCylinder()};
  KnownMapConfig config;
  config.altitude_m = 2.0;
  const auto map = MakeKnownMap(w, config);
  std::mt19937_64 rng(5);
  int near = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d xy(UniformReal(rng, 1, 8), UniformReal(rng, -3, 3));
    const double truth = SignedDistanceAtAltitude(w, xy, 2.0);
    if (truth > 2.0) continue;
    EXPECT_NEAR(map->Distance(Eigen::Vector3d(xy.x(), xy.y(), 2.0), nullptr), truth, 0.1)
        << xy.transpose();
    ++near;
  }
  EXPECT_GT(near, 500);
}

TEST(TiltedObstacleTest, WorldJsonRoundTripAndUprightOutputUnchanged) {
  World w;
  w.obstacles = {TiltedBox(), TiltedCylinder()};
  BoxObstacle upright;
  upright.yaw_rad = 0.3;
  CylinderObstacle pole;
  w.obstacles.push_back(upright);
  w.obstacles.push_back(pole);
  const nlohmann::json j = WorldToJson(w);
  EXPECT_EQ(j["obstacles"][0]["roll"], 0.4);
  EXPECT_EQ(j["obstacles"][1]["pitch"], 0.3);
  EXPECT_FALSE(j["obstacles"][2].contains("roll"));  // upright output is what it always was
  EXPECT_FALSE(j["obstacles"][3].contains("yaw"));
  const World back = WorldFromJson(j, "mem");
  EXPECT_EQ(WorldToJson(back).dump(), j.dump());
  const auto& c = std::get<CylinderObstacle>(back.obstacles[1]);
  EXPECT_EQ(c.roll_rad, 1.1);
  EXPECT_EQ(c.yaw_rad, -0.4);

  nlohmann::json bad = j;
  bad["obstacles"][1]["pitch"] = "steep";
  try {
    WorldFromJson(bad, "tilted.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("tilted.json"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("pitch"));
  }
}

TEST(TiltedObstacleTest, TopOutlineIsTheProjection) {
  const BoxObstacle b = TiltedBox();
  const auto outline = TopOutline(b);
  ASSERT_GE(outline.size(), 4u);
  // Every corner's projection is inside or on the outline, and each outline vertex is a corner.
  std::mt19937_64 rng(6);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = RandomPointNear(BoundingBox(b), rng, 0.0);
    if (SignedDistance(b, p) > 0) continue;
    for (size_t k = 0; k < outline.size(); ++k) {
      const Eigen::Vector2d e = outline[(k + 1) % outline.size()] - outline[k];
      const Eigen::Vector2d r = p.head<2>() - outline[k];
      ASSERT_GE(e.x() * r.y() - e.y() * r.x(), -1e-9);
    }
  }
  EXPECT_TRUE(TopOutline(SphereObstacle{}).empty());
  EXPECT_TRUE(TopOutline(CylinderObstacle{}).empty());
  EXPECT_GE(TopOutline(TiltedCylinder()).size(), 8u);
}

}  // namespace
}  // namespace warmstart::worlds
