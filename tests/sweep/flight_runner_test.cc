// World files in sweeps: warmstart.world/1 JSON and Gazebo .world files (with includes found
// through the scene's model_path) load through GenerateOrLoadWorld and CheckSceneWorlds. The up-front
// checks of the planner entries name the sweep file and the entry's key path.
// A generated scene's overrides reach its generator.
#include "benchmarks/sweep/flight_runner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "apps/builtin_initializers.h"
#include "benchmarks/sweep/solves_runner.h"
#include "common/error.h"
#include "worlds/world_json.h"
#include "tests/support/cube_mesh.h"
#include "tests/support/error_of.h"
#include "tests/support/my_box_model.h"

namespace warmstart::sweep {
namespace {

using ::testing::HasSubstr;

std::string TestDir() {
  const std::string dir = ::testing::TempDir() + "/flight_runner_test-" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + "-" +
                          std::to_string(getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

void Write(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
}

// DIR/models/my_box, and DIR/gz/saved.world: two copies of my_box, the second placed by the
// saved state, and a mesh the importer skips with a warning.
void WriteGazeboScene(const std::string& dir) {
  testing::WriteMyBoxModel(dir + "/models");
  testing::WriteUnitCubeObj(dir + "/gz/meshes/statue.obj", /*drop_top=*/true);  // open: a warning
  Write(dir + "/gz/saved.world", R"(<?xml version="1.0"?>
<sdf version="1.6">
  <world name="saved">
    <include><uri>model://my_box</uri><name>box_a</name><pose>4 1 0 0 0 0</pose></include>
    <include><uri>model://my_box</uri><name>box_b</name><pose>4 1 0 0 0 0</pose></include>
    <model name="statue">
      <static>true</static>
      <link name="link">
        <collision name="c"><geometry><mesh><uri>meshes/statue.obj</uri></mesh></geometry></collision>
      </link>
    </model>
    <state world_name="saved">
      <model name="box_b"><pose>9 -2 0 0 0 0</pose></model>
    </state>
  </world>
</sdf>
)");
}

TEST(SweepWorldFileTest, ASweepOverASavedGazeboWorldLoadsAndExpands) {
  const std::string dir = TestDir();
  WriteGazeboScene(dir);
  Write(dir + "/sweep.json", R"({
    "schema": "warmstart.sweep/1", "name": "gz",
    "scenes": [{"world_file": "gz/saved.world", "model_path": ["models"]}],
    "world_seeds": [1, 2], "planners": ["uniform", "astar"]})");
  const SweepConfig config = LoadSweepConfig(dir + "/sweep.json");
  const std::vector<RunSpec> runs = ExpandRuns(config);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].scene.label, "saved");

  std::vector<std::string> warnings;
  const worlds::World world = GenerateOrLoadWorld(runs[3], config.source, &warnings);
  ASSERT_EQ(world.obstacles.size(), 3u);
  EXPECT_EQ(worlds::TypeName(world.obstacles[2]), "mesh");
  EXPECT_NEAR(
      (std::get<worlds::BoxObstacle>(world.obstacles[0]).center - Eigen::Vector3d(4, 1, 1)).norm(),
      0, 1e-9);
  EXPECT_NEAR(
      (std::get<worlds::BoxObstacle>(world.obstacles[1]).center - Eigen::Vector3d(9, -2, 1)).norm(),
      0, 1e-9);
  ASSERT_EQ(warnings.size(), 1u);

  // The check before the runs prints each world's warnings once, naming the file.
  ::testing::internal::CaptureStderr();
  const std::shared_ptr<const SceneWorlds> loaded = CheckSceneWorlds(config);
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(printed,
              HasSubstr("warning: " + runs[0].scene.world_file + ": model statue::link::c: mesh "));
  EXPECT_THAT(printed, HasSubstr("statue.obj is not closed"));
  EXPECT_EQ(printed.find("warning:"), printed.rfind("warning:"));
  // The runs take the loaded world.
  ASSERT_EQ(loaded->count("saved"), 1u);
  EXPECT_EQ(LoadedOrGeneratedWorld(runs[1], config.source, *loaded).obstacles.size(), 3u);
}

TEST(SweepWorldFileTest, AModelPathThatLacksTheModelFailsBeforeAnyRun) {
  const std::string dir = TestDir();
  WriteGazeboScene(dir);
  Write(dir + "/sweep.json", R"({
    "schema": "warmstart.sweep/1", "name": "gz",
    "scenes": [{"world_file": "gz/saved.world", "model_path": ["gz"]}],
    "planners": ["uniform"]})");
  const SweepConfig config = LoadSweepConfig(dir + "/sweep.json");
  EXPECT_THAT(testing::ErrorOf([&] { CheckSceneWorlds(config); }),
              HasSubstr("saved.world: <include> model://my_box: model not found; searched " +
                        config.scenes[0].model_path[0] + " [model path]"));
}

// The error of checking a sweep over "poles" with `planners` (and the keys of `extra`), or "".
std::string PlannerCheckError(const nlohmann::json& planners,
                              const nlohmann::json& extra = nlohmann::json::object()) {
  nlohmann::json j = {{"schema", "warmstart.sweep/1"},
                      {"name", "t"},
                      {"scenes", {"poles"}},
                      {"planners", planners}};
  j.update(extra);
  const SweepConfig config = SweepConfigFromJson(j, "s.json");
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  return testing::ErrorOf([&] {
    if (config.experiment == "solves") {
      MakeSolvesRunFunction(config, registry);
    } else {
      MakeFlightRunFunction(config, registry);
    }
  });
}

