#include "worlds/scene_generator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "common/error.h"
#include "common/math_constants.h"
#include "worlds/world_json.h"
#include "tests/support/error_of.h"

namespace warmstart::worlds {
namespace {

using ::testing::HasSubstr;

using testing::ErrorOf;

// Footprint width of one obstacle as the generators define it.
double WidthOf(const std::string& scene, const Obstacle& o) {
  if (const auto* b = std::get_if<BoxObstacle>(&o)) {
    return scene == "bricks" ? b->size.y() : b->size.x();
  }
  if (const auto* c = std::get_if<CylinderObstacle>(&o)) return 2 * c->radius;
  if (const auto* t = std::get_if<TreeObstacle>(&o)) return 2 * t->crown_radius;
  return 0;
}

void ExpectHonoursParameters(const std::string& scene, const World& w, const SceneParameters& p) {
  ASSERT_EQ(static_cast<int>(w.obstacles.size()), p.count) << scene;
  EXPECT_EQ(w.start, Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(w.goal, Eigen::Vector3d(30, 0, 2));
  std::vector<Footprint> footprints;
  for (const auto& o : w.obstacles) {
    Footprint f = FootprintOf(o);
    EXPECT_GE(f.center.x(), p.region.x_min_m) << scene;
    EXPECT_LE(f.center.x(), p.region.x_max_m) << scene;
    EXPECT_GE(f.center.y(), p.region.y_min_m) << scene;
    EXPECT_LE(f.center.y(), p.region.y_max_m) << scene;
    double width = WidthOf(scene, o);
    EXPECT_GE(width, p.width_min_m - 1e-12) << scene;
    EXPECT_LE(width, p.width_max_m + 1e-12) << scene;
    EXPECT_GE(SignedDistance(f, w.start.head<2>()), kStartGoalClearanceM) << scene;
    EXPECT_GE(SignedDistance(f, w.goal.head<2>()), kStartGoalClearanceM) << scene;
    AlignedBox box = BoundingBox(o);
    EXPECT_GT(box.max.z(), 2.0) << scene << ": must cross the flight altitude";
    EXPECT_NEAR(box.min.z(), 0.0, 1e-12) << scene << ": stands on the ground";
    EXPECT_TRUE(w.bounds.Contains(box.min) && w.bounds.Contains(box.max)) << scene;
    for (const auto& other : footprints) EXPECT_GE(Gap(f, other), p.min_spacing_m - 1e-9);
    footprints.push_back(f);
  }
  EXPECT_TRUE(w.bounds.Contains(w.start) && w.bounds.Contains(w.goal));
}

TEST(SceneGeneratorTest, EverySceneHonoursItsConstraintsOnHundredSeeds) {
  for (const auto& info : SceneNames()) {
    SceneParameters p = ResolveSceneParameters(info.name);
    for (uint64_t seed = 0; seed < 100; ++seed) {
      World w = GenerateScene(info.name, seed);
      ExpectHonoursParameters(info.name, w, p);
      if (HasFailure()) return;
    }
  }
}

TEST(SceneGeneratorTest, PaperTableForRandomScenes) {
  struct Row {
    const char* name;
    int count;
    double lo, hi;
  };
  for (const Row& r : {Row{"random-4", 14, 0.8, 1.0}, Row{"random-5", 15, 0.5, 1.0},
                       Row{"random-6", 16, 0.5, 0.8}, Row{"random-7", 18, 0.5, 0.8},
                       Row{"random-8", 20, 0.5, 0.8}, Row{"random-9", 24, 0.5, 0.6}}) {
    SceneParameters p = ResolveSceneParameters(r.name);
    EXPECT_EQ(p.count, r.count);
    EXPECT_EQ(p.width_min_m, r.lo);
    EXPECT_EQ(p.width_max_m, r.hi);
    EXPECT_EQ(p.min_spacing_m, 1.8);
    EXPECT_EQ(p.region.x_min_m, 3);
    EXPECT_EQ(p.region.x_max_m, 27);
    EXPECT_EQ(p.region.y_min_m, -5);
    EXPECT_EQ(p.region.y_max_m, 5);
  }
  EXPECT_EQ(SceneNames().size(), 9u);
}

TEST(SceneGeneratorTest, FamiliesUseTheirShapes) {
  for (const auto& o : GenerateScene("forest", 1).obstacles) {
    EXPECT_TRUE(std::holds_alternative<TreeObstacle>(o));
  }
  const double kDeg = kPi / 180;
  for (const auto& o : GenerateScene("bricks", 1).obstacles) {
    const auto& b = std::get<BoxObstacle>(o);
    EXPECT_EQ(b.size, Eigen::Vector3d(3, 1, 3));
    bool listed_yaw = false;
    for (double yaw : {0.0, 43.0, 90.0, 111.0})
      listed_yaw |= std::abs(b.yaw_rad - yaw * kDeg) < 1e-12;
    EXPECT_TRUE(listed_yaw) << b.yaw_rad;
  }
  int boxes = 0, cylinders = 0;
  for (const auto& o : GenerateScene("poles", 1).obstacles) {
    boxes += std::holds_alternative<BoxObstacle>(o);
    cylinders += std::holds_alternative<CylinderObstacle>(o);
  }
  EXPECT_EQ(boxes + cylinders, 13);
  EXPECT_GT(boxes, 0);
  EXPECT_GT(cylinders, 0);
}

TEST(SceneGeneratorTest, EqualSeedsGiveByteIdenticalWorlds) {
  for (const auto& info : SceneNames()) {
    EXPECT_EQ(WorldToJson(GenerateScene(info.name, 42)).dump(),
              WorldToJson(GenerateScene(info.name, 42)).dump());
    EXPECT_NE(WorldToJson(GenerateScene(info.name, 42)).dump(),
              WorldToJson(GenerateScene(info.name, 43)).dump());
  }
}

TEST(SceneGeneratorTest, OverridesMakeNewFamilies) {
  SceneOverrides o;
  o.count = 30;
  o.width_range_m = {0.3, 0.4};
  o.region = Region2d{5, 25, -3, 3};
  o.min_spacing_m = 1.0;
  SceneParameters p = ResolveSceneParameters("random-9", o);
  EXPECT_EQ(p.count, 30);
  for (uint64_t seed = 0; seed < 20; ++seed) {
    ExpectHonoursParameters("random-9", GenerateScene("random-9", seed, o), p);
  }
  SceneOverrides empty;
  empty.count = 0;
  EXPECT_TRUE(GenerateScene("poles", 1, empty).obstacles.empty());
}

TEST(SceneGeneratorTest, ImpossibleAndInvalidRequestsAreInputErrors) {
  SceneOverrides crowded;
  crowded.count = 200;
  EXPECT_THAT(ErrorOf([&] { GenerateScene("random-4", 1, crowded); }),
              HasSubstr("scene \"random-4\": cannot place 200 obstacles"));
  // Passes the area bound but cannot be packed by sequential placement.
  SceneOverrides tight;
  tight.count = 60;
  EXPECT_THAT(ErrorOf([&] { GenerateScene("random-9", 1, tight); }),
              HasSubstr("cannot place 60 obstacles"));
  // A region that only covers the start's keep-out circle.
  SceneOverrides at_start;
  at_start.region = Region2d{-1, 1, -1, 1};
  EXPECT_THAT(ErrorOf([&] { GenerateScene("poles", 1, at_start); }), HasSubstr("cannot place"));

  SceneOverrides bad;
  bad.width_range_m = {0.8, 0.5};
  EXPECT_THAT(ErrorOf([&] { GenerateScene("poles", 1, bad); }),
              HasSubstr("width range: expected 0 < min <= max, got [0.8, 0.5]"));
  bad = {};
  bad.count = -1;
  EXPECT_THAT(ErrorOf([&] { GenerateScene("poles", 1, bad); }), HasSubstr("count"));
  bad = {};
  bad.min_spacing_m = -2;
  EXPECT_THAT(ErrorOf([&] { GenerateScene("poles", 1, bad); }), HasSubstr("min spacing"));
  bad = {};
  bad.region = Region2d{5, 4, 0, 1};
  EXPECT_THAT(ErrorOf([&] { GenerateScene("poles", 1, bad); }), HasSubstr("region"));
  EXPECT_THAT(ErrorOf([] { GenerateScene("moon", 1); }),
              HasSubstr("unknown scene \"moon\" (known scenes: poles, forest, bricks, random-4"));
}

TEST(SceneGeneratorTest, UniformRealIsPortable) {
  std::mt19937_64 a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    double x = UniformReal(a, -2, 3);
    EXPECT_GE(x, -2);
    EXPECT_LT(x, 3);
  }
  // The first value of the stream is fixed by mt19937_64's standard definition.
  EXPECT_EQ(UniformReal(b, 0, 1),
            static_cast<double>(std::mt19937_64(7)() >> 11) / 9007199254740992.0);
  std::mt19937_64 c(1);
  for (int i = 0; i < 100; ++i) {
    int k = UniformIndex(c, 4);
    EXPECT_GE(k, 0);
    EXPECT_LT(k, 4);
  }
}

// Each scene draws from its own stream, seeded by (scene name, world seed): two scenes with the
// same world seed must not share an obstacle (before, scenes of one family shared many).
TEST(SceneGeneratorTest, ScenesWithTheSameSeedShareNoObstacleCentre) {
  const std::vector<SceneInfo> scenes = SceneNames();
  ASSERT_EQ(scenes.size(), 9u);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    std::vector<std::vector<Eigen::Vector2d>> centres;
    for (const auto& info : scenes) {
      centres.emplace_back();
      for (const auto& o : GenerateScene(info.name, seed).obstacles) {
        const AlignedBox box = BoundingBox(o);
        centres.back().push_back(0.5 * (box.min + box.max).head<2>());
      }
    }
    for (size_t a = 0; a < scenes.size(); ++a) {
      for (size_t b = a + 1; b < scenes.size(); ++b) {
        for (const auto& ca : centres[a]) {
          for (const auto& cb : centres[b]) {
            EXPECT_GT((ca - cb).norm(), 1e-6) << scenes[a].name << " and " << scenes[b].name
                                              << " share an obstacle at seed " << seed;
          }
        }
      }
    }
  }
}

TEST(SceneGeneratorTest, StreamSeedDependsOnSceneAndSeed) {
  EXPECT_NE(SceneStreamSeed("random-8", 4), SceneStreamSeed("random-9", 4));
  EXPECT_NE(SceneStreamSeed("poles", 1), SceneStreamSeed("poles", 2));
  EXPECT_EQ(SceneStreamSeed("poles", 1), SceneStreamSeed("poles", 1));
}

}  // namespace
}  // namespace warmstart::worlds
