#include "learning/trainer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <set>

#include "common/error.h"
#include "tests/support/tiny_model.h"

namespace warmstart::learning {
namespace {

namespace fs = std::filesystem;

fs::path TempPath(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("warmstart-trainer-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

DatasetMeta TinyMeta() {
  DatasetMeta meta;
  meta.depth = testing::TinyModelConfig().depth_input;
  return meta;
}

// Targets a simple function of the inputs: the waypoints at 1/3 and 2/3 of the way to the
// target (body frame), the durations growing with its distance, and a sideways shift when the
// left half of the depth image is close.
std::vector<DatasetSample> SyntheticSamples(int count, uint32_t seed) {
  const DatasetMeta meta = TinyMeta();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<DatasetSample> samples;
  for (int i = 0; i < count; ++i) {
    DatasetSample s;
    const float tx = 3.0f + 1.5f * u(rng), ty = 1.5f * u(rng);
    const bool blocked = u(rng) > 0;
    for (int v = 0; v < meta.depth.height_px; ++v) {
      for (int w = 0; w < meta.depth.width_px; ++w) {
        const bool left = w < meta.depth.width_px / 2;
        s.depth_m.push_back(blocked && left ? 1.0f + 0.2f * u(rng) : 5.0f + 0.5f * u(rng));
      }
    }
    for (int k = 0; k < kInertialSize; ++k) s.inertial[k] = 0.3f * u(rng);
    s.inertial[18] = tx;
    s.inertial[19] = ty;
    const float shift = blocked ? -0.8f : 0.0f;
    s.waypoints_body_m = {tx / 3, ty / 3 + shift, 2 * tx / 3, 2 * ty / 3 + shift};
    const float d = std::sqrt(tx * tx + ty * ty);
    s.durations_s = {0.6f + 0.3f * d, 0.5f + 0.2f * d, 0.6f + 0.3f * d};
    samples.push_back(s);
  }
  return samples;
}

TrainConfig TinyTrainConfig() {
  TrainConfig c;
  c.model = testing::TinyModelConfig();
  c.epochs = 30;
  c.batch_size = 16;
  c.learning_rate = 3e-3;
  c.val_fraction = 0.2;
  c.seed = 3;
  return c;
}

TEST(SplitIndicesTest, SeededDisjointAndComplete) {
  const auto [train, val] = SplitIndices(100, 0.1, 7);
  EXPECT_EQ(val.size(), 10u);
  EXPECT_EQ(train.size(), 90u);
  std::set<size_t> all(train.begin(), train.end());
  all.insert(val.begin(), val.end());
  EXPECT_EQ(all.size(), 100u);
  EXPECT_EQ(SplitIndices(100, 0.1, 7).second, val);
  EXPECT_NE(SplitIndices(100, 0.1, 8).second, val);
  EXPECT_EQ(SplitIndices(5, 0.01, 1).second.size(), 1u);  // at least one held out
  EXPECT_EQ(SplitIndices(5, 0.0, 1).second.size(), 0u);
}

TEST(TrainTest, TrainingOnASimpleFunctionReducesTheValidationLoss) {
  const auto samples = SyntheticSamples(240, 1);
  const std::string out = TempPath("synthetic.pt").string();
  std::vector<EpochStats> seen;
  const TrainResult result = Train(samples, TinyMeta(), TinyTrainConfig(), out,
                                   [&](const EpochStats& e) { seen.push_back(e); });
  ASSERT_EQ(result.epochs.size(), 30u);
  EXPECT_EQ(seen.size(), 30u);
  EXPECT_EQ(result.val_samples, 48);
  EXPECT_EQ(result.train_samples, 192);
  const double first = result.epochs.front().val_loss;
  EXPECT_LT(result.best_val_loss, 0.25 * first)
      << "first " << first << " best " << result.best_val_loss;
  EXPECT_LT(result.epochs.back().train_loss, 0.25 * result.epochs.front().train_loss);
  EXPECT_GT(result.train_samples_per_s, 0);

  // The checkpoint is the best epoch's and reproduces its validation loss.
  const NeoModel best = NeoModel::Load(out);
  EXPECT_NEAR(best.normalization().inertial_mean[18], 3.0, 0.3);
  const auto [train_idx, val_idx] = SplitIndices(samples.size(), 0.2, 3);
  double sum = 0;
  for (size_t i : val_idx) {
    InertialVector24 x;
    for (int k = 0; k < kInertialSize; ++k) x(k) = samples[i].inertial[k];
    const auto p = best.Predict(samples[i].depth_m, x).at(0);
    double wp = 0, du = 0;
    for (int k = 0; k < 4; ++k)
      wp += std::pow(p.waypoints.data()[k] - samples[i].waypoints_body_m[k], 2);
    for (int k = 0; k < 3; ++k) du += std::pow(p.durations_s(k) - samples[i].durations_s[k], 2);
    sum += wp / 4 + du / 3;
  }
  EXPECT_NEAR(sum / val_idx.size(), result.best_val_loss, 1e-4);

  const nlohmann::json card =
      ModelCard(TinyTrainConfig(), result, "warmstart train ...", "data", "0123456789abcdef");
  EXPECT_EQ(card["schema"], "warmstart.model-card/1");
  EXPECT_EQ(card["epochs_run"], 30);
  EXPECT_EQ(card["data"]["index_fnv1a64"], "0123456789abcdef");
  EXPECT_TRUE(card["model"].contains("normalization"));
  EXPECT_TRUE(card["model"]["architecture"].contains("encoder"));
  EXPECT_EQ(card["epochs"].size(), 30u);
}

TEST(TrainTest, DeterministicForASeedOnOneThread) {
  const auto samples = SyntheticSamples(64, 2);
  TrainConfig c = TinyTrainConfig();
  c.epochs = 2;
  c.lr_schedule = "cosine";
  const std::string a = TempPath("a.pt").string(), b = TempPath("b.pt").string();
  const TrainResult ra = Train(samples, TinyMeta(), c, a);
  const TrainResult rb = Train(samples, TinyMeta(), c, b);
  EXPECT_EQ(ra.epochs.back().train_loss, rb.epochs.back().train_loss);
  const std::vector<DatasetSample> probe(samples.begin(), samples.begin() + 5);
  EXPECT_EQ(NeoModel::Load(a).RawOutputs(probe), NeoModel::Load(b).RawOutputs(probe));
}

TEST(TrainTest, WinnerTakesAllWithSeveralHypothesesLearnsToo) {
  const auto samples = SyntheticSamples(160, 4);
  TrainConfig c = TinyTrainConfig();
  c.model.hypotheses = 3;
  c.epochs = 15;
  c.lr_schedule = "step";
  c.lr_step_epochs = 10;
  const TrainResult r = Train(samples, TinyMeta(), c, TempPath("wta.pt").string());
  EXPECT_LT(r.best_val_loss, 0.5 * r.epochs.front().val_loss);
  EXPECT_NEAR(r.epochs.back().learning_rate, 1.5e-3, 1e-12);
  EXPECT_EQ(NeoModel::Load(TempPath("wta.pt").string()).config().hypotheses, 3);
}

TEST(TrainTest, ATrainedBatchNormModelPredictsLikeItsTorchForwardPass) {
  const auto samples = SyntheticSamples(64, 6);
  TrainConfig c = TinyTrainConfig();
  c.model.batch_norm = true;
  c.epochs = 3;
  const std::string path = TempPath("bn.pt").string();
  Train(samples, TinyMeta(), c, path);
  const NeoModel model = NeoModel::Load(path);
  const std::vector<float> raw = model.RawOutputs({samples[0]});
  InertialVector24 x;
  for (int k = 0; k < kInertialSize; ++k) x(k) = samples[0].inertial[k];
  const auto p = model.Predict(samples[0].depth_m, x).at(0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p.waypoints.data()[i], raw[i], 2e-5);
}

TEST(TrainTest, BadSettingsAreInputErrors) {
  const auto samples = SyntheticSamples(8, 5);
  TrainConfig c = TinyTrainConfig();
  c.lr_schedule = "linear";
  EXPECT_THROW(Train(samples, TinyMeta(), c, TempPath("x.pt").string()), InputError);
  EXPECT_THROW(Train({}, TinyMeta(), TinyTrainConfig(), TempPath("x.pt").string()), InputError);
  DatasetMeta wrong = TinyMeta();
  wrong.depth.width_px = 20;  // the samples have 16 x 12
  EXPECT_THROW(Train(samples, wrong, TinyTrainConfig(), TempPath("x.pt").string()), InputError);
}

}  // namespace
}  // namespace warmstart::learning
