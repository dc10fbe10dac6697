// Mesh obstacles through the stack: world JSON, the exact distances, collision, the known map,
// top views and the SDF import, each against the analytic box the mesh cube equals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/error.h"
#include "common/json_reader.h"
#include "tests/support/cube_mesh.h"
#include "worlds/collision_world.h"
#include "worlds/known_map.h"
#include "worlds/scene_generator.h"
#include "worlds/sdf_import.h"
#include "worlds/top_view_svg.h"
#include "worlds/triangle_mesh.h"
#include "worlds/world_file.h"
#include "worlds/world_json.h"

namespace warmstart::worlds {
namespace {

using ::testing::HasSubstr;

std::string TestDir() {
  const std::string dir = ::testing::TempDir() + "/mesh_obstacle_test-" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir;
}

// The cube mesh scaled to (2, 1, 3), rolled, pitched and yawed, at (6, 1, 2), and the same box.
constexpr double kRoll = 0.3, kPitch = -0.2, kYaw = 0.8;
const Eigen::Vector3d kScale(2, 1, 3), kPosition(6, 1, 2);

MeshObstacle PosedCube(const std::string& dir) {
  testing::WriteUnitCubeObj(dir + "/meshes/cube.obj");
  return MakeMeshObstacle("meshes/cube.obj", dir, kScale, kPosition,
                          Eigen::Vector3d(kRoll, kPitch, kYaw));
}

BoxObstacle SameBox() {
  BoxObstacle b;
  b.center = kPosition;
  b.size = kScale;
  b.roll_rad = kRoll;
  b.pitch_rad = kPitch;
  b.yaw_rad = kYaw;
  return b;
}

World WorldWith(const Obstacle& obstacle) {
  World w;
  w.start = Eigen::Vector3d(0, 0, 2);
  w.goal = Eigen::Vector3d(12, 0, 2);
  w.bounds = AlignedBox{Eigen::Vector3d(0, -4, 0), Eigen::Vector3d(12, 5, 5)};
  w.obstacles = {obstacle};
  return w;
}

TEST(MeshObstacleTest, CubeMeshMatchesTheAnalyticBox) {
  const MeshObstacle mesh = PosedCube(TestDir());
  const BoxObstacle box = SameBox();
  EXPECT_EQ(TypeName(mesh), "mesh");
  EXPECT_NEAR((BoundingBox(mesh).min - BoundingBox(box).min).norm(), 0, 1e-9);
  EXPECT_NEAR((BoundingBox(mesh).max - BoundingBox(box).max).norm(), 0, 1e-9);
  const CollisionWorld mesh_world(WorldWith(mesh)), box_world(WorldWith(box));
  std::mt19937_64 rng(1);
  int inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p(UniformReal(rng, 3, 9), UniformReal(rng, -2, 4), UniformReal(rng, -1, 5));
    const double truth = SignedDistance(box, p);
    ASSERT_NEAR(SignedDistance(mesh, p), truth, 1e-9) << p.transpose();
    ASSERT_EQ(ContainsPoint(mesh, p), truth <= 0) << p.transpose();
    ASSERT_NEAR(mesh_world.Clearance(p), truth, 1e-9);
    if (std::abs(truth - 0.25) > 1e-6) {
      ASSERT_EQ(mesh_world.SphereCollides(p, 0.25), truth < 0.25) << p.transpose();
    }
    if (truth > 0.01) {
      ASSERT_NEAR(mesh_world.FclDistance(p), truth, 1e-6) << p.transpose();
    }
    const double section = SignedDistanceAtAltitude(box, p.head<2>(), p.z());
    if (std::isinf(section)) {
      ASSERT_TRUE(std::isinf(SignedDistanceAtAltitude(mesh, p.head<2>(), p.z())));
    } else {
      ASSERT_NEAR(SignedDistanceAtAltitude(mesh, p.head<2>(), p.z()), section, 1e-9);
    }
    inside += truth < 0;
  }
  EXPECT_GT(inside, 40);
  // Deep inside (no surface within the probe): still a collision.
  EXPECT_TRUE(mesh_world.SphereCollides(kPosition, 0.05));
}

TEST(MeshObstacleTest, KnownMapsOfMeshAndBoxAgree) {
  const MeshObstacle mesh = PosedCube(TestDir());
  for (int dimension : {2, 3}) {
    KnownMapConfig config;
    config.dimension = dimension;
    config.resolution_m = 0.2;
    const auto from_mesh = MakeKnownMap(WorldWith(mesh), config);
    const auto from_box = MakeKnownMap(WorldWith(SameBox()), config);
    std::mt19937_64 rng(2);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p(UniformReal(rng, 1, 11), UniformReal(rng, -3, 4), UniformReal(rng, 0.5, 4));
      ASSERT_NEAR(from_mesh->Distance(p, nullptr), from_box->Distance(p, nullptr), 1e-9)
          << dimension << "D at " << p.transpose();
    }
  }
}

