#include "reports/protocol_check.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace warmstart::reports {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;

nlohmann::json Flight(const std::string& planner, nlohmann::json config) {
  return {{"planner", planner}, {"config", std::move(config)}};
}

DirectoryRules RulesOf(const std::string& directory, const std::vector<nlohmann::json>& runs) {
  std::vector<const nlohmann::json*> pointers;
  for (const auto& r : runs) pointers.push_back(&r);
  return RulesOfDirectory(directory, pointers);
}

TEST(ProtocolCheck, RecordKeysOnWhichThePlannersDifferAreTheirOwn) {
  const auto rules = RulesOf(
      "/nonexistent/a",
      {Flight("Baseline", {{"flight", {{"foresight_s", 1.0}, {"retry", {{"enabled", true}}}}},
                           {"camera", {{"num_threads", 4}}}}),
       Flight("NEO dTf=0", {{"flight", {{"foresight_s", 0.0}, {"retry", {{"enabled", true}}}}},
                            {"camera", {{"num_threads", 1}}}})});
  EXPECT_FALSE(rules.has_sweep_file);
  EXPECT_TRUE(rules.has_flight_configs);
  EXPECT_THAT(rules.rules, ElementsAre(Pair("config.flight.retry.enabled", "true")));
  EXPECT_EQ(rules.planners_own.count("config.flight.foresight_s"), 1u);
  EXPECT_EQ(rules.planners_own.count("config.camera.num_threads"), 0u);  // not a rule at all
  EXPECT_THAT(rules.planners, ElementsAre("Baseline", "NEO dTf=0"));
}

TEST(ProtocolCheck, AKeyOneDirectoryLeavesOutDiffers) {
  const auto a = RulesOf("a", {Flight("Baseline", {{"flight", {{"timeout_s", 60.0}}}})});
  const auto b = RulesOf(
      "b", {Flight("Geo", {{"flight", {{"timeout_s", 60.0}, {"profile", "paper-faithful"}}}})});
  const auto differences = DifferingRules({a, b});
  ASSERT_EQ(differences.size(), 1u);
  EXPECT_EQ(differences[0].key, "config.flight.profile");
  EXPECT_THAT(differences[0].values,
              ElementsAre(Pair("a", "(not set)"), Pair("b", "\"paper-faithful\"")));
  const std::string message = MixedRulesMessage(differences);
  EXPECT_THAT(message, HasSubstr("config.flight.profile: (not set) in a; \"paper-faithful\" in b;"));
  EXPECT_THAT(message, HasSubstr("--allow-mixed"));
  EXPECT_THAT(MixedRulesCaption({a, b}, differences),
              HasSubstr("- Geo: b (config.flight.profile = \"paper-faithful\")"));
}

TEST(ProtocolCheck, APlannersOwnKeyIsNotComparedAcrossDirectories) {
  const auto a = RulesOf("a", {Flight("Baseline", {{"flight", {{"foresight_s", 1.0}}}}),
                               Flight("NEO dTf=0", {{"flight", {{"foresight_s", 0.0}}}})});
  const auto b = RulesOf("b", {Flight("Geo", {{"flight", {{"foresight_s", 1.0}}}})});
  EXPECT_TRUE(DifferingRules({a, b}).empty());
}

TEST(ProtocolCheck, SolvesSweepsCompareTheirSweepFileSections) {
  const auto dir = std::filesystem::temp_directory_path() / "protocol_check_test";
  std::filesystem::create_directories(dir / "hot");
  std::filesystem::create_directories(dir / "cold");
  auto write = [&](const std::string& sub, int evict_kib) {
    nlohmann::json config = {
        {"experiment", "solves"}, {"world_generator", 2}, {"flight", {{"retry", "paper"}}},
        {"solves",
         {{"source_planner", {{"label", sub}, {"initializer", "multistart"}}},
          {"timing", {{"repeats", 1}, {"evict_cache_kib", evict_kib}}}}}};
    std::ofstream((dir / sub / "sweep.json").string()) << nlohmann::json{{"config", config}};
  };
  write("hot", 0);
  write("cold", 16384);
  const auto hot = RulesOf((dir / "hot").string(), {});
  const auto cold = RulesOf((dir / "cold").string(), {});
  EXPECT_TRUE(hot.has_sweep_file);
  EXPECT_EQ(hot.rules.at("flight.retry"), "\"paper\"");
  EXPECT_EQ(hot.rules.count("solves.source_planner.label"), 0u);  // a name, not a rule
  const auto differences = DifferingRules({hot, cold});
  ASSERT_EQ(differences.size(), 1u);
  EXPECT_EQ(differences[0].key, "solves.timing.evict_cache_kib");
  // A directory without sweep.json is not compared on sweep.json's keys.
  EXPECT_TRUE(DifferingRules({hot, RulesOf("no-sweep-file", {})}).empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace warmstart::reports
