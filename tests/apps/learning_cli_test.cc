// End-to-end: a synthetic dataset -> `warmstart dataset-info`, `warmstart train` (weights and
// model card) -> `warmstart solve --initializer neural / neural-raw` with the trained model.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "learning/dataset.h"
#include "tests/support/run_cli.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using warmstart::testing::RunCli;
using warmstart::testing::RunResult;
using warmstart::testing::kOnePoleProblem;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("warmstart-learning-cli-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

// `first_world_seed` > 0 records that the flights flew world seeds first, first + 1 (as the
// expert recorder's notes say).
void WriteSyntheticDataset(const fs::path& dir, int count, uint64_t first_world_seed = 0) {
  using namespace warmstart::learning;
  DatasetMeta meta;
  meta.depth.width_px = 16;
  meta.depth.height_px = 12;
  meta.scene = "synthetic";
  meta.seeds = {1, 2};
  if (first_world_seed > 0) {
    meta.notes = {{"world_seed", first_world_seed}, {"world_seed_count", 2}};
  }
  DatasetWriter writer(dir.string(), meta);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < count; ++i) {
    DatasetSample s;
    s.depth_m.assign(meta.depth_values(), 4.0f + u(rng));
    for (float& x : s.inertial) x = u(rng);
    const float tx = 4 + u(rng), ty = u(rng);
    s.inertial[18] = tx;
    s.inertial[19] = ty;
    s.waypoints_body_m = {tx / 3, ty / 3, 2 * tx / 3, 2 * ty / 3};
    s.durations_s = {1.5f, 1.0f, 1.5f};
    writer.Add(s);
  }
  writer.Drop(DropReason::kCollision, 3);
  writer.Finish();
}

TEST(LearningCliTest, DatasetInfoTrainAndSolveWithTheTrainedModel) {
  const fs::path data = TempDir("data");
  WriteSyntheticDataset(data, 80);
  const RunResult info = RunCli("dataset-info " + data.string());
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_THAT(info.output, HasSubstr("80 samples in 1 shards"));
  EXPECT_THAT(info.output, HasSubstr("collision 3"));

  const fs::path model = TempDir("models") / "tiny.pt";
  const RunResult train =
      RunCli("train --data " + data.string() + " --out " + model.string() +
             " --epochs 3 --batch 16 --seed 5 --val-fraction 0.25 "
             "--model '{\"encoder_channels\": [4, 8], \"head_hidden\": [16, 16]}'");
  ASSERT_EQ(train.exit_code, 0) << train.output;
  EXPECT_THAT(train.output, HasSubstr("epoch   3  train"));
  ASSERT_TRUE(fs::exists(model));
  const fs::path card_path = fs::path(model).replace_extension(".json");
  ASSERT_TRUE(fs::exists(card_path));
  nlohmann::json card;
  std::ifstream(card_path) >> card;
  EXPECT_EQ(card["schema"], "warmstart.model-card/1");
  EXPECT_THAT(card["command_line"].get<std::string>(), HasSubstr("train --data"));
  EXPECT_EQ(card["epochs_run"], 3);
  EXPECT_EQ(card["val_samples"], 20);
  EXPECT_EQ(card["model"]["architecture"]["encoder_channels"], nlohmann::json({4, 8}));
  EXPECT_EQ(card["data"]["index_fnv1a64"].get<std::string>().size(), 16u);

  const fs::path problem = TempDir("problem.json");
  std::ofstream(problem.string()) << kOnePoleProblem;
  const std::string params = " --params '{\"model_path\": \"" + model.string() + "\"}' --json";
  const RunResult neural =
      RunCli("solve --problem " + problem.string() + " --initializer neural" + params);
  ASSERT_EQ(neural.exit_code, 0) << neural.output;
  const auto j = nlohmann::json::parse(neural.output);
  EXPECT_TRUE(j["optimized"].get<bool>());
  EXPECT_TRUE(j["init_metrics"].contains("inference_ms"));
  EXPECT_FALSE(j["used_fallback"].get<bool>());

  const RunResult raw =
      RunCli("solve --problem " + problem.string() + " --initializer neural-raw" + params);
  // The raw guess of a model trained for seconds is judged like any solution: the exit code
  // follows the verdict.
  const auto r = nlohmann::json::parse(raw.output);
  EXPECT_EQ(raw.exit_code, r["accepted"].get<bool>() ? 0 : 1) << raw.output;
  EXPECT_FALSE(r["optimized"].get<bool>());
  EXPECT_EQ(r["status"], "not_optimized");
  EXPECT_TRUE(r["candidates"].empty());
  fs::remove_all(data.parent_path());
}

TEST(LearningCliTest, MissingModelAndBadDataAreClearErrors) {
  const fs::path problem = TempDir("problem2.json");
  fs::create_directories(problem.parent_path());
  std::ofstream(problem.string()) << kOnePoleProblem;
  const RunResult missing = RunCli("solve --problem " + problem.string() +
                                   " --initializer neural --params "
                                   "'{\"model_path\": \"/nonexistent/neo.pt\"}'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("/nonexistent/neo.pt: model file not found"));
  const RunResult no_data = RunCli("train --data /nonexistent/data --out /tmp/x.pt");
  EXPECT_EQ(no_data.exit_code, 2);
  EXPECT_THAT(no_data.output, HasSubstr("/nonexistent/data/index.json: no dataset index"));
  fs::remove_all(problem.parent_path());
}

// A per-world validation split: --val-data of other worlds decides the best epoch; a validation
// set that shares a world with the training set is refused.
TEST(LearningCliTest, ValidationDataMustComeFromOtherWorlds) {
  const fs::path train_data = TempDir("train-worlds"), val_data = TempDir("val-worlds"),
                 overlap = TempDir("overlap-worlds");
  WriteSyntheticDataset(train_data, 40, 101);  // worlds 101, 102
  WriteSyntheticDataset(val_data, 20, 181);    // worlds 181, 182
  WriteSyntheticDataset(overlap, 20, 102);     // worlds 102, 103
  const fs::path model = TempDir("val-models") / "tiny.pt";
  const std::string common = " --out " + model.string() +
                             " --epochs 2 --batch 16 --seed 5 "
                             "--model '{\"encoder_channels\": [4, 8], \"head_hidden\": [16, 16]}'";
  const RunResult ok =
      RunCli("train --data " + train_data.string() + " --val-data " + val_data.string() + common);
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  nlohmann::json card;
  std::ifstream(fs::path(model).replace_extension(".json")) >> card;
  EXPECT_EQ(card["validation"]["split"], "per_world");
  EXPECT_EQ(card["val_samples"], 20);
  EXPECT_EQ(card["train_samples"], 40);  // every training sample trains
  const RunResult refused =
      RunCli("train --data " + train_data.string() + " --val-data " + overlap.string() + common);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("world seed 102 of scene synthetic is also in --data"));
}

}  // namespace