TEST(MeshObstacleTest, WorldJsonRoundTripWithAFileRelativeToTheWorld) {
  const std::string dir = TestDir();
  World w = WorldWith(PosedCube(dir));
  const std::string path = dir + "/world.json";
  SaveWorld(w, path);
  const nlohmann::json j = ReadJsonFile(path);
  EXPECT_EQ(j["obstacles"][0]["type"], "mesh");
  EXPECT_EQ(j["obstacles"][0]["file"], "meshes/cube.obj");
  const World back = LoadWorld(path);  // from any working directory: relative to the world file
  EXPECT_EQ(WorldToJson(back).dump(), WorldToJson(w).dump());
  const auto& m = std::get<MeshObstacle>(back.obstacles[0]);
  EXPECT_EQ(m.resolved_path,
            std::filesystem::path(dir + "/meshes/cube.obj").lexically_normal().string());
  EXPECT_NEAR(SignedDistance(m, kPosition + Eigen::Vector3d(0, 0, 5)),
              SignedDistance(SameBox(), kPosition + Eigen::Vector3d(0, 0, 5)), 1e-9);
}

TEST(MeshObstacleTest, BadMeshEntriesNameTheWorldFileTheKeyAndTheMesh) {
  const std::string dir = TestDir();
  nlohmann::json j = WorldToJson(WorldWith(PosedCube(dir)));
  auto error_of = [&](const nlohmann::json& world) {
    const std::string path = dir + "/bad.json";
    WriteJsonFile(path, world);
    try {
      LoadWorld(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json missing = j;
  missing["obstacles"][0]["file"] = "meshes/nope.stl";
  EXPECT_THAT(error_of(missing), HasSubstr(dir + "/bad.json: obstacles[0].file: "));
  EXPECT_THAT(error_of(missing), HasSubstr("nope.stl"));
  nlohmann::json garbage = j;
  std::ofstream(dir + "/meshes/garbage.stl") << "this is not a mesh";
  garbage["obstacles"][0]["file"] = "meshes/garbage.stl";
  EXPECT_THAT(error_of(garbage), HasSubstr("obstacles[0].file"));
  nlohmann::json bad_scale = j;
  bad_scale["obstacles"][0]["scale"] = {1, 0, 1};
  EXPECT_THAT(error_of(bad_scale), HasSubstr("obstacles[0].scale"));
  nlohmann::json unknown = j;
  unknown["obstacles"][0]["colour"] = "green";
  EXPECT_THAT(error_of(unknown), HasSubstr("colour"));
  nlohmann::json no_position = j;
  no_position["obstacles"][0].erase("position");
  EXPECT_THAT(error_of(no_position), HasSubstr("obstacles[0].position"));
}

TEST(MeshObstacleTest, AnOpenMeshLoadsWithAWarningThatSaysHowInsideIsDecided) {
  const std::string dir = TestDir();
  testing::WriteUnitCubeObj(dir + "/open.obj", /*drop_top=*/true);
  World w = WorldWith(MakeMeshObstacle("open.obj", dir, Eigen::Vector3d::Ones(), kPosition,
                                       Eigen::Vector3d::Zero()));
  SaveWorld(w, dir + "/world.json");
  std::vector<std::string> warnings;
  LoadWorldFile(dir + "/world.json", {}, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("obstacles[0]: mesh"));
  EXPECT_THAT(warnings[0], HasSubstr("not closed"));
  EXPECT_THAT(warnings[0], HasSubstr("4 boundary edges"));
  EXPECT_THAT(warnings[0], HasSubstr("parity"));
  warnings.clear();
  SaveWorld(WorldWith(PosedCube(dir)), dir + "/closed.json");
  LoadWorldFile(dir + "/closed.json", {}, &warnings);
  EXPECT_TRUE(warnings.empty());
}

TEST(MeshObstacleTest, TopViewDrawsTheMeshOutline) {
  const std::string svg = TopViewSvg(WorldWith(PosedCube(TestDir())));
  EXPECT_THAT(svg, HasSubstr("<polygon class=\"mesh\""));
}

std::string WriteSdfWorld(const std::string& dir, const std::string& mesh_element) {
  std::ofstream(dir + "/meshes.world") << R"(<?xml version="1.0"?>
<sdf version="1.6">
  <world name="meshes">
    <model name="crate">
      <static>true</static>
      <pose>6 1 2 0.3 -0.2 0.8</pose>
      <link name="link">
        <collision name="c">
          <geometry>)" + mesh_element + R"(</geometry>
        </collision>
      </link>
    </model>
  </world>
</sdf>
)";
  return dir + "/meshes.world";
}

TEST(SdfMeshImportTest, MeshUrisResolveAndScale) {
  const std::string dir = TestDir();
  testing::WriteUnitCubeObj(dir + "/models/crate/meshes/cube.obj");
  testing::WriteUnitCubeObj(dir + "/local/cube.obj");
  const std::string scale = "<scale>2 1 3</scale>";
  for (const std::string& uri : {std::string("model://crate/meshes/cube.obj"),
                                 std::string("local/cube.obj"),
                                 "file://" + dir + "/local/cube.obj"}) {
    SCOPED_TRACE(uri);
    SdfImportOptions options;
    options.model_paths = {dir + "/models"};
    const SdfImportResult r =
        ImportSdfWorld(WriteSdfWorld(dir, "<mesh><uri>" + uri + "</uri>" + scale + "</mesh>"), options);
    ASSERT_EQ(r.world.obstacles.size(), 1u);
    const auto& m = std::get<MeshObstacle>(r.world.obstacles[0]);
    EXPECT_TRUE(std::filesystem::path(m.file).is_absolute());  // loadable from world JSON
    std::mt19937_64 rng(3);
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d p(UniformReal(rng, 3, 9), UniformReal(rng, -2, 4), UniformReal(rng, -1, 5));
      ASSERT_NEAR(SignedDistance(m, p), SignedDistance(SameBox(), p), 1e-9) << p.transpose();
    }
    EXPECT_THAT(r.warnings, ::testing::IsEmpty());
  }
}

TEST(SdfMeshImportTest, AMissingMeshIsAnErrorNamingTheUriAndThePathsTried) {
  const std::string dir = TestDir();
  SdfImportOptions options;
  options.model_paths = {dir + "/models"};
  try {
    ImportSdfWorld(WriteSdfWorld(dir, "<mesh><uri>model://crate/meshes/gone.dae</uri></mesh>"),
                   options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("meshes.world: mesh <uri> model://crate/meshes/gone.dae"));
    EXPECT_THAT(e.what(), HasSubstr(std::filesystem::path(dir + "/models/crate/meshes/gone.dae")
                                        .lexically_normal()
                                        .string()));
  }
  try {
    ImportSdfWorld(WriteSdfWorld(dir, "<mesh><uri>https://example.com/x.dae</uri></mesh>"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nothing is downloaded"));
  }
}

TEST(SdfMeshImportTest, AMissingRelativeMeshNamesTheAbsolutePathTried) {
  const std::filesystem::path dir = std::filesystem::path(TestDir()).lexically_normal();
  WriteSdfWorld(dir.string(), "<mesh><uri>meshes/statue.obj</uri></mesh>");
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir.parent_path());
  try {
    ImportSdfWorld((dir.filename() / "meshes.world").string());  // a relative world path
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("looked for " + (dir / "meshes/statue.obj").string()));
  }
  std::filesystem::current_path(before);
}

}  // namespace
}  // namespace warmstart::worlds
