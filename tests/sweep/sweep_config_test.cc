#include "benchmarks/sweep/sweep_config.h"

#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "common/json_reader.h"

namespace warmstart::sweep {
namespace {

using ::testing::HasSubstr;

nlohmann::json Config() {
  return nlohmann::json::parse(R"({
    "schema": "warmstart.sweep/1", "name": "t",
    "scenes": ["poles", {"scene": "random-4", "label": "r4", "overrides": {"count": 5}}],
    "world_seeds": [1, 2], "runs_per_cell": 3,
    "planners": ["uniform", {"initializer": "astar", "label": "Geo", "params": {"clearance_m": 0.4}}],
    "optimizer": {"max_iterations": 50}})");
}

TEST(SweepConfigTest, ExpandsAPairedDesign) {
  const SweepConfig config = SweepConfigFromJson(Config(), "s.json");
  const auto runs = ExpandRuns(config);
  ASSERT_EQ(runs.size(), 2u * 2 * 3 * 2);
  std::set<std::string> keys;
  for (const auto& r : runs) keys.insert(r.key);
  EXPECT_EQ(keys.size(), runs.size());
  // Both planners of a cell share the run seed; different runs differ.
  EXPECT_EQ(runs[0].run_seed, runs[1].run_seed);
  EXPECT_NE(runs[0].planner.label, runs[1].planner.label);
  EXPECT_NE(runs[0].run_seed, runs[2].run_seed);
  EXPECT_EQ(runs[1].planner.params["clearance_m"], 0.4);
  EXPECT_EQ(runs.back().scene.label, "r4");
}

// The written form of every shipped sweep reads back to the same config and hash (the config
// declares its keys once: common/config_archive.h).
TEST(SweepConfigTest, EveryShippedSweepRoundTrips) {
  int read = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(WARMSTART_SOURCE_DIR_FOR_TESTS) / "benchmarks/configs")) {
    if (entry.path().extension() != ".json") continue;
    const std::string file = entry.path().string();
    const nlohmann::json raw = ReadJsonFile(file);
    if (raw.value("schema", "") != kSweepSchema) continue;
    const SweepConfig config = SweepConfigFromJson(raw, file);
    nlohmann::json written = ToJson(config);
    EXPECT_EQ(written["world_generator"], SweepConfig::WorldGeneratorVersion()) << file;
    written.erase("world_generator");  // written for the hash; not a key of sweep files
    const SweepConfig again = SweepConfigFromJson(written, file);
    EXPECT_EQ(ToJson(again), ToJson(config)) << file;
    EXPECT_EQ(ConfigHash(again), ConfigHash(config)) << file;
    ++read;
  }
  EXPECT_GE(read, 5);
}

// The config hash of every shipped sweep, as recorded in the sweep.json of a sweep run by the
// binary before the typed flight configs (issue 32): reading a sweep must keep every hash, and
// so every run key, or --resume and report pairing would part old runs from new. (A new world
// generator version changes them all, by design: then re-record them.) The shipped sweeps name
// no world file, whose absolute path would be part of the hash.
TEST(SweepConfigTest, ShippedSweepsKeepTheirConfigHashes) {
  const std::map<std::string, std::string> recorded = {
      {"neural-eval.json", "e35ccdeefb067b48"},
      {"neural-seeds-test.json", "13eb8c6b049a3fdd"},
      {"neural-seeds-val.json", "24ec88118718eefe"},
      {"neural-sizes-val.json", "7237a65e69e0d957"},
      {"neural-solves.json", "3098de1ff0bc0a60"},
      {"paper-cases.json", "f9fb8e4b877622f4"},
      {"paper-planning-extra.json", "b464f2367c37bbde"},
      {"paper-planning-noretry.json", "410b5b722558acc7"},
      {"paper-planning.json", "338d56beeda65517"},
      {"paper-tracking.json", "bf14e27ef271c0cf"},
      {"quick.json", "808ba184109d3a71"},
      {"solver-sensitivity.json", "c8da736cea2b6370"},
      {"variance-components.json", "138e8af6ededcb12"}};
  const std::filesystem::path dir =
      std::filesystem::path(WARMSTART_SOURCE_DIR_FOR_TESTS) / "benchmarks/configs";
  for (const auto& [name, hash] : recorded) {
    const SweepConfig config = LoadSweepConfig((dir / name).string());
    EXPECT_EQ(ConfigHash(config), hash) << name;
    const std::vector<RunSpec> runs = ExpandRuns(config);
    ASSERT_FALSE(runs.empty()) << name;
    EXPECT_EQ(runs.front().key.substr(0, hash.size() + 1), hash + "|") << name;
  }
}

TEST(SweepConfigTest, HashChangesWithTheConfig) {
  auto a = Config(), b = Config();
  b["runs_per_cell"] = 4;
  EXPECT_NE(ConfigHash(SweepConfigFromJson(a, "s")), ConfigHash(SweepConfigFromJson(b, "s")));
  EXPECT_EQ(ConfigHash(SweepConfigFromJson(a, "s")), ConfigHash(SweepConfigFromJson(a, "s")));
}

