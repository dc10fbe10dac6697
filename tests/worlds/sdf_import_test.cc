#include "worlds/sdf_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "tests/support/cube_mesh.h"
#include "tests/support/my_box_model.h"
#include "tests/support/error_of.h"
#include "worlds/world_json.h"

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
          <geometry><mesh><uri>meshes/statue.obj</uri><scale>1 1 4</scale></mesh></geometry>
        </collision>
      </link>
    </model>
  </world>
</sdf>
)";

// ctest runs every test in its own process, in parallel: one directory per test.
std::string TestDir() {
  const std::string dir = ::testing::TempDir() + "/sdf_import_test-" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TestDir() + "/" + name;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

std::string AllWarnings(const SdfImportResult& r) {
  std::string all;
  for (const auto& w : r.warnings) all += w + "\n";
  return all;
}

TEST(SdfImportTest, ConvertsBoxesCylindersSpheresMeshesAndReportsTheRest) {
  const std::string world_file = WriteFile("test.world", kWorld);
  testing::WriteUnitCubeObj(TestDir() + "/meshes/statue.obj");
  SdfImportResult r = ImportSdfWorld(world_file);
  EXPECT_EQ(r.world.name, "test_world");
  ASSERT_EQ(r.world.obstacles.size(), 6u);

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

  // fallen log: pitched 90 deg, so its axis lies along world x; 5 m long, radius 0.3.
  const auto& log = std::get<CylinderObstacle>(r.world.obstacles[4]);
  EXPECT_FALSE(log.upright());
  EXPECT_NEAR((log.rotation().col(2).cwiseAbs() - Eigen::Vector3d::UnitX()).norm(), 0, 1e-9);
  const AlignedBox log_box = BoundingBox(r.world.obstacles[4]);
  EXPECT_NEAR((log_box.min - Eigen::Vector3d(9.5, 2.7, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR((log_box.max - Eigen::Vector3d(14.5, 3.3, 0.6)).norm(), 0, 1e-9);

  // statue: the unit cube mesh, stretched to 4 m tall, relative to the world file.
  const auto& statue = std::get<MeshObstacle>(r.world.obstacles[5]);
  EXPECT_NEAR(BoundingBox(statue).max.z() - BoundingBox(statue).min.z(), 4.0, 1e-9);

  // The ground plane is skipped silently; nothing else is reported.
  const std::string all = AllWarnings(r);
  EXPECT_THAT(all, ::testing::Not(HasSubstr("fallen_log")));
  EXPECT_THAT(all, ::testing::Not(HasSubstr("statue")));
  EXPECT_THAT(all, ::testing::Not(HasSubstr("ground_plane")));
  EXPECT_TRUE(r.world.bounds.Contains(r.world.start));
  EXPECT_TRUE(r.world.bounds.Contains(Eigen::Vector3d(9, 0, 3)));
}

TEST(SdfImportTest, AMalformedSdfVersionIsAnInputErrorNotATermination) {
  // The sdf_import fuzz target's finding: libsdformat terminates on version "1.r".
  const std::string path = WriteFile("bad-version.world", R"(<?xml version="1.0"?>
<sdf version="1.r"><world name="w"></world></sdf>)");
  try {
    ImportSdfWorld(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad-version.world: <sdf version>: expected MAJOR.MINOR"));
  }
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

// ---- Saved worlds: the <state> block ----------------------------------------------------------

// A model as Gazebo's GUI writes it (SDF 1.6, `frame=''` on every pose): one link with one
// collision at the link origin.
std::string SavedModel(const std::string& name, const std::string& pose,
                       const std::string& geometry) {
  return "    <model name='" + name + "'>\n      <pose frame=''>" + pose +
         "</pose>\n      <link name='link'>\n        <collision name='collision'>\n"
         "          <geometry>" +
         geometry +
         "</geometry>\n          <max_contacts>10</max_contacts>\n"
         "        </collision>\n        <self_collide>0</self_collide>\n      </link>\n"
         "      <static>1</static>\n    </model>\n";
}

// A model's entry in <state>: its pose, scale and (when link_pose is not empty) its link's.
std::string SavedState(const std::string& name, const std::string& pose,
                       const std::string& scale = "1 1 1", const std::string& link_pose = "") {
  std::string text = "      <model name='" + name + "'>\n        <pose frame=''>" + pose +
                     "</pose>\n        <scale>" + scale + "</scale>\n";
  if (!link_pose.empty()) {
    text += "        <link name='link'>\n          <pose frame=''>" + link_pose +
            "</pose>\n          <velocity>0 0 0 0 -0 0</velocity>\n"
            "          <acceleration>0 0 0 0 -0 0</acceleration>\n"
            "          <wrench>0 0 0 0 -0 0</wrench>\n        </link>\n";
  }
  return text + "      </model>\n";
}

constexpr char kUnitBox[] = "<box><size>1 1 1</size></box>";

// The names Gazebo gives a box and its copies: box, box_clone, box_clone_0, box_clone_1, ...
std::string CloneName(int k) {
  if (k == 0) return "box";
  if (k == 1) return "box_clone";
  return "box_clone_" + std::to_string(k - 2);
}

// Nine copies of one box, every definition at x = 3 (where the first was inserted), which the
// saved state puts at x = 3, 6, ..., 27; the last clone's state has no link entry.
std::string ClonesWorld() {
  std::string text =
      "<?xml version='1.0'?>\n<sdf version='1.6'>\n  <world name='default'>\n"
      "    <light name='sun' type='directional'>\n"
      "      <pose frame=''>0 0 10 0 -0 0</pose>\n    </light>\n" +
      SavedModel("ground_plane", "0 0 0 0 -0 0",
                 "<plane><normal>0 0 1</normal><size>100 100</size></plane>");
  for (int k = 0; k < 9; ++k) text += SavedModel(CloneName(k), "3 0 0.5 0 -0 0", kUnitBox);
  text +=
      "    <state world_name='default'>\n      <sim_time>71 962000000</sim_time>\n"
      "      <real_time>72 243574581</real_time>\n"
      "      <wall_time>1765700000 123456789</wall_time>\n      <iterations>71962</iterations>\n";
  text += SavedState("ground_plane", "0 0 0 0 -0 0", "1 1 1", "0 0 0 0 -0 0");
  for (int k = 0; k < 9; ++k) {
    const std::string pose = std::to_string(3 * (k + 1)) + " 0 0.5 0 -0 0";
    text += SavedState(CloneName(k), pose, "1 1 1", k < 8 ? pose : "");
  }
  text +=
      "      <light name='sun'>\n        <pose frame=''>0 0 10 0 -0 0</pose>\n      </light>\n"
      "    </state>\n  </world>\n</sdf>\n";
  return text;
}

TEST(SdfImportTest, SavedStatePlacesClonesThatShareOneDefinitionPose) {
  const SdfImportResult r = ImportSdfWorld(WriteFile("clones.world", ClonesWorld()));
  EXPECT_EQ(AllWarnings(r), "");
  ASSERT_EQ(r.world.obstacles.size(), 9u);
  for (int k = 0; k < 9; ++k) {
    const auto& box = std::get<BoxObstacle>(r.world.obstacles[k]);
    EXPECT_NEAR((box.center - Eigen::Vector3d(3 * (k + 1), 0, 0.5)).norm(), 0, 1e-9)
        << CloneName(k);
    EXPECT_NEAR((box.size - Eigen::Vector3d(1, 1, 1)).norm(), 0, 1e-12);
  }
  EXPECT_GE(r.world.bounds.max.x(), 27.5);
}

// Moved, scaled, untouched, link-moved, nested and deleted models in one saved world.
constexpr char kSavedWorld[] = R"(<?xml version='1.0'?>
<sdf version='1.6'>
  <world name='default'>
    <model name='crate'>
      <pose frame=''>0 0 0 0 -0 0</pose>
      <link name='link'>
        <collision name='collision'>
          <pose frame=''>0 0 1 0 -0 0</pose>
          <geometry><box><size>1 2 4</size></box></geometry>
        </collision>
      </link>
    </model>
    <model name='drum'>
      <pose frame=''>0 5 0.5 0 -0 0</pose>
      <link name='link'>
        <collision name='collision'>
          <geometry><cylinder><radius>0.5</radius><length>1</length></cylinder></geometry>
        </collision>
      </link>
    </model>
    <model name='pillar'>
      <static>1</static>
      <pose frame=''>20 4 1 0 -0 0</pose>
      <link name='link'>
        <collision name='collision'>
          <geometry><box><size>0.5 0.5 2</size></box></geometry>
        </collision>
      </link>
    </model>
    <model name='pair'>
      <pose frame=''>0 0 0 0 -0 0</pose>
      <link name='a'>
        <collision name='c'><geometry><box><size>1 1 1</size></box></geometry></collision>
      </link>
      <link name='b'>
        <pose frame=''>1 0 0 0 -0 0</pose>
        <collision name='c'><geometry><box><size>1 1 1</size></box></geometry></collision>
      </link>
    </model>
    <model name='rack'>
      <static>1</static>
      <pose frame=''>0 0 0 0 -0 0</pose>
      <link name='link'>
        <collision name='c'>
          <pose frame=''>0 0 0.25 0 -0 0</pose>
          <geometry><box><size>3 1 0.5</size></box></geometry>
        </collision>
      </link>
      <model name='shelf'>
        <pose frame=''>1 0 0 0 -0 0</pose>
        <link name='link'>
          <collision name='c'>
            <pose frame=''>0 0 0.5 0 -0 0</pose>
            <geometry><box><size>0.5 0.5 1</size></box></geometry>
          </collision>
        </link>
      </model>
      <model name='peg'>
        <pose frame=''>-1 0 0 0 -0 0</pose>
        <link name='link'>
          <collision name='c'>
            <pose frame=''>0 0 0.5 0 -0 0</pose>
            <geometry><sphere><radius>0.2</radius></sphere></geometry>
          </collision>
        </link>
      </model>
    </model>
    <model name='gone'>
      <pose frame=''>7 7 0.5 0 -0 0</pose>
      <link name='link'>
        <collision name='c'><geometry><box><size>1 1 1</size></box></geometry></collision>
      </link>
    </model>
    <state world_name='default'>
      <sim_time>10 0</sim_time>
      <iterations>10000</iterations>
      <model name='crate'>
        <pose frame=''>12 -3 0 0 -0 0</pose>
        <scale>2 1 0.5</scale>
      </model>
      <model name='drum'>
        <pose frame=''>10 5 1.5 0 -0 0</pose>
        <scale>2 2 3</scale>
        <link name='link'>
          <pose frame=''>10 5 1.5 0 -0 0</pose>
          <velocity>0.1 0 0 0 -0 0</velocity>
        </link>
      </model>
      <model name='pair'>
        <pose frame=''>15 0 0.5 0 -0 0</pose>
        <scale>1 1 1</scale>
        <link name='a'><pose frame=''>15 0 0.5 0 -0 0</pose></link>
        <link name='b'><pose frame=''>15 2 0.5 0 0 0.5</pose></link>
      </model>
      <model name='rack'>
        <pose frame=''>0 -6 0 0 -0 0</pose>
        <scale>1 1 1</scale>
        <model name='shelf'>
          <pose frame=''>2 -6 0 0 -0 0</pose>
        </model>
      </model>
      <model name='ghost'>
        <pose frame=''>1 1 1 0 -0 0</pose>
      </model>
      <deletions><name>gone</name></deletions>
    </state>
  </world>
</sdf>
)";

TEST(SdfImportTest, SavedStateMovesScalesAndDeletesAsGazeboDoes) {
  const SdfImportResult r = ImportSdfWorld(WriteFile("saved.world", kSavedWorld));
  ASSERT_EQ(r.world.obstacles.size(), 8u) << AllWarnings(r);

  // crate: moved by the state; scale (2, 1, 0.5) multiplies the box and the collision's offset
  // from its link (1 m up -> 0.5 m).
  const auto& crate = std::get<BoxObstacle>(r.world.obstacles[0]);
  EXPECT_NEAR((crate.center - Eigen::Vector3d(12, -3, 0.5)).norm(), 0, 1e-9);
  EXPECT_NEAR((crate.size - Eigen::Vector3d(2, 2, 2)).norm(), 0, 1e-9);

  // drum: radius x max(sx, sy) = 2, length x sz = 3.
  const auto& drum = std::get<CylinderObstacle>(r.world.obstacles[1]);
  EXPECT_NEAR((drum.center - Eigen::Vector3d(10, 5, 1.5)).norm(), 0, 1e-9);
  EXPECT_NEAR(drum.radius, 1.0, 1e-12);
  EXPECT_NEAR(drum.height, 3.0, 1e-12);

  // pillar: not in the state, keeps its own pose.
  const auto& pillar = std::get<BoxObstacle>(r.world.obstacles[2]);
  EXPECT_NEAR((pillar.center - Eigen::Vector3d(20, 4, 1)).norm(), 0, 1e-9);

  // pair: link b's saved pose replaces model pose x definition (which would give x = 16).
  const auto& a = std::get<BoxObstacle>(r.world.obstacles[3]);
  const auto& b = std::get<BoxObstacle>(r.world.obstacles[4]);
  EXPECT_NEAR((a.center - Eigen::Vector3d(15, 0, 0.5)).norm(), 0, 1e-9);
  EXPECT_NEAR((b.center - Eigen::Vector3d(15, 2, 0.5)).norm(), 0, 1e-9);
  EXPECT_NEAR(b.yaw_rad, 0.5, 1e-9);

  // rack: moved to y = -6; its nested shelf placed by its own (world) state pose, its nested peg
  // (absent from the state) carried along with the rack.
  const auto& rack = std::get<BoxObstacle>(r.world.obstacles[5]);
  EXPECT_NEAR((rack.center - Eigen::Vector3d(0, -6, 0.25)).norm(), 0, 1e-9);
  const auto& shelf = std::get<BoxObstacle>(r.world.obstacles[6]);
  EXPECT_NEAR((shelf.center - Eigen::Vector3d(2, -6, 0.5)).norm(), 0, 1e-9);
  const auto& peg = std::get<SphereObstacle>(r.world.obstacles[7]);
  EXPECT_NEAR((peg.center - Eigen::Vector3d(-1, -6, 0.5)).norm(), 0, 1e-9);

  // gone: deleted; ghost: named by the state only.
  const std::string all = AllWarnings(r);
  EXPECT_THAT(all, HasSubstr("model gone: removed by the saved state's <deletions>"));
  EXPECT_THAT(all, HasSubstr("saved <state>: model ghost is not in the world: ignored"));
}

TEST(SdfImportTest, NonUniformScalesOfRoundShapesAreApproximatedWithAWarning) {
  std::string world = kSavedWorld;
  const std::string from = "<scale>2 2 3</scale>";
  world.replace(world.find(from), from.size(), "<scale>1 2 3</scale>");
  const SdfImportResult r = ImportSdfWorld(WriteFile("oval.world", world));
  const auto& drum = std::get<CylinderObstacle>(r.world.obstacles[1]);
  EXPECT_NEAR(drum.radius, 1.0, 1e-12);
  EXPECT_THAT(AllWarnings(r), HasSubstr("model drum::link::collision: cylinder scaled by (1 2 3)"));
}

TEST(SdfImportTest, BadScalesAndExtraStatesAreReported) {
  std::string world = kSavedWorld;
  const std::string from = "<scale>2 1 0.5</scale>";
  world.replace(world.find(from), from.size(), "<scale>2 0 0.5</scale>");
  EXPECT_THAT(
      testing::ErrorOf([&] { ImportSdfWorld(WriteFile("flat.world", world)); }),
      HasSubstr("flat.world: <state> model crate: <scale>: expected 3 numbers > 0, got 2 0 0.5"));

  world = kSavedWorld;
  const std::string end = "    </state>\n";
  world.insert(world.find(end) + end.size(),
               "    <state world_name='default'><iterations>1</iterations></state>\n");
  EXPECT_THAT(AllWarnings(ImportSdfWorld(WriteFile("two.world", world))),
              HasSubstr("saved <state>: 2 <state> blocks; only the first (world_name \"default\") "
                        "is applied"));
}

// ---- Frames and nested models -----------------------------------------------------------------

constexpr char kFramesWorld[] = R"(<?xml version="1.0"?>
<sdf version="1.8">
  <world name="frames">
    <frame name="row"><pose>10 0 0 0 0 1.5707963267948966</pose></frame>
    <model name="on_row">
      <static>true</static>
      <pose relative_to="row">2 0 1 0 0 0</pose>
      <frame name="corner"><pose>1 1 0 0 0 0</pose></frame>
      <link name="link">
        <pose relative_to="corner">0 0 0.5 0 0 0</pose>
        <collision name="c">
          <pose relative_to="__model__">3 0 0 0 0 0</pose>
          <geometry><box><size>1 2 1</size></box></geometry>
        </collision>
        <collision name="d">
          <geometry><cylinder><radius>0.3</radius><length>2</length></cylinder></geometry>
        </collision>
      </link>
    </model>
    <model name="beside">
      <static>true</static>
      <pose relative_to="on_row">0 -4 0 0 0 0</pose>
      <link name="link">
        <collision name="c"><geometry><box><size>1 1 1</size></box></geometry></collision>
      </link>
    </model>
    <model name="outer">
      <static>true</static>
      <pose>5 5 0 0 0 1.5707963267948966</pose>
      <model name="inner">
        <pose>1 0 0 0 0 0</pose>
        <link name="link">
          <collision name="c">
            <pose>0 0 1 0 0 0</pose>
            <geometry><box><size>1 1 2</size></box></geometry>
          </collision>
        </link>
      </model>
      <model name="inner2">
        <pose relative_to="inner">0 2 0 0 0 0</pose>
        <link name="link">
          <collision name="c">
            <pose>0 0 1 0 0 0</pose>
            <geometry><cylinder><radius>0.3</radius><length>2</length></cylinder></geometry>
          </collision>
        </link>
      </model>
    </model>
  </world>
</sdf>
)";

TEST(SdfImportTest, ResolvesRelativeToFramesSiblingModelsAndNestedModels) {
  const SdfImportResult r = ImportSdfWorld(WriteFile("frames.sdf", kFramesWorld));
  EXPECT_EQ(AllWarnings(r), "");
  ASSERT_EQ(r.world.obstacles.size(), 5u);
  // on_row: row frame at (10, 0, 0) yawed 90 deg; the model 2 m along the row's x -> (10, 2, 1).
  // Collision c: 3 m along the model's x -> (10, 5, 1), yawed 90 deg.
  const auto& c = std::get<BoxObstacle>(r.world.obstacles[0]);
  EXPECT_NEAR((c.center - Eigen::Vector3d(10, 5, 1)).norm(), 0, 1e-9);
  EXPECT_NEAR(c.yaw_rad, M_PI / 2, 1e-9);
  // Link at corner (1, 1) of the model, 0.5 up: (10, 2, 1) + Rz(90)(1, 1, 0.5) = (9, 3, 1.5).
  const auto& d = std::get<CylinderObstacle>(r.world.obstacles[1]);
  EXPECT_NEAR((d.center - Eigen::Vector3d(9, 3, 1.5)).norm(), 0, 1e-9);
  // beside: 4 m to the right of on_row: (10, 2, 1) + Rz(90)(0, -4, 0) = (14, 2, 1).
  const auto& beside = std::get<BoxObstacle>(r.world.obstacles[2]);
  EXPECT_NEAR((beside.center - Eigen::Vector3d(14, 2, 1)).norm(), 0, 1e-9);
  // outer at (5, 5) yawed 90 deg: inner 1 m along its x -> (5, 6); inner2 2 m along inner's y
  // -> (3, 6).
  const auto& inner = std::get<BoxObstacle>(r.world.obstacles[3]);
  EXPECT_NEAR((inner.center - Eigen::Vector3d(5, 6, 1)).norm(), 0, 1e-9);
  const auto& inner2 = std::get<CylinderObstacle>(r.world.obstacles[4]);
  EXPECT_NEAR((inner2.center - Eigen::Vector3d(3, 6, 1)).norm(), 0, 1e-9);
}

// ---- Includes ------------------------------------------------------------------------------

// A model directory as Gazebo keeps them: DIR/my_box/{model.config, model.sdf}.
std::string WriteModelDirectory() { return testing::WriteMyBoxModel(TestDir() + "/models"); }

constexpr char kIncludeWorld[] = R"(<?xml version="1.0"?>
<sdf version="1.6">
  <world name="inc">
    <include>
      <uri>model://my_box</uri>
      <name>box_a</name>
      <pose>4 1 0 0 0 0</pose>
    </include>
    <include>
      <uri>model://my_box</uri>
      <name>box_b</name>
      <pose>8 -1 0 0 0 0</pose>
    </include>
    <state world_name="inc">
      <model name="box_b"><pose>9 -2 0 0 0 0</pose></model>
    </state>
  </world>
</sdf>
)";

void ExpectIncludedBoxes(const SdfImportResult& r) {
  ASSERT_EQ(r.world.obstacles.size(), 2u) << AllWarnings(r);
  const auto& a = std::get<BoxObstacle>(r.world.obstacles[0]);
  const auto& b = std::get<BoxObstacle>(r.world.obstacles[1]);
  EXPECT_NEAR((a.center - Eigen::Vector3d(4, 1, 1)).norm(), 0, 1e-9);
  EXPECT_NEAR((b.center - Eigen::Vector3d(9, -2, 1)).norm(), 0, 1e-9);  // placed by the state
  EXPECT_NEAR((b.size - Eigen::Vector3d(1, 1, 2)).norm(), 0, 1e-12);
}

// Runs f with GAZEBO_MODEL_PATH and SDF_PATH set to the given values ("" unsets), then restores.
template <typename F>
void WithModelEnvironment(const std::string& gazebo_model_path, const std::string& sdf_path,
                          F&& f) {
  const std::pair<const char*, std::string> values[] = {{"GAZEBO_MODEL_PATH", gazebo_model_path},
                                                        {"SDF_PATH", sdf_path}};
  std::vector<std::pair<std::string, std::optional<std::string>>> saved;
  for (const auto& [name, value] : values) {
    const char* old = std::getenv(name);
    saved.emplace_back(name, old ? std::optional<std::string>(old) : std::nullopt);
    if (value.empty()) {
      unsetenv(name);
    } else {
      setenv(name, value.c_str(), 1);
    }
  }
  f();
  for (const auto& [name, old] : saved) {
    if (old) {
      setenv(name.c_str(), old->c_str(), 1);
    } else {
      unsetenv(name.c_str());
    }
  }
}

TEST(SdfImportTest, IncludesAreFoundThroughTheModelPathOption) {
  const std::string models = WriteModelDirectory();
  const std::string world = WriteFile("inc.world", kIncludeWorld);
  WithModelEnvironment("", "", [&] {
    SdfImportOptions options;
    options.model_paths = {TestDir() + "/elsewhere", models};
    ExpectIncludedBoxes(ImportSdfWorld(world, options));
  });
}

TEST(SdfImportTest, IncludesAreFoundThroughGazeboModelPath) {
  const std::string models = WriteModelDirectory();
  const std::string world = WriteFile("inc.world", kIncludeWorld);
  WithModelEnvironment("/nonexistent/a:" + models, "", [&] {
    ExpectIncludedBoxes(ImportSdfWorld(world));
    const auto search = ModelSearchPath({});
    ASSERT_EQ(search.size(), 2u);
    EXPECT_EQ(search[1].directory, models);
    EXPECT_EQ(search[1].origin, "GAZEBO_MODEL_PATH");
  });
}

TEST(SdfImportTest, AMissingIncludeIsAnErrorNamingTheUriAndEverySearchedPath) {
  const std::string world = WriteFile("inc.world", kIncludeWorld);
  WithModelEnvironment("/nonexistent/gazebo-models", "/nonexistent/sdf-models", [&] {
    SdfImportOptions options;
    options.model_paths = {"/nonexistent/given"};
    const std::string error = testing::ErrorOf([&] { ImportSdfWorld(world, options); });
    EXPECT_THAT(error, HasSubstr("inc.world: <include> model://my_box: model not found; searched "
                                 "/nonexistent/given [model path] (not a directory), "
                                 "/nonexistent/gazebo-models [GAZEBO_MODEL_PATH] (not a "
                                 "directory), /nonexistent/sdf-models [SDF_PATH]"));
    EXPECT_THAT(error, HasSubstr("expected a directory my_box/ holding model.config"));
  });
  WithModelEnvironment("", "", [&] {
    EXPECT_THAT(testing::ErrorOf([&] { ImportSdfWorld(world); }),
                HasSubstr("model://my_box: model not found; searched no model directory"));
  });
}

TEST(SdfImportTest, ImportedWorldsSurviveAJsonRoundTrip) {
  const SdfImportResult r = ImportSdfWorld(WriteFile("saved.world", kSavedWorld));
  const std::string path = TestDir() + "/saved.world.json";
  SaveWorld(r.world, path);
  const World back = LoadWorld(path);
  EXPECT_EQ(WorldToJson(back).dump(), WorldToJson(r.world).dump());
  ASSERT_EQ(back.obstacles.size(), r.world.obstacles.size());
}

TEST(SdfImportTest, TiltedPrimitivesAndMeshesSurviveAJsonRoundTrip) {
  const std::string world_file = WriteFile("test.world", kWorld);
  testing::WriteUnitCubeObj(TestDir() + "/meshes/statue.obj");
  const SdfImportResult r = ImportSdfWorld(world_file);
  const std::string path = TestDir() + "/elsewhere/test.world.json";
  std::filesystem::create_directories(TestDir() + "/elsewhere");
  SaveWorld(r.world, path);
  const World back = LoadWorld(path);
  // The saved file names the mesh relative to its own folder, and it is the same file.
  nlohmann::json back_json = WorldToJson(back), imported_json = WorldToJson(r.world);
  EXPECT_EQ(back_json["obstacles"][5]["file"], "../meshes/statue.obj");
  back_json["obstacles"][5].erase("file");
  imported_json["obstacles"][5].erase("file");
  EXPECT_EQ(back_json.dump(), imported_json.dump());
  EXPECT_EQ(std::get<MeshObstacle>(back.obstacles[5]).resolved_path,
            std::get<MeshObstacle>(r.world.obstacles[5]).resolved_path);
  ASSERT_EQ(back.obstacles.size(), r.world.obstacles.size());
  for (size_t i = 0; i < back.obstacles.size(); ++i) {
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(12, 3, 0.5), Eigen::Vector3d(1, 1, 2),
                                     Eigen::Vector3d(9, 0, 3)}) {
      EXPECT_DOUBLE_EQ(SignedDistance(back.obstacles[i], p), SignedDistance(r.world.obstacles[i], p))
          << TypeName(back.obstacles[i]);
    }
  }
}

}  // namespace
}  // namespace warmstart::worlds
