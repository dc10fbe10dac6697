#include "mapping/mapping_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "common/error.h"
#include "tests/support/error_of.h"

namespace warmstart::mapping {
namespace {

using ::testing::HasSubstr;

using testing::ErrorOf;

TEST(MappingConfigTest, DefaultsGiveThePaperGrid) {
  const MappingConfig c;
  EXPECT_EQ(c.Geometry().size_cells, Eigen::Vector3i(400, 240, 1));
  EXPECT_EQ(c.Geometry().origin_m, Eigen::Vector3d(-5, -12, 1.5));
  MappingConfig c3;
  c3.layout = MapLayout::k3d;
  EXPECT_EQ(c3.Geometry().size_cells, Eigen::Vector3i(400, 240, 40));
  EXPECT_EQ(c.unknown_policy, UnknownPolicy::kFree);
  EXPECT_EQ(c.pixel_stride, 2);
  EXPECT_EQ(c.max_range_m, 6.0);
  EXPECT_NO_THROW(c.Validate());
}

TEST(MappingConfigTest, LoadsStrictJsonAndRoundTrips) {
  const auto j = nlohmann::json::parse(
      R"({"layout": "3d", "resolution_m": 0.2, "unknown_policy": "optimistic-within-view",
          "bounds_min_m": [0, -2, 0], "bounds_max_m": [10, 2, 3], "pixel_stride": 4})");
  const MappingConfig c = MappingConfigFromJson(j, "map.json");
  EXPECT_EQ(c.layout, MapLayout::k3d);
  EXPECT_EQ(c.resolution_m, 0.2);
  EXPECT_EQ(c.unknown_policy, UnknownPolicy::kOptimisticWithinView);
  EXPECT_EQ(c.Geometry().size_cells, Eigen::Vector3i(50, 20, 15));
  EXPECT_EQ(c.pixel_stride, 4);
  const MappingConfig back = MappingConfigFromJson(ToJson(c), "again");
  EXPECT_EQ(ToJson(back), ToJson(c));
}

TEST(MappingConfigTest, ErrorsNameTheKeyAndValue) {
  EXPECT_THAT(ErrorOf([] {
                MappingConfigFromJson({{"colour", 1}}, "m.json");
              }),
              HasSubstr("m.json: colour: unknown key"));
  EXPECT_THAT(ErrorOf([] {
                MappingConfigFromJson({{"unknown_policy", "maybe"}}, "m.json");
              }),
              HasSubstr("optimistic-within-view"));
  EXPECT_THAT(ErrorOf([] {
                MappingConfigFromJson({{"pixel_stride", 0}}, "m.json");
              }),
              HasSubstr("m.json: pixel_stride: expected an integer >= 1, got 0"));
  EXPECT_THAT(ErrorOf([] {
                MappingConfigFromJson({{"resolution_m", -1}}, "m.json");
              }),
              HasSubstr("resolution_m: expected a number > 0, got -1"));
  EXPECT_THAT(ErrorOf([] {
                MappingConfigFromJson({{"max_log_odds", 0.1}}, "m.json");
              }),
              HasSubstr("m.json: MappingConfig: max_log_odds: expected a number > "
                        "occupied_threshold_log_odds, got 0.1"));
  EXPECT_THAT(ErrorOf([] {
                MappingConfigFromJson({{"layout", "3d"}, {"resolution_m", 0.001}}, "m.json");
              }),
              HasSubstr("m.json: MappingConfig: resolution_m: expected a grid of at most 2^30 "
                        "cells over the bounds, got 0.001"));
  EXPECT_THAT(ErrorOf([] { ParseUnknownPolicy("none"); }), HasSubstr("got \"none\""));
}

TEST(MappingConfigTest, PolicyNames) {
  EXPECT_EQ(UnknownPolicyName(UnknownPolicy::kFree), "free");
  EXPECT_EQ(UnknownPolicyName(UnknownPolicy::kOccupied), "occupied");
  EXPECT_EQ(UnknownPolicyName(UnknownPolicy::kOptimisticWithinView), "optimistic-within-view");
  for (auto p :
       {UnknownPolicy::kFree, UnknownPolicy::kOccupied, UnknownPolicy::kOptimisticWithinView}) {
    EXPECT_EQ(ParseUnknownPolicy(std::string(UnknownPolicyName(p))), p);
  }
}

}  // namespace
}  // namespace warmstart::mapping