TEST(SweepConfigTest, BadConfigsNameFileAndKey) {
  auto error_of = [](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = Config();
    edit(j);
    try {
      SweepConfigFromJson(j, "s.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of([](auto& j) { j["colour"] = 1; }), HasSubstr("s.json: colour: unknown key"));
  EXPECT_THAT(error_of([](auto& j) { j["runs_per_cell"] = 0; }), HasSubstr("runs_per_cell"));
  EXPECT_THAT(error_of([](auto& j) { j["planners"].push_back("uniform"); }),
              HasSubstr("planners[2].label: expected a unique planner label"));
  EXPECT_THAT(error_of([](auto& j) { j["scenes"][1]["bogus"] = 1; }),
              HasSubstr("scenes[1].bogus: unknown key"));
  EXPECT_THAT(error_of([](auto& j) { j["experiment"] = "party"; }), HasSubstr("experiment"));
  EXPECT_THAT(error_of([](auto& j) { j["world_seeds"] = {-1}; }), HasSubstr("world_seeds"));
  EXPECT_THAT(error_of([](auto& j) { j.erase("planners"); }),
              HasSubstr("planners: required key is missing"));
}

// An unknown key lists every key a sweep accepts, also those it reads only when given (absent
// sections, "solves"), and the near miss.
TEST(SweepConfigTest, UnknownKeyListsEveryAcceptedKeyAndTheNearMiss) {
  nlohmann::json j = Config();
  j.erase("optimizer");
  j.erase("world_seeds");
  j["world_seed"] = {1, 2};
  std::string error;
  try {
    SweepConfigFromJson(j, "s.json");
  } catch (const InputError& e) {
    error = e.what();
  }
  EXPECT_THAT(error, HasSubstr("s.json: world_seed: unknown key, did you mean \"world_seeds\"? "
                               "(known keys: experiment, flight, map, name, optimizer, planners, "
                               "runs_per_cell, scenes, schema, solves, world_seeds)"));
  j = Config();
  j["scenes"][1]["overides"] = nlohmann::json::object();
  try {
    SweepConfigFromJson(j, "s.json");
  } catch (const InputError& e) {
    error = e.what();
  }
  EXPECT_THAT(error, HasSubstr("scenes[1].overides: unknown key, did you mean \"overrides\"?"));
}

TEST(SweepConfigTest, SolvesSectionOnlyForSolvesSweeps) {
  nlohmann::json j = Config();
  j["experiment"] = "solves";
  const std::string flights_hash = ConfigHash(SweepConfigFromJson(Config(), "s.json"));
  EXPECT_EQ(SweepConfigFromJson(j, "s.json").solves.source_planner.initializer, "multistart");
  j["solves"] = {{"source_planner", {{"initializer", "uniform"}, {"label", "U"}}},
                 {"max_problems_per_flight", 4}};
  const SweepConfig c = SweepConfigFromJson(j, "s.json");
  EXPECT_EQ(c.solves.source_planner.label, "U");
  EXPECT_EQ(c.solves.max_problems_per_flight, 4);
  EXPECT_EQ(ToJson(c)["solves"]["max_problems_per_flight"], 4);
  EXPECT_NE(ConfigHash(c), flights_hash);
  // The flights sweep's resolved form (and so its run keys) has no solves section.
  EXPECT_FALSE(ToJson(SweepConfigFromJson(Config(), "s.json")).contains("solves"));

  auto error_of = [](nlohmann::json config) {
    try {
      SweepConfigFromJson(config, "s.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  nlohmann::json bad = j;
  bad["solves"]["max_problems_per_flight"] = -1;
  EXPECT_THAT(error_of(bad), HasSubstr("solves.max_problems_per_flight"));
  bad = j;
  bad["solves"]["colour"] = 1;
  EXPECT_THAT(error_of(bad), HasSubstr("solves.colour: unknown key"));
  bad = Config();
  bad["solves"] = {{"max_problems_per_flight", 2}};
  EXPECT_THAT(error_of(bad), HasSubstr("s.json: solves: expected no \"solves\" section"));
}

TEST(SweepConfigTest, WorldFileScenesTakeAModelPath) {
  nlohmann::json j = Config();
  j["scenes"] = nlohmann::json::parse(R"([
    {"world_file": "gz/saved.world", "model_path": ["models", "/opt/models"]},
    {"world_file": "plain.json"}])");
  const SweepConfig c = SweepConfigFromJson(j, "/tmp/sweeps/s.json");
  ASSERT_EQ(c.scenes.size(), 2u);
  EXPECT_EQ(c.scenes[0].world_file, "/tmp/sweeps/gz/saved.world");
  EXPECT_EQ(c.scenes[0].label, "saved");
  EXPECT_EQ(c.scenes[0].model_path,
            (std::vector<std::string>{"/tmp/sweeps/models", "/opt/models"}));
  EXPECT_TRUE(c.scenes[1].model_path.empty());
  const auto runs = ExpandRuns(c);
  ASSERT_EQ(runs.size(), 2u * 2 * 3 * 2);
  EXPECT_EQ(runs[0].scene.model_path, c.scenes[0].model_path);
  const nlohmann::json resolved = ToJson(c);
  EXPECT_EQ(resolved["scenes"][0]["model_path"][0], "/tmp/sweeps/models");
  // Absent unless given: the hashes and run keys of the other sweeps stay as they were.
  EXPECT_FALSE(resolved["scenes"][1].contains("model_path"));

  auto error_of = [&](const nlohmann::json& scenes) {
    nlohmann::json bad = Config();
    bad["scenes"] = scenes;
    try {
      SweepConfigFromJson(bad, "s.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of(nlohmann::json::parse(R"([{"world_file": "a.world", "model_path": "m"}])")),
              HasSubstr("s.json: scenes[0].model_path: expected an array of directory names"));
  EXPECT_THAT(error_of(nlohmann::json::parse(R"([{"world_file": "a.world", "model_path": [1]}])")),
              HasSubstr("scenes[0].model_path: expected an array of directory names"));
  EXPECT_THAT(error_of(nlohmann::json::parse(R"([{"scene": "poles", "model_path": ["m"]}])")),
              HasSubstr("scenes[0].model_path: unknown key"));
}

}  // namespace
}  // namespace warmstart::sweep
