#include "reports/runs_csv.h"

#include <gtest/gtest.h>

namespace warmstart::reports {
namespace {

TEST(RunsCsvTest, OneRowPerFlightWithNestedFieldsFlattenedAndLongArraysLeftOut) {
  const auto a = nlohmann::json::parse(R"({
    "schema": "warmstart.flight/1", "planner": "NEO", "success": true, "mean_iterations": 12.5,
    "timing_breakdown_ms": {"rendering": 1.25, "mapping": 2},
    "final_position": [1, 2.5, 3], "replan_log": [{"iterations": 3}], "failure_reason": "",
    "message": "hit \"pole\", at 3 m", "latency_s": null})");
  const auto b = nlohmann::json::parse(R"({
    "schema": "warmstart.flight/1", "planner": "Baseline", "success": false,
    "mean_iterations": 0.1, "extra": 7})");
  // Keys within a record come sorted (nlohmann::json objects), after the identity columns.
  EXPECT_EQ(RunsCsv({a, b}),
            "planner,success,failure_reason,final_position.0,final_position.1,final_position.2,"
            "latency_s,mean_iterations,message,schema,timing_breakdown_ms.mapping,"
            "timing_breakdown_ms.rendering,extra\n"
            "NEO,true,,1,2.5,3,,12.5,\"hit \"\"pole\"\", at 3 m\",warmstart.flight/1,2,1.25,\n"
            "Baseline,false,,,,,,0.1,,warmstart.flight/1,,,7\n");
}

TEST(RunsCsvTest, SolvesRecordsGiveOneRowPerProblemAfterTheRunFields) {
  const auto run = nlohmann::json::parse(R"({
    "schema": "warmstart.solves/1", "planner": "NEO", "world_seed": 2,
    "problems": [{"index": 0, "iterations": 9, "cost": {"total": 4.5}, "path": [[0, 0], [1, 1]]},
                 {"index": 1, "iterations": 11, "cost": {"total": 5}}]})");
  EXPECT_EQ(RunsCsv({run}),
            "planner,world_seed,schema,problem.cost.total,problem.index,problem.iterations\n"
            "NEO,2,warmstart.solves/1,4.5,0,9\n"
            "NEO,2,warmstart.solves/1,5,1,11\n");
}

TEST(RunsCsvTest, NumbersRoundTrip) {
  const double third = 1.0 / 3.0;
  const auto run = nlohmann::json{{"schema", "warmstart.flight/1"}, {"x", third}};
  const std::string csv = RunsCsv({run});
  const std::string cell = csv.substr(csv.rfind(',') + 1, csv.size() - csv.rfind(',') - 2);
  EXPECT_EQ(std::stod(cell), third);
}

}  // namespace
}  // namespace warmstart::reports