TEST(SweepPlannerCheckTest, BadParamsNameTheSweepFileAndTheKeyPath) {
  const nlohmann::json bad_astar = {{"initializer", "astar"}, {"params", {{"resolution", 1}}}};
  EXPECT_THAT(PlannerCheckError({"uniform", bad_astar}),
              HasSubstr("s.json: planners[1].params.resolution: unknown key, did you mean "
                        "\"resolution_m\"? (known keys: clearance_m, margin_m, max_expansions, "
                        "resolution_m, shortcut)"));
  const nlohmann::json solves = {{"experiment", "solves"},
                                 {"solves", {{"source_planner", bad_astar}}}};
  EXPECT_THAT(PlannerCheckError({"uniform"}, solves),
              HasSubstr("s.json: solves.source_planner.params.resolution: unknown key"));
  const nlohmann::json bad_value = {{"initializer", "astar"}, {"params", {{"margin_m", "x"}}}};
  EXPECT_THAT(PlannerCheckError(nlohmann::json::array({bad_value})),
              HasSubstr("s.json: planners[0].params.margin_m: expected"));
  EXPECT_EQ(PlannerCheckError({"uniform", "astar"}), "");
}

TEST(SweepPlannerCheckTest, BadOverridesNameTheSweepFileAndTheKeyPath) {
  const nlohmann::json typo = {{"initializer", "astar"},
                               {"overrides", {{"flight", {{"retri", "paper"}}}}}};
  const std::string error = PlannerCheckError({"uniform", typo});
  EXPECT_THAT(error, HasSubstr("s.json: planners[1].overrides.flight.retri: unknown key, did you "
                               "mean \"retry\"?"));
  // Every accepted key of the flight section, also those read only when given.
  for (const char* key : {" profile,", " retry,", " replan_interval_s,"}) {
    EXPECT_THAT(error, HasSubstr(key));
  }
  const nlohmann::json section = {{"initializer", "astar"}, {"overrides", {{"optimiser", nlohmann::json::object()}}}};
  EXPECT_THAT(PlannerCheckError(nlohmann::json::array({section})),
              HasSubstr("s.json: planners[0].overrides.optimiser: unknown key, did you mean "
                        "\"optimizer\"? (known keys: camera, controller, flight, iris, map, "
                        "optimizer, px4, vehicle, wind)"));
}

TEST(SweepPlannerCheckTest, UnknownInitializerNamesTheEntryAndHintsAtPlugins) {
  const std::string error = PlannerCheckError({"uniform", "clearance-bulge"});
  EXPECT_THAT(error, HasSubstr("s.json: planners[1].initializer: unknown initializer "
                               "\"clearance-bulge\" (known: astar, multistart,"));
  EXPECT_THAT(error, HasSubstr("; is it from a plugin? pass --plugin LIB"));
  EXPECT_THAT(PlannerCheckError(nlohmann::json::array({{{"initializer", "astr"}}})),
              HasSubstr("s.json: planners[0].initializer: unknown initializer \"astr\", did you "
                        "mean \"astar\"? (known: astar,"));
}

TEST(SweepPlannerCheckTest, BadScenesNameTheSweepFileAndTheEntry) {
  const auto error_of = [](const nlohmann::json& scenes) {
    const nlohmann::json j = {{"schema", "warmstart.sweep/1"},
                              {"name", "t"},
                              {"scenes", scenes},
                              {"planners", {"uniform"}}};
    const SweepConfig config = SweepConfigFromJson(j, "s.json");
    return testing::ErrorOf([&] { CheckSceneWorlds(config); });
  };
  EXPECT_THAT(error_of({"poles", "frest"}),
              HasSubstr("s.json: scenes[1].scene: unknown scene \"frest\", did you mean "
                        "\"forest\"? (known scenes: poles,"));
  const nlohmann::json overrides = {{"scene", "poles"}, {"overrides", {{"cont", 3}}}};
  EXPECT_THAT(error_of({"forest", overrides}),
              HasSubstr("s.json: scenes[1].overrides.cont: unknown key, did you mean "
                        "\"count\"?"));
}

// A scene's "overrides" reach the generator: every key, read through the config archive.
TEST(SweepSceneOverridesTest, EveryOverrideReachesTheGenerator) {
  RunSpec spec;
  spec.scene.label = spec.scene.generator = "poles";
  spec.scene.path = "scenes[0]";
  spec.scene.overrides = {{"count", 4},
                          {"width_range_m", {0.6, 0.7}},
                          {"region", {5, 20, -3, 3}},
                          {"min_spacing_m", 1.0}};
  spec.world_seed = 7;
  worlds::SceneOverrides expected;
  expected.count = 4;
  expected.width_range_m = std::make_pair(0.6, 0.7);
  expected.region = worlds::Region2d{5, 20, -3, 3};
  expected.min_spacing_m = 1.0;
  const worlds::World world = GenerateOrLoadWorld(spec, "s.json");
  EXPECT_EQ(world.obstacles.size(), 4u);
  EXPECT_EQ(worlds::WorldToJson(world),
            worlds::WorldToJson(worlds::GenerateScene("poles", 7, expected)));

  spec.scene.overrides = {{"region", {5, 20, -3}}};
  EXPECT_THAT(testing::ErrorOf([&] { GenerateOrLoadWorld(spec, "s.json"); }),
              HasSubstr("s.json: scenes[0].overrides.region: expected an array of 4 finite "
                        "numbers"));
}

}  // namespace
}  // namespace warmstart::sweep
