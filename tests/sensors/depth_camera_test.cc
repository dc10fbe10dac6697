#include "sensors/depth_camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "common/error.h"
#include "common/math_constants.h"
#include "sensors/view_integration.h"
#include "tests/support/cube_mesh.h"
#include "tests/support/error_of.h"
#include "worlds/scene_generator.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::sensors {
namespace {

using ::testing::HasSubstr;
constexpr double kTol = 1e-4;

worlds::World WallAt(double x_m) {
  worlds::World w;
  worlds::BoxObstacle b;
  b.center = Eigen::Vector3d(x_m + 0.5, 0, 2);
  b.size = Eigen::Vector3d(1, 40, 10);
  w.obstacles.push_back(b);
  return w;
}

// The world-frame direction of pixel (u, v) scaled so that its camera z component is 1.
Eigen::Vector3d PixelRay(const DepthCamera& camera, const Eigen::Isometry3d& T_world_body, int u,
                         int v) {
  const CameraIntrinsics& k = camera.intrinsics();
  Eigen::Vector3d c((u + 0.5 - k.cx_px) / k.fx_px, (v + 0.5 - k.cy_px) / k.fy_px, 1.0);
  return (T_world_body * camera.config().T_body_camera).linear() * c;
}

// Independent reference: sphere tracing with the exact signed distance of world.h.
double TraceDepth(const worlds::World& w, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                  double t_min, double t_max) {
  double t = t_min;
  const double speed = dir.norm();
  for (int i = 0; i < 100000 && t < t_max; ++i) {
    double d = worlds::SignedDistance(w, origin + t * dir);
    if (d < 1e-9) return t;
    t += d / speed;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(DepthCameraTest, DefaultConfigAndIntrinsics) {
  DepthCamera camera(worlds::World{});
  const CameraIntrinsics& k = camera.intrinsics();
  EXPECT_EQ(k.width_px, 640);
  EXPECT_EQ(k.height_px, 480);
  EXPECT_NEAR(k.fx_px, 320 / std::tan(43.5 * kPi / 180), 1e-9);
  EXPECT_NEAR(k.fy_px, 240 / std::tan(29.0 * kPi / 180), 1e-9);
  EXPECT_EQ(k.cx_px, 320);
  EXPECT_EQ(k.cy_px, 240);
  DepthImage image = camera.Render(Eigen::Isometry3d::Identity(), 1.5);
  EXPECT_EQ(image.width(), 640);
  EXPECT_EQ(image.height(), 480);
  EXPECT_EQ(image.depth_m.size(), 640u * 480u);
  EXPECT_EQ(image.stamp_s, 1.5);
  for (float z : image.depth_m) ASSERT_TRUE(std::isinf(z));  // nothing to hit
  EXPECT_EQ(HitFraction(image), 0.0);
}

TEST(DepthCameraTest, ConfiguredSizeAndFov) {
  CameraConfig config;
  config.width_px = 320;
  config.height_px = 200;
  config.horizontal_fov_deg = 90;
  config.vertical_fov_deg = 60;
  DepthCamera camera(WallAt(3), config);
  EXPECT_NEAR(camera.intrinsics().fx_px, 160, 1e-9);
  EXPECT_NEAR(camera.intrinsics().fy_px, 100 / std::tan(kPi / 6), 1e-9);
  DepthImage image = camera.Render(PoseFromYaw({0, 0, 2}, 0), 0);
  EXPECT_EQ(image.width(), 320);
  EXPECT_EQ(image.height(), 200);
  EXPECT_EQ(image.intrinsics.fx_px, camera.intrinsics().fx_px);
}

TEST(DepthCameraTest, WallAtKnownDistanceHasConstantZDepth) {
  DepthCamera camera(WallAt(5));
  DepthImage image = camera.Render(PoseFromYaw({0, 0, 2}, 0), 0);
  for (int v = 0; v < image.height(); ++v) {
    for (int u = 0; u < image.width(); ++u) ASSERT_NEAR(image.at(u, v), 5.0, kTol) << u << "," << v;
  }
  EXPECT_EQ(HitFraction(image), 1.0);
  // Turned around, the wall is behind the camera.
  EXPECT_EQ(HitFraction(camera.Render(PoseFromYaw({0, 0, 2}, kPi), 0)), 0.0);
  // A wall along y = 4 seen with yaw 90 deg.
  worlds::World side;
  worlds::BoxObstacle b;
  b.center = Eigen::Vector3d(0, 4.5, 2);
  b.size = Eigen::Vector3d(40, 1, 10);
  side.obstacles.push_back(b);
  DepthImage turned = DepthCamera(side).Render(PoseFromYaw({1, 0, 2}, kPi / 2), 0);
  EXPECT_NEAR(turned.at(17, 400), 4.0, kTol);
}

TEST(DepthCameraTest, BeyondRangeAndTooCloseAreNoReturn) {
  DepthCamera far(WallAt(12));
  EXPECT_EQ(HitFraction(far.Render(PoseFromYaw({0, 0, 2}, 0), 0)), 0.0);
  CameraConfig config;
  config.min_range_m = 0.5;
  DepthCamera near(WallAt(0.3), config);  // the camera sees the wall at 0.3 m: below min range
  // The ray continues inside the wall and leaves it through the far face at 1.3 m: a camera
  // inside an obstacle sees the inside of its surface.
  DepthImage image = near.Render(PoseFromYaw({0, 0, 2}, 0), 0);
  EXPECT_NEAR(image.at(320, 240), 1.3, kTol);
}

TEST(DepthCameraTest, CylinderStraightAhead) {
  worlds::World w;
  worlds::CylinderObstacle c;
  c.center = Eigen::Vector3d(6, 0, 2);
  c.radius = 0.5;
  c.height = 4;
  w.obstacles.push_back(c);
  DepthCamera camera(w);
  const Eigen::Isometry3d T = PoseFromYaw({0, 0, 2}, 0);
  DepthImage image = camera.Render(T, 0);
  int hits = 0;
  for (int v = 0; v < image.height(); v += 3) {
    for (int u = 0; u < image.width(); u += 3) {
      Eigen::Vector3d d = PixelRay(camera, T, u, v);
      // Ray (t d_x, t d_y, 2 + t d_z) against (x - 6)^2 + y^2 = 0.25, |z - 2| <= 2.
      double a = d.x() * d.x() + d.y() * d.y(), b = -6 * d.x(), cc = 36 - 0.25;
      double disc = b * b - a * cc;
      double expected = std::numeric_limits<double>::infinity();
      if (disc >= 0) {
        double t = (-b - std::sqrt(disc)) / a;
        if (std::abs(t * d.z()) <= 2) expected = t;
      }
      if (std::isinf(expected)) {
        ASSERT_TRUE(std::isinf(image.at(u, v))) << u << "," << v;
      } else {
        ASSERT_NEAR(image.at(u, v), expected, kTol) << u << "," << v;
        ++hits;
      }
    }
  }
  EXPECT_GT(hits, 100);
  // The centre pixel is 0.5 px off the axis: nearly the front of the cylinder.
  EXPECT_NEAR(image.at(320, 240), 5.5, 1e-3);
}

void ExpectMatchesSphereTracing(const worlds::World& w, const Eigen::Isometry3d& T, int step) {
  DepthCamera camera(w);
  DepthImage image = camera.Render(T, 0);
  int hits = 0;
  for (int v = 0; v < image.height(); v += step) {
    for (int u = 0; u < image.width(); u += step) {
      Eigen::Vector3d d = PixelRay(camera, T, u, v);
      double expected = TraceDepth(w, T.translation(), d, 0.2, 10.0);
      if (std::isinf(expected)) {
        ASSERT_TRUE(std::isinf(image.at(u, v))) << u << "," << v << " got " << image.at(u, v);
      } else {
        ASSERT_NEAR(image.at(u, v), expected, kTol) << u << "," << v;
        ++hits;
      }
    }
  }
  EXPECT_GT(hits, 50);
}

TEST(DepthCameraTest, BoxSeenAtAnAngle) {
  worlds::World w;
  worlds::BoxObstacle b;
  b.center = Eigen::Vector3d(4, 1, 1.5);
  b.size = Eigen::Vector3d(2, 1, 3);
  b.yaw_rad = 0.7;
  w.obstacles.push_back(b);
  ExpectMatchesSphereTracing(w, PoseFromYaw({0, -0.5, 2}, 0.3), 5);
  // One face pixel by hand: the ray through the box's near face plane.
  DepthCamera camera(w);
  const Eigen::Isometry3d T = PoseFromYaw({0, -0.5, 2}, 0.3);
  DepthImage image = camera.Render(T, 0);
  Eigen::Vector3d n(std::cos(0.7), std::sin(0.7), 0);   // local +x face normal
  Eigen::Vector3d m(-std::sin(0.7), std::cos(0.7), 0);  // local +y face normal
  int checked = 0;
  for (int u = 0; u < 640; u += 10) {
    Eigen::Vector3d d = PixelRay(camera, T, u, 240);
    for (const auto& [normal, half] : {std::pair{-n, 1.0}, std::pair{-m, 0.5}}) {
      Eigen::Vector3d on_plane = b.center + half * normal;
      double t = (on_plane - T.translation()).dot(normal) / d.dot(normal);
      Eigen::Vector3d hit = T.translation() + t * d;
      if (d.dot(normal) < 0 && worlds::SignedDistance(w.obstacles[0], hit) > -1e-9 &&
          worlds::SignedDistance(w.obstacles[0], hit) < 1e-9) {
        EXPECT_NEAR(image.at(u, 240), t, kTol) << u;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 5);
}

// A tree and a sphere ahead of a camera at (0, 0, 2) looking along x.
worlds::World TreeAndSphere() {
  worlds::World w;
  worlds::TreeObstacle t;
  t.base = Eigen::Vector3d(5, 0.5, 0);
  t.height = 5;
  t.crown_radius = 1.4;
  t.trunk_radius = 0.25;
  w.obstacles.push_back(t);
  w.obstacles.push_back(worlds::SphereObstacle{Eigen::Vector3d(4, -2, 2.5), 0.6});
  return w;
}

// A box and a cylinder, both tilted, ahead of the same camera.
worlds::World TiltedBoxAndCylinder() {
  worlds::World w;
  worlds::BoxObstacle b;
  b.center = Eigen::Vector3d(4, 1, 1.8);
  b.size = Eigen::Vector3d(2, 0.6, 1.2);
  b.roll_rad = 0.4;
  b.pitch_rad = -0.6;
  b.yaw_rad = 0.9;
  w.obstacles.push_back(b);
  worlds::CylinderObstacle c;
  c.center = Eigen::Vector3d(5, -1.5, 2.2);
  c.radius = 0.35;
  c.height = 3;
  c.roll_rad = 1.1;
  c.pitch_rad = 0.3;
  w.obstacles.push_back(c);
  return w;
}

TEST(DepthCameraTest, TreesAndSpheresMatchSphereTracing) {
  const worlds::World w = TreeAndSphere();
  ExpectMatchesSphereTracing(w, PoseFromYaw({0, 0, 2}, 0), 4);
  // From above, looking down at the crown: the body pitched down.
  Eigen::Isometry3d pitched = PoseFromYaw({2, 0.5, 6}, 0);
  pitched.linear() = pitched.linear() * Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY());
  ExpectMatchesSphereTracing(w, pitched, 4);
}

TEST(DepthCameraTest, TiltedBoxesAndCylindersMatchSphereTracing) {
  const worlds::World w = TiltedBoxAndCylinder();
  ExpectMatchesSphereTracing(w, PoseFromYaw({0, 0, 2}, 0), 4);
  Eigen::Isometry3d pitched = PoseFromYaw({1, 0, 5}, 0);
  pitched.linear() = pitched.linear() * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY());
  ExpectMatchesSphereTracing(w, pitched, 4);
}

TEST(DepthCameraTest, QuarterTurnRollRendersAsTheUprightBoxWithSwappedEdges) {
  worlds::BoxObstacle rolled;
  rolled.center = Eigen::Vector3d(4, 0.5, 2);
  rolled.size = Eigen::Vector3d(1.5, 2.5, 0.8);
  rolled.roll_rad = kPi / 2;  // local y becomes world z, local z becomes world -y
  worlds::BoxObstacle upright = rolled;
  upright.roll_rad = 0;
  upright.size = Eigen::Vector3d(1.5, 0.8, 2.5);
  worlds::World a, b;
  a.obstacles.push_back(rolled);
  b.obstacles.push_back(upright);
  const Eigen::Isometry3d T = PoseFromYaw({0, 0, 2}, 0.1);
  const DepthImage ia = DepthCamera(a).Render(T, 0), ib = DepthCamera(b).Render(T, 0);
  int hits = 0;
  for (size_t i = 0; i < ia.depth_m.size(); ++i) {
    if (std::isinf(ib.depth_m[i])) {
      ASSERT_TRUE(std::isinf(ia.depth_m[i])) << i;
    } else {
      ASSERT_NEAR(ia.depth_m[i], ib.depth_m[i], 1e-5) << i;
      ++hits;
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(DepthCameraTest, MeshCubeRendersAsTheAnalyticBox) {
  const std::string dir = ::testing::TempDir() + "/depth_camera_test_mesh";
  testing::WriteUnitCubeObj(dir + "/cube.obj");
  const Eigen::Vector3d rpy(0.3, -0.2, 0.8), center(4, 0.5, 2), size(2, 1, 1.5);
  worlds::World mesh_world, box_world;
  mesh_world.obstacles.push_back(worlds::MakeMeshObstacle("cube.obj", dir, size, center, rpy));
  worlds::BoxObstacle b;
  b.center = center;
  b.size = size;
  b.roll_rad = rpy.x();
  b.pitch_rad = rpy.y();
  b.yaw_rad = rpy.z();
  box_world.obstacles.push_back(b);
  const Eigen::Isometry3d T = PoseFromYaw({0, 0, 2}, 0.1);
  const DepthImage mesh_image = DepthCamera(mesh_world).Render(T, 0);
  const DepthImage box_image = DepthCamera(box_world).Render(T, 0);
  int both = 0, silhouette = 0;
  for (size_t i = 0; i < box_image.depth_m.size(); ++i) {
    const bool a = std::isfinite(mesh_image.depth_m[i]), c = std::isfinite(box_image.depth_m[i]);
    if (a && c) {
      ASSERT_NEAR(mesh_image.depth_m[i], box_image.depth_m[i], 1e-5) << i;  // float vertices
      ++both;
    } else if (a != c) {
      ++silhouette;  // float triangles vs double slabs on the outline
    }
  }
  EXPECT_GT(both, 10000);
  EXPECT_LT(silhouette, both / 500);
}

TEST(DepthCameraTest, GeneratedScenesMatchSphereTracing) {
  for (const char* scene : {"forest", "bricks", "random-9"}) {
    SCOPED_TRACE(scene);
    ExpectMatchesSphereTracing(worlds::GenerateScene(scene, 4), PoseFromYaw({0, 0, 2}, 0), 11);
  }
}

TEST(DepthCameraTest, CustomMountLooksBackwards) {
  CameraConfig config;
  config.T_body_camera.linear() =
      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      DefaultCameraMount().linear();
  config.T_body_camera.translation() = Eigen::Vector3d(-0.1, 0, 0);
  DepthCamera camera(WallAt(-8), config);  // near face at x = -7.5... centre at -7.5
  // The wall box spans x in [-8, -7]; its face toward the camera is x = -7.
  DepthImage image = camera.Render(PoseFromYaw({0, 0, 2}, 0), 0);
  EXPECT_NEAR(image.at(100, 100), 7.0 - 0.1, kTol);
}

TEST(DepthCameraTest, ThreadCountDoesNotChangeTheImage) {
  worlds::World w = worlds::GenerateScene("poles", 3);
  CameraConfig one, three;
  three.num_threads = 3;
  DepthImage a = DepthCamera(w, one).Render(PoseFromYaw({0, 0, 2}, 0), 0);
  DepthImage b = DepthCamera(w, three).Render(PoseFromYaw({0, 0, 2}, 0), 0);
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_GT(HitFraction(a), 0.1);
}

TEST(DepthCameraTest, NoiseIsSeededPerCallAndScalesWithDepthSquared) {
  CameraConfig config;
  config.noise_stddev_per_m2 = 0.002;
  config.noise_seed = 9;
  config.num_threads = 2;
  DepthCamera camera(WallAt(4), config);
  auto T = PoseFromYaw({0, 0, 2}, 0);
  DepthImage a = camera.Render(T, 1.0), b = camera.Render(T, 1.0), c = camera.Render(T, 2.0);
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_NE(a.depth_m, c.depth_m);
  double sum = 0, sum2 = 0;
  for (float z : a.depth_m) {
    sum += z - 4.0;
    sum2 += (z - 4.0) * (z - 4.0);
  }
  const double n = a.depth_m.size();
  double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.001);
  EXPECT_NEAR(stddev, 0.002 * 16, 0.002 * 16 * 0.05);
}

// With a TraceRegion, worlds without meshes are traced without Embree; the image must be
// Embree's, bit for bit, for every primitive kind, tilted or not, from poses in and out of the
// clutter, for the map's band and for rays to full range, at the flight's two image sizes.
// The two worlds above in one, with an upright yawed box and an upright cylinder.
worlds::World EveryPrimitiveKind() {
  worlds::World w = TreeAndSphere();
  for (const auto& obstacle : TiltedBoxAndCylinder().obstacles) w.obstacles.push_back(obstacle);
  worlds::BoxObstacle box;
  box.center = Eigen::Vector3d(7, -2, 2.2);
  box.size = Eigen::Vector3d(2, 0.6, 1.2);
  box.yaw_rad = 0.5;
  w.obstacles.push_back(box);
  worlds::CylinderObstacle cylinder;
  cylinder.center = Eigen::Vector3d(3, 2.5, 2.0);
  cylinder.radius = 0.35;
  cylinder.height = 3;
  w.obstacles.push_back(cylinder);
  return w;
}

TEST(DepthCameraTest, WorldsWithoutMeshesRenderAsThroughEmbreeBitForBit) {
  std::vector<worlds::World> worlds = {
      EveryPrimitiveKind(), worlds::GenerateScene("poles", 2), worlds::GenerateScene("forest", 2),
      worlds::GenerateScene("bricks", 2), worlds::GenerateScene("random-9", 2)};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // The flight's map region: the default map's band, 6 m.
  const TraceRegion band = MapTraceRegion(mapping::OccupancyMap(mapping::MappingConfig{}));
  TraceRegion everything;  // rays to the camera's full range
  everything.box.min = Eigen::Vector3d(-100, -100, -100);
  everything.box.max = Eigen::Vector3d(100, 100, 100);
  int64_t compared = 0, hits = 0;
  for (const worlds::World& world : worlds) {
    for (const bool small : {false, true}) {
      CameraConfig config;
      if (small) {
        config.width_px = 320;
        config.height_px = 240;
      }
      const DepthCamera direct(world, config);
      config.embree_always = true;
      const DepthCamera embree(world, config);
      for (int k = 0; k < 12; ++k) {
        const Eigen::Vector3d p(30 * unit(rng) - 2, 10 * unit(rng) - 5, 0.5 + 3 * unit(rng));
        Eigen::Isometry3d T = PoseFromYaw(p, 2 * kPi * unit(rng));
        T.linear() = T.linear() * Eigen::AngleAxisd(unit(rng) - 0.5, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(0.6 * unit(rng) - 0.3, Eigen::Vector3d::UnitX());
        const TraceRegion* r = k % 2 == 1 ? &band : &everything;
        const DepthImage a = direct.Render(T, 0, r), b = embree.Render(T, 0, r);
        ASSERT_EQ(a.depth_m.size(), b.depth_m.size());
        for (size_t i = 0; i < a.depth_m.size(); ++i) {
          ASSERT_EQ(std::memcmp(&a.depth_m[i], &b.depth_m[i], sizeof(float)), 0)
              << world.name << " pose " << k << " pixel " << i << ": " << a.depth_m[i] << " vs "
              << b.depth_m[i];
          hits += std::isfinite(b.depth_m[i]) ? 1 : 0;
        }
        compared += static_cast<int64_t>(a.depth_m.size());
      }
    }
  }
  EXPECT_GT(hits, compared / 20);  // the poses do see the obstacles
}

TEST(DepthCameraTest, InvalidConfigIsInputError) {
  auto error_of = [](const std::function<void(CameraConfig&)>& edit) {
    CameraConfig config;
    edit(config);
    try {
      DepthCamera camera(worlds::World{}, config);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of([](CameraConfig& c) { c.width_px = 0; }), HasSubstr("width_px"));
  EXPECT_THAT(error_of([](CameraConfig& c) { c.horizontal_fov_deg = 180; }),
              HasSubstr("horizontal_fov_deg: expected a number in (0, 180)"));
  EXPECT_THAT(error_of([](CameraConfig& c) { c.max_range_m = 0.1; }), HasSubstr("max_range_m"));
  EXPECT_THAT(error_of([](CameraConfig& c) { c.num_threads = 0; }), HasSubstr("num_threads"));
  EXPECT_THAT(error_of([](CameraConfig& c) { c.noise_stddev_per_m2 = -1; }),
              HasSubstr("noise_stddev_per_m2"));
}

TEST(CameraConfigTest, ValidateHoldsTheCamerasRules) {
  using testing::ErrorOf;
  EXPECT_EQ(ErrorOf([] { CameraConfig().Validate(); }), "");
  CameraConfig c;
  c.width_px = 0;
  EXPECT_EQ(ErrorOf([&] { c.Validate(); }),
            "camera config: width_px: expected an integer > 0, got 0.000000");
  c = CameraConfig();
  c.vertical_fov_deg = 200;
  EXPECT_EQ(ErrorOf([&] { c.Validate(); }),
            "camera config: vertical_fov_deg: expected a number in (0, 180), got 200.000000");
}

TEST(CameraConfigTest, JsonRejectsSizesAndThreadsBelowOne) {
  using testing::ErrorOf;
  for (const char* key : {"width_px", "height_px", "num_threads"}) {
    CameraConfig c;
    EXPECT_EQ(ErrorOf([&] {
                ApplyJson(nlohmann::json{{key, 0}}, "camera.json", &c);
              }),
              std::string("camera.json: ") + key + ": expected an integer >= 1, got 0");
  }
  CameraConfig c;
  ApplyJson(nlohmann::json{{"width_px", 1}, {"height_px", 1}}, "camera.json", &c);
  EXPECT_EQ(c.width_px, 1);
  EXPECT_EQ(c.height_px, 1);
}

}  // namespace
}  // namespace warmstart::sensors
