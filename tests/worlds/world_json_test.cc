#include "worlds/world_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <limits>

#include "common/error.h"
#include "common/json_reader.h"
#include "worlds/scene_generator.h"
#include "tests/support/error_of.h"

namespace warmstart::worlds {
namespace {

using ::testing::HasSubstr;

using testing::ErrorOf;

World AllTypes() {
  World w;
  w.name = "all";
  w.bounds.min = Eigen::Vector3d(-1, -2, 0);
  w.bounds.max = Eigen::Vector3d(31, 2, 6);
  BoxObstacle b;
  b.center = Eigen::Vector3d(5, 1, 1.5);
  b.size = Eigen::Vector3d(3, 1, 3);
  b.yaw_rad = 0.75;
  CylinderObstacle c;
  c.center = Eigen::Vector3d(8, 0, 2);
  c.radius = 0.3;
  c.height = 4;
  TreeObstacle t;
  t.base = Eigen::Vector3d(12, -1, 0);
  SphereObstacle s{Eigen::Vector3d(15, 0, 2), 0.7};
  w.obstacles = {b, c, t, s};
  return w;
}

TEST(WorldJsonTest, RoundTripIsExact) {
  World w = AllTypes();
  nlohmann::json j = WorldToJson(w);
  EXPECT_EQ(j["schema"], "warmstart.world/1");
  EXPECT_EQ(j["obstacles"][0]["type"], "box");
  EXPECT_EQ(j["obstacles"][3]["type"], "sphere");
  World back = WorldFromJson(j, "mem");
  EXPECT_EQ(WorldToJson(back).dump(), j.dump());
  EXPECT_EQ(std::get<BoxObstacle>(back.obstacles[0]).yaw_rad, 0.75);

  World g = GenerateScene("forest", 5);
  std::string path = ::testing::TempDir() + "/forest.json";
  SaveWorld(g, path);
  EXPECT_EQ(WorldToJson(LoadWorld(path)).dump(), WorldToJson(g).dump());
}

TEST(WorldJsonTest, BoxYawIsOptional) {
  nlohmann::json j = WorldToJson(AllTypes());
  j["obstacles"][0].erase("yaw");
  EXPECT_EQ(std::get<BoxObstacle>(WorldFromJson(j, "f.json").obstacles[0]).yaw_rad, 0.0);
}

TEST(WorldJsonTest, MalformedInputNamesFileAndKey) {
  const nlohmann::json good = WorldToJson(AllTypes());
  auto error_with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    return ErrorOf([&] { WorldFromJson(j, "w.json"); });
  };
  EXPECT_EQ(error_with([](nlohmann::json&) {}), "");
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["colour"] = "red"; }),
              HasSubstr("w.json: colour: unknown key"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["obstacles"][1]["radius_m"] = 1; }),
              HasSubstr("w.json: obstacles[1].radius_m: unknown key"));
  EXPECT_THAT(error_with([](nlohmann::json& j) {
                j["bounds"]["mid"] = {0, 0, 0};
              }),
              HasSubstr("w.json: bounds.mid: unknown key"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["obstacles"][1]["radius"] = "big"; }),
              HasSubstr("w.json: obstacles[1].radius: expected a finite number, got \"big\""));
  EXPECT_THAT(error_with([](nlohmann::json& j) {
                j["start"] = {0, 0};
              }),
              HasSubstr("w.json: start: expected an array of 3 finite numbers"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["obstacles"] = 3; }),
              HasSubstr("w.json: obstacles: expected an array of objects"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["obstacles"][1]["radius"] = -0.5; }),
              HasSubstr("w.json: obstacles[1].radius: expected a number > 0, got -0.5"));
  EXPECT_THAT(error_with([](nlohmann::json& j) {
                j["obstacles"][0]["size"] = {1, -1, 1};
              }),
              HasSubstr("w.json: obstacles[0].size: expected 3 numbers > 0, got [1,-1,1]"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["obstacles"][2]["height"] = 0; }),
              HasSubstr("w.json: obstacles[2].height: expected a number > 0"));
  EXPECT_THAT(error_with([](nlohmann::json& j) {
                j["obstacles"][3]["center"][0] = std::numeric_limits<double>::infinity();
              }),
              HasSubstr("w.json: obstacles[3].center: expected an array of 3 finite numbers"));
  EXPECT_THAT(error_with([](nlohmann::json& j) {
                j["obstacles"][0]["yaw"] = std::numeric_limits<double>::quiet_NaN();
              }),
              HasSubstr("w.json: obstacles[0].yaw: expected a finite number"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["obstacles"][0]["type"] = "cone"; }),
              HasSubstr("obstacles[0].type: expected one of \"box\", \"cylinder\", \"tree\", "
                        "\"sphere\", \"mesh\", got \"cone\""));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["obstacles"][0].erase("type"); }),
              HasSubstr("obstacles[0].type: required key is missing"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["schema"] = "warmstart.world/2"; }),
              HasSubstr("w.json: schema: expected \"warmstart.world/1\""));
  EXPECT_THAT(error_with([](nlohmann::json& j) {
                j["bounds"]["max"] = {-5, 0, 0};
              }),
              HasSubstr("w.json: bounds.max: expected each coordinate >= min"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j.erase("goal"); }),
              HasSubstr("w.json: goal: required key is missing"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["obstacles"][0] = 1; }),
              HasSubstr("w.json: obstacles[0]: expected an object"));
}

TEST(WorldJsonTest, FileErrorsNameTheFile) {
  EXPECT_THAT(ErrorOf([] { LoadWorld("/nonexistent/world.json"); }),
              HasSubstr("/nonexistent/world.json: cannot open"));
  std::string path = ::testing::TempDir() + "/bad_world.json";
  { std::ofstream(path) << R"({"schema": "warmstart.world/1", "start": [0, 0, 1e999]})"; }
  std::string error = ErrorOf([&] { LoadWorld(path); });
  EXPECT_THAT(error, HasSubstr("bad_world.json: not valid JSON"));
}

}  // namespace
}  // namespace warmstart::worlds
