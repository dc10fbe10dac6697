#include "worlds/sdf_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "common/error.h"

namespace warmstart::worlds {
namespace {

using ::testing::HasSubstr;

constexpr char kWorld[] = R"(<?xml version="1.0"?>
<sdf version="1.7">
  <world name="test_world">
    <model name="ground_plane">
      <static>true</static>
      <link name="link">
        <collision name="collision">
          <geometry><plane><normal>0 0 1</normal><size>100 100</size></plane></geometry>
        </collision>
      </link>
    </model>
    <model name="wall">
      <static>true</static>
      <pose>10 0 0 0 0 1.5707963267948966</pose>
      <link name="link">
        <pose>0 1 0 0 0 0</pose>
        <collision name="c">
          <pose>0 0 1.5 0 0 0</pose>
          <geometry><box><size>4 0.5 3</size></box></geometry>
        </collision>
      </link>
    </model>
    <model name="lying_box">
      <static>true</static>
      <pose>5 5 0.5 1.5707963267948966 0 0</pose>
      <link name="link">
        <collision name="c">
          <geometry><box><size>2 1 3</size></box></geometry>
        </collision>
      </link>
    </model>
    <model name="pole">
      <static>true</static>
      <pose>6 -2 2 0 0 0.3</pose>
      <link name="link">
        <collision name="c">
          <geometry><cylinder><radius>0.4</radius><length>4</length></cylinder></geometry>
        </collision>
        <collision name="ball">
          <pose>0 0 2.5 0 0 0</pose>
          <geometry><sphere><radius>0.5</radius></sphere></geometry>
        </collision>
      </link>
    </model>
    <model name="fallen_log">
      <static>true</static>
      <pose>12 3 0.3 0 1.5707963267948966 0</pose>
      <link name="link">
        <collision name="c">
          <geometry><cylinder><radius>0.3</radius><length>5</length></cylinder></geometry>
        </collision>
      </link>
    </model>
    <model name="statue">
      <static>true</static>
      <link name="link">
        <collision name="c">
          <geometry><mesh><uri>file:///nonexistent/statue.dae</uri></mesh></geometry>
        </collision>
      </link>
    </model>
  </world>
</sdf>
)";

std::string WriteFile(const std::string& name, const std::string& text) {
  std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SdfImportTest, ConvertsBoxesCylindersSpheresAndReportsTheRest) {
  SdfImportResult r = ImportSdfWorld(WriteFile("test.world", kWorld));
  EXPECT_EQ(r.world.name, "test_world");
  ASSERT_EQ(r.world.obstacles.size(), 4u);

  // wall: model yaw 90 deg at (10,0,0); link offset (0,1,0) in the model frame -> (9,0,0);
  // collision offset 1.5 up.
  const auto& wall = std::get<BoxObstacle>(r.world.obstacles[0]);
  EXPECT_NEAR((wall.center - Eigen::Vector3d(9, 0, 1.5)).norm(), 0, 1e-9);
  EXPECT_NEAR((wall.size - Eigen::Vector3d(4, 0.5, 3)).norm(), 0, 1e-9);
  EXPECT_NEAR(wall.yaw_rad, M_PI / 2, 1e-9);

  // lying box: rolled 90 deg about x, so its local y axis is vertical: height 1, and its
  // horizontal axes are local z (3 m along world -y) and local x (2 m along world x).
  const auto& lying = std::get<BoxObstacle>(r.world.obstacles[1]);
  EXPECT_NEAR(lying.size.z(), 1.0, 1e-9);
  EXPECT_NEAR(lying.size.x() * lying.size.y(), 6.0, 1e-9);
  AlignedBox box = BoundingBox(lying);
  EXPECT_NEAR(box.max.x() - box.min.x(), 2.0, 1e-9);
  EXPECT_NEAR(box.max.y() - box.min.y(), 3.0, 1e-9);

  const auto& pole = std::get<CylinderObstacle>(r.world.obstacles[2]);
  EXPECT_NEAR((pole.center - Eigen::Vector3d(6, -2, 2)).norm(), 0, 1e-9);
  EXPECT_DOUBLE_EQ(pole.radius, 0.4);
  EXPECT_DOUBLE_EQ(pole.height, 4.0);
  const auto& ball = std::get<SphereObstacle>(r.world.obstacles[3]);
  EXPECT_NEAR((ball.center - Eigen::Vector3d(6, -2, 4.5)).norm(), 0, 1e-9);

  // The ground plane is skipped silently; the tilted cylinder and the mesh are reported.
  std::string all;
  for (const auto& w : r.warnings) all += w + "\n";
  EXPECT_THAT(all, HasSubstr("model fallen_log::link::c: non-vertical cylinder skipped"));
  EXPECT_THAT(all, HasSubstr("model statue::link::c: mesh geometry skipped"));
  EXPECT_THAT(all, ::testing::Not(HasSubstr("ground_plane")));
  EXPECT_TRUE(r.world.bounds.Contains(r.world.start));
  EXPECT_TRUE(r.world.bounds.Contains(Eigen::Vector3d(9, 0, 3)));
}

TEST(SdfImportTest, UnreadableFilesAreInputErrors) {
  auto error_of = [](const std::string& path) {
    try {
      ImportSdfWorld(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of("/nonexistent/x.world"),
              HasSubstr("/nonexistent/x.world: no SDFormat world"));
  std::string model_only = WriteFile("model.sdf", R"(<?xml version="1.0"?>
<sdf version="1.7"><model name="m"><link name="l"/></model></sdf>)");
  EXPECT_THAT(error_of(model_only), HasSubstr("model.sdf: no SDFormat world"));
}

}  // namespace
}  // namespace warmstart::worlds
