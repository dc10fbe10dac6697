#include "worlds/world_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/support/error_of.h"
#include "worlds/world_json.h"

namespace warmstart::worlds {
namespace {

using ::testing::HasSubstr;

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/world_file_test-" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "-" +
                           name;
  std::ofstream(path) << text;
  return path;
}

constexpr char kSdf[] = R"(<?xml version="1.0"?>
<sdf version="1.6">
  <world name="one_box">
    <model name="box">
      <pose>4 0 1 0 0 0</pose>
      <link name="link">
        <collision name="c"><geometry><box><size>1 1 2</size></box></geometry></collision>
        <collision name="m"><geometry><plane><normal>1 0 0</normal></plane></geometry></collision>
      </link>
    </model>
  </world>
</sdf>
)";

TEST(WorldFileTest, DispatchesByExtension) {
  EXPECT_TRUE(IsSdfWorldFile("a/b.world"));
  EXPECT_TRUE(IsSdfWorldFile("b.SDF"));
  EXPECT_FALSE(IsSdfWorldFile("b.world.json"));
  EXPECT_FALSE(IsSdfWorldFile("world"));

  std::vector<std::string> warnings;
  for (const char* name : {"one.world", "one.SDF"}) {
    warnings.clear();
    const World w = LoadWorldFile(WriteFile(name, kSdf), {}, &warnings);
    EXPECT_EQ(w.name, "one_box");
    ASSERT_EQ(w.obstacles.size(), 1u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_THAT(warnings[0], HasSubstr("model box::link::m: non-horizontal plane skipped"));
  }
  const std::string json =
      WriteFile("one.json", WorldToJson(LoadWorldFile(WriteFile("two.world", kSdf))).dump());
  warnings.clear();
  EXPECT_EQ(WorldToJson(LoadWorldFile(json, {}, &warnings)).dump(),
            WorldToJson(LoadWorldFile(WriteFile("three.world", kSdf))).dump());
  EXPECT_TRUE(warnings.empty());
}

TEST(WorldFileTest, ErrorsNameTheFile) {
  EXPECT_THAT(testing::ErrorOf([] { LoadWorldFile("/nonexistent/w.world"); }),
              HasSubstr("/nonexistent/w.world: no SDFormat world"));
  EXPECT_THAT(testing::ErrorOf([] { LoadWorldFile("/nonexistent/w.json"); }),
              HasSubstr("/nonexistent/w.json"));
}

}  // namespace
}  // namespace warmstart::worlds
