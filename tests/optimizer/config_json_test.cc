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

TEST(OptimizerConfigJsonTest, TheReferencePresetSetsEachPartAndKeysBesideItOverride) {
  auto j = nlohmann::json::parse(R"({"preset": "reference", "memory": 7})");
  const OptimizerConfig c = OptimizerConfigFromJson(JsonObjectReader(j, "p.json"), {});
  EXPECT_EQ(c.preset, OptimizerPreset::kReference);
  EXPECT_EQ(c.solver.algorithm, SolverAlgorithm::kScipyLbfgsb);
  EXPECT_EQ(c.solver.memory, 7);  // beside the preset: overrides it
  EXPECT_EQ(c.solver.max_line_search, 20);
  EXPECT_EQ(c.solver.max_iterations, 15000);
  EXPECT_EQ(c.solver.gradient_tolerance, 1e-4);
  EXPECT_EQ(c.solver.relative_cost_tolerance, 1e-4);
  EXPECT_EQ(c.cost.sampling, SampleRule::kFixedStep);
  EXPECT_EQ(c.cost.sample_step_s, 0.1);
  EXPECT_EQ(c.cost.distance, DistanceSource::kReferenceGrid);
  EXPECT_EQ(c.cost.time_gradient, TimeGradient::kReference);
  // The paper's weights are not the preset's to change.
  EXPECT_EQ(c.cost.weight_obstacle, OptimizerConfig{}.cost.weight_obstacle);
  // The resolved config names the preset and reads back the same.
  const nlohmann::json resolved = ToJson(c);
  EXPECT_EQ(resolved.at("preset"), "reference");
  EXPECT_EQ(resolved.at("memory"), 7);
  EXPECT_EQ(ToJson(OptimizerConfigFromJson(JsonObjectReader(resolved, "r"), {})), resolved);
  // A key set back to its default beside a preset is written, and reads back as written.
  auto minus_one = nlohmann::json::parse(R"({"preset": "reference", "algorithm": "lbfgspp"})");
  const OptimizerConfig m = OptimizerConfigFromJson(JsonObjectReader(minus_one, "m.json"), {});
  EXPECT_EQ(m.solver.algorithm, SolverAlgorithm::kLbfgspp);
  EXPECT_EQ(ToJson(m).at("algorithm"), "lbfgspp");
  EXPECT_EQ(OptimizerConfigFromJson(JsonObjectReader(ToJson(m), "r"), {}).solver.algorithm,
            SolverAlgorithm::kLbfgspp);
  // A preset read on top of another config replaces its fields; "default" restores them.
  auto back = nlohmann::json::parse(R"({"preset": "default"})");
  const OptimizerConfig d = OptimizerConfigFromJson(JsonObjectReader(back, "q.json"), c);
  EXPECT_EQ(ToJson(d), ToJson(OptimizerConfig{}));
}

TEST(OptimizerConfigJsonTest, TheDefaultConfigWritesNoneOfTheReferenceKeys) {
  const nlohmann::json resolved = ToJson(OptimizerConfig{});
  for (const char* key : {"preset", "algorithm", "first_step", "sampling", "sample_step_s",
                          "distance", "distance_grid_resolution_m", "time_gradient"}) {
    EXPECT_FALSE(resolved.contains(key)) << key;  // older configs keep their hashes
  }
  auto j = nlohmann::json::parse(R"({"sampling": "fixed_step"})");
  const OptimizerConfig c = OptimizerConfigFromJson(JsonObjectReader(j, "p.json"), {});
  EXPECT_EQ(ToJson(c).at("sampling"), "fixed_step");
  EXPECT_FALSE(ToJson(c).contains("preset"));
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
  EXPECT_THAT(error_of(R"({"preset": "paper"})"), HasSubstr("optimizer.preset"));
  EXPECT_THAT(error_of(R"({"algorithm": "newton"})"), HasSubstr("optimizer.algorithm"));
  EXPECT_THAT(error_of(R"({"sample_step_s": 0})"), HasSubstr("optimizer.sample_step_s"));
  EXPECT_THAT(error_of(R"({"samples_per_piece": 0})"), HasSubstr("an integer >= 1"));
}

}  // namespace
}  // namespace warmstart::optimizer
