#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "apps/builtin_initializers.h"
#include "planning/registry.h"
#include "sim/flight.h"
#include "sim/flight_record.h"
#include "sim/flight_svg.h"
#include "worlds/scene_generator.h"

namespace warmstart::sim {
namespace {

using ::testing::HasSubstr;

class FlightRecordTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    InitializerRegistry registry;
    RegisterBuiltinInitializers(&registry);
    world_ = new worlds::World(worlds::GenerateScene("poles", 2));
    config_ = new FlightConfig();
    ApplyOverrides({"map.pixel_stride=4", "flight.timeout_s=8"}, config_);
    info_ = new FlightInfo();
    info_->scene = "poles";
    info_->world_seed = 2;
    info_->run_seed = 5;
    info_->planner = "multistart";
    trace_ = new FlightTrace();
    result_ = new FlightResult(Fly(*world_, registry, *info_, *config_, trace_));
  }
  static void TearDownTestSuite() {
    delete world_;
    delete config_;
    delete info_;
    delete trace_;
    delete result_;
  }
  static worlds::World* world_;
  static FlightConfig* config_;
  static FlightInfo* info_;
  static FlightTrace* trace_;
  static FlightResult* result_;
};
worlds::World* FlightRecordTest::world_ = nullptr;
FlightConfig* FlightRecordTest::config_ = nullptr;
FlightInfo* FlightRecordTest::info_ = nullptr;
FlightTrace* FlightRecordTest::trace_ = nullptr;
FlightResult* FlightRecordTest::result_ = nullptr;

