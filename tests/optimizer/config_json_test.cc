#include "optimizer/config_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace warmstart::optimizer {
namespace {

using ::testing::HasSubstr;

TEST(OptimizerConfigJsonTest, OverridesAndRoundTrips) {
  auto j = nlohmann::json::parse(
      R"({"weight_obstacle": 500, "line_search": "backtracking_wolfe", "optimize_durations": false,
          "max_piece_duration_s": 4.0, "penalty": "smoothed_l1"})");
  const OptimizerConfig c = OptimizerConfigFromJson(JsonObjectReader(j, "p.json"), {});
  EXPECT_EQ(c.cost.weight_obstacle, 500);
  EXPECT_EQ(c.solver.line_search, LineSearchKind::kBacktrackingWolfe);
  EXPECT_FALSE(c.optimize_durations);
  EXPECT_EQ(c.time_map.max_s, 4.0);
  EXPECT_EQ(c.cost.penalty, PenaltyKind::kSmoothedL1);
  const nlohmann::json resolved = ToJson(c);
  const OptimizerConfig again = OptimizerConfigFromJson(JsonObjectReader(resolved, "r"), {});
  EXPECT_EQ(ToJson(again), resolved);
}

TEST(OptimizerConfigJsonTest, BadValuesNameTheKey) {
  auto error_of = [](const char* text) {
    auto j = nlohmann::json::parse(text);
    try {
      OptimizerConfigFromJson(JsonObjectReader(j, "p.json", "optimizer"), {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of(R"({"weight_time": -1})"), HasSubstr("p.json: optimizer.weight_time"));
  EXPECT_THAT(error_of(R"({"line_search": "magic"})"), HasSubstr("optimizer.line_search"));
  EXPECT_THAT(error_of(R"({"min_piece_duration_s": 6})"),
              HasSubstr("optimizer.max_piece_duration_s"));
  EXPECT_THAT(error_of(R"({"samples": 3})"), HasSubstr("optimizer.samples: unknown key"));
  EXPECT_THAT(error_of(R"({"samples_per_piece": 0})"), HasSubstr("an integer >= 1"));
}

}  // namespace
}  // namespace warmstart::optimizer