TEST_F(FlightRecordTest, RecordHasTheDocumentedKeys) {
  const nlohmann::json r = FlightRecordToJson(*result_, *info_, *config_);
  for (const char* key : {"schema",
                          "success",
                          "failure_reason",
                          "flight_time_s",
                          "path_length_m",
                          "trajectory_cost",
                          "replans",
                          "mean_replan_time_ms",
                          "median_replan_time_ms",
                          "mean_iterations",
                          "median_iterations",
                          "tracking_rmse_position_m",
                          "tracking_rmse_velocity_mps",
                          "late_splices",
                          "scene",
                          "world_seed",
                          "run_seed",
                          "planner",
                          "config",
                          "replan_log",
                          "timing_breakdown_ms"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  EXPECT_EQ(r["schema"], "warmstart.flight/1");
  EXPECT_EQ(r["failure_reason"], "timeout");  // 8 s is too short for 30 m
  EXPECT_EQ(r["planner"], "multistart");
  EXPECT_EQ(r["config"], ToJson(*config_));
  for (const char* key : {"dynamics", "rendering", "mapping", "planning", "total"}) {
    EXPECT_TRUE(r["timing_breakdown_ms"].contains(key)) << key;
  }
  ASSERT_FALSE(r["replan_log"].empty());
  const nlohmann::json& replan = r["replan_log"][0];
  for (const char* key :
       {"sim_time_s", "initializer", "init_status", "candidates", "iterations", "evaluations",
        "init_wall_ms", "init_cpu_ms", "opt_wall_ms", "opt_cpu_ms", "total_wall_ms", "total_cpu_ms",
        "cost", "status", "fell_back", "late_splice", "latency_s"}) {
    EXPECT_TRUE(replan.contains(key)) << key;
  }
  EXPECT_EQ(replan["candidates"], 3);
  EXPECT_TRUE(replan["cost"].contains("obstacle"));
  // The record survives a text round trip (no NaN or infinity).
  EXPECT_EQ(nlohmann::json::parse(r.dump()), r);
}

TEST_F(FlightRecordTest, MetricsFollowTheirDefinitions) {
  EXPECT_NEAR(
      result_->trajectory_cost,
      result_->path_length_m + result_->cost_speed_penalty + result_->cost_clearance_penalty, 1e-9);
  double mean = 0;
  for (const auto& r : result_->replan_log) mean += r.iterations;
  mean /= result_->replan_log.size();
  EXPECT_NEAR(result_->mean_iterations, mean, 1e-9);
  // Trace samples every 0.1 s; its path length is the record's.
  ASSERT_GT(trace_->samples.size(), 2u);
  double length = 0, sq = 0;
  for (size_t i = 0; i < trace_->samples.size(); ++i) {
    const auto& s = trace_->samples[i];
    if (i > 0) length += (s.position_m - trace_->samples[i - 1].position_m).norm();
    sq += (s.position_m - s.desired_position_m).squaredNorm();
    EXPECT_NEAR(s.t_s, 0.1 * i, 1e-6);
  }
  EXPECT_NEAR(result_->path_length_m, length, 1e-9);
  EXPECT_NEAR(result_->tracking_rmse_position_m, std::sqrt(sq / trace_->samples.size()), 1e-9);
}

TEST_F(FlightRecordTest, WallClockFieldsAreRemoved) {
  const nlohmann::json r = WithoutWallClockFields(FlightRecordToJson(*result_, *info_, *config_));
  EXPECT_FALSE(r.contains("mean_replan_time_ms"));
  EXPECT_FALSE(r.contains("timing_breakdown_ms"));
  EXPECT_FALSE(r["replan_log"][0].contains("total_wall_ms"));
  EXPECT_FALSE(r["replan_log"][0].contains("latency_s"));  // measured latency model
  EXPECT_TRUE(r.contains("mean_iterations"));
}

TEST_F(FlightRecordTest, TraceAndSvgHoldPlansAndGuesses) {
  ASSERT_EQ(trace_->plans.size(), result_->replan_log.size());
  EXPECT_EQ(trace_->plans[0].guesses.size(), 3u);
  const nlohmann::json trace = TraceToJson(*trace_, *world_, *info_);
  EXPECT_EQ(trace["schema"], "warmstart.flight_trace/1");
  EXPECT_EQ(trace["flight"], (nlohmann::json{{"scene", "poles"}, {"world_seed", 2},
                                             {"planner", "multistart"}, {"run_seed", 5}}));
  EXPECT_EQ(trace["plans"].size(), trace_->plans.size());
  const std::string svg = FlightSvg(*world_, *trace_, *info_);
  EXPECT_THAT(svg, HasSubstr("class=\"flown\""));
  EXPECT_THAT(svg, HasSubstr("class=\"desired\""));
  EXPECT_THAT(svg, HasSubstr("class=\"plan\""));
  EXPECT_THAT(svg, HasSubstr("class=\"guess\""));
  EXPECT_THAT(svg, HasSubstr("stroke-dasharray"));
}

// The text between `<tag ... id="id" ...>` and the tag's closing `</tag>` (no nesting of `tag`).
std::string Element(const std::string& svg, const std::string& tag, const std::string& id) {
  const size_t at = svg.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  const size_t open = svg.rfind("<" + tag, at);
  const size_t close = svg.find("</" + tag + ">", at);
  if (open == std::string::npos || close == std::string::npos) return "";
  return svg.substr(open, close - open);
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

TEST_F(FlightRecordTest, SvgExplainsItselfWithTitleAxesLegendAndScale) {
  const std::string svg = FlightSvg(*world_, *trace_, *info_);
  ASSERT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);
  EXPECT_EQ(Count(svg, "<svg"), Count(svg, "</svg>"));  // the top view nested in the page
  EXPECT_THAT(Element(svg, "text", "title"),
              HasSubstr("scene poles, seed 2 | planner multistart | run seed 5"));

  // Every class drawn has its legend entry; the plan counts match the trace.
  const std::string legend = svg.substr(svg.find("<g id=\"legend\""));
  for (const char* id : {"flown", "desired", "plan", "rejected-plan", "guess", "obstacle",
                         "start", "goal"}) {
    EXPECT_THAT(legend, HasSubstr(std::string("id=\"legend-") + id + "\"")) << id;
  }
  int accepted = 0;
  for (const auto& plan : trace_->plans) accepted += plan.accepted;
  EXPECT_THAT(Element(svg, "g", "legend-plan"),
              HasSubstr("accepted plans (" + std::to_string(accepted) + ")"));
  EXPECT_EQ(Count(svg, "class=\"plan\""), accepted);

  // Axes with a tick label every 5 m (34 x 14 m of world: about 7 ticks) and a 5 m scale bar.
  const std::string axes = Element(svg, "g", "axes");
  const AlignedBox& b = world_->bounds;
  const int x_ticks = static_cast<int>(std::floor(b.max.x() / 5) - std::ceil(b.min.x() / 5)) + 1;
  const int y_ticks = static_cast<int>(std::floor(b.max.y() / 5) - std::ceil(b.min.y() / 5)) + 1;
  EXPECT_EQ(Count(axes, "class=\"tick-label x-tick-label\""), x_ticks);
  EXPECT_EQ(Count(axes, "class=\"tick-label y-tick-label\""), y_ticks);
  EXPECT_THAT(axes, HasSubstr(">x (m)</text>"));
  EXPECT_THAT(axes, HasSubstr(">y (m)</text>"));
  EXPECT_THAT(axes, HasSubstr(">30</text>"));
  EXPECT_THAT(Element(svg, "g", "scale-bar"), HasSubstr(">5 m</text>"));
}

TEST_F(FlightRecordTest, SummaryIsOneLine) {
  const std::string line = FlightSummary(*result_, *info_);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_THAT(line, HasSubstr("timeout"));
  EXPECT_THAT(line, HasSubstr("multistart"));
}

}  // namespace
}  // namespace warmstart::sim
