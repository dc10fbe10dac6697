#include "learning/model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "common/error.h"
#include "tests/support/error_of.h"
#include "tests/support/tiny_model.h"

namespace warmstart::learning {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path TempPath(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("warmstart-model-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::vector<float> RandomDepth(const ModelConfig& c, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.3f, 6.0f);
  std::vector<float> d(static_cast<size_t>(c.depth_input.width_px) * c.depth_input.height_px);
  for (float& x : d) x = u(rng);
  return d;
}

InertialVector24 SomeInertial() {
  InertialVector24 x;
  for (int i = 0; i < kInertialSize; ++i) x(i) = 0.1 * i - 1.0;
  return x;
}

DatasetSample SampleFor(const ModelConfig& c, uint32_t seed) {
  DatasetSample s;
  s.depth_m = RandomDepth(c, seed);
  for (int i = 0; i < kInertialSize; ++i) s.inertial[i] = 0.05f * i * (seed % 3);
  s.waypoints_body_m.assign(c.waypoint_values(), 0.0f);
  s.durations_s.assign(c.piece_count, 1.0f);
  return s;
}

using testing::ErrorOf;

// Predict (the Eigen path for small_resnet) agrees with the libtorch forward pass.
void ExpectPredictMatchesTorch(const NeoModel& model, const DatasetSample& sample) {
  const ModelConfig& c = model.config();
  const std::vector<float> raw = model.RawOutputs({sample});
  InertialVector24 x;
  for (int i = 0; i < kInertialSize; ++i) x(i) = sample.inertial[i];
  const auto predicted = model.Predict(sample.depth_m, x);
  ASSERT_EQ(static_cast<int>(predicted.size()), c.hypotheses);
  const int p = c.outputs_per_hypothesis(), wv = c.waypoint_values();
  for (int k = 0; k < c.hypotheses; ++k) {
    for (int i = 0; i < wv; ++i) {
      EXPECT_NEAR(predicted[k].waypoints.data()[i], raw[k * p + i], 2e-5) << k << " " << i;
    }
    for (int i = 0; i < c.piece_count; ++i) {
      const double t =
          (c.max_piece_duration_s - c.min_piece_duration_s) / (1 + std::exp(-raw[k * p + wv + i])) +
          c.min_piece_duration_s;
      EXPECT_NEAR(predicted[k].durations_s(i), t, 2e-5) << k << " " << i;
    }
  }
}

TEST(NeoModelTest, TheEigenInferencePathMatchesTheTorchForwardPass) {
  ModelConfig odd_stem = testing::TinyModelConfig();
  odd_stem.stem_kernel = 3;
  odd_stem.stem_stride = 2;
  odd_stem.encoder_channels = {4, 8, 8, 16};
  odd_stem.hypotheses = 2;
  odd_stem.dimension = 3;
  ModelConfig with_bn = testing::TinyModelConfig();
  with_bn.batch_norm = true;
  ModelConfig residual = odd_stem;
  residual.waypoint_residual = true;
  for (const ModelConfig& c : {ModelConfig{}, odd_stem, with_bn, residual}) {
    NeoModel model(c, 9);
    InputNormalization n = InputNormalization::Identity(4.0);
    for (int i = 0; i < kInertialSize; ++i) {
      n.inertial_mean[i] = 0.03 * i;
      n.inertial_std[i] = 0.5 + 0.1 * i;
    }
    model.set_normalization(n);
    ExpectPredictMatchesTorch(model, SampleFor(c, 1));
    ExpectPredictMatchesTorch(model, SampleFor(c, 2));
  }
}

// With waypoint_residual the same weights give the same outputs plus the straight-line
// waypoints start + j/M (target - start) of the inertial input.
TEST(NeoModelTest, ResidualWaypointsAddTheStraightLine) {
  ModelConfig plain = testing::TinyModelConfig();
  plain.dimension = 3;
  plain.hypotheses = 2;
  ModelConfig residual = plain;
  residual.waypoint_residual = true;
  const NeoModel a(plain, 5), b(residual, 5);
  DatasetSample sample = SampleFor(plain, 3);
  for (int i = 0; i < 3; ++i) {
    sample.inertial[kInertialStartPosition + i] = 0.1f * i;
    sample.inertial[kInertialTargetPosition + i] = 2.0f + i;
  }
  const std::vector<float> ra = a.RawOutputs({sample}), rb = b.RawOutputs({sample});
  const int m = plain.piece_count, p = plain.outputs_per_hypothesis();
  for (int k = 0; k < 2; ++k) {
    for (int j = 1; j < m; ++j) {
      for (int d = 0; d < 3; ++d) {
        const double start = sample.inertial[kInertialStartPosition + d];
        const double target = sample.inertial[kInertialTargetPosition + d];
        const int i = k * p + (j - 1) * 3 + d;
        EXPECT_NEAR(rb[i] - ra[i], start + (target - start) * j / m, 1e-5) << k << j << d;
      }
    }
    for (int i = plain.waypoint_values(); i < p; ++i) EXPECT_EQ(rb[k * p + i], ra[k * p + i]);
  }
}

TEST(NeoModelTest, DefaultModelPredictsOneValidGuessOfTheRightShape) {
  const NeoModel model(ModelConfig{}, 1);
  const auto out = model.Predict(RandomDepth(model.config(), 1), SomeInertial());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].waypoints.rows(), 2);
  EXPECT_EQ(out[0].waypoints.cols(), 2);
  ASSERT_EQ(out[0].durations_s.size(), 3);
  EXPECT_TRUE(out[0].waypoints.allFinite());
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(out[0].durations_s(i), 0.5);
    EXPECT_LT(out[0].durations_s(i), 5.0);
  }
  EXPECT_GT(model.parameter_count(), 1000);
}

TEST(NeoModelTest, KHypothesesGiveKPredictions) {
  ModelConfig c = testing::TinyModelConfig();
  c.hypotheses = 3;
  c.piece_count = 4;
  c.dimension = 3;
  const NeoModel model(c, 2);
  const auto out = model.Predict(RandomDepth(c, 2), SomeInertial());
  ASSERT_EQ(out.size(), 3u);
  for (const auto& p : out) {
    EXPECT_EQ(p.waypoints.rows(), 3);
    EXPECT_EQ(p.waypoints.cols(), 3);
    EXPECT_EQ(p.durations_s.size(), 4);
  }
  EXPECT_FALSE(out[0].waypoints.isApprox(out[1].waypoints));
}

TEST(NeoModelTest, TheResNet18OptionBuildsAndPredicts) {
  ModelConfig c;
  c.encoder = "resnet18";
  const NeoModel model(c, 3);
  EXPECT_GT(model.parameter_count(), 11000000);
  const auto out = model.Predict(RandomDepth(c, 3), SomeInertial());
  EXPECT_TRUE(out.at(0).waypoints.allFinite());
}

TEST(NeoModelTest, SameSeedSameWeightsOtherSeedOtherWeights) {
  const ModelConfig c = testing::TinyModelConfig();
  const std::vector<DatasetSample> batch = {SampleFor(c, 1), SampleFor(c, 2)};
  EXPECT_EQ(NeoModel(c, 5).RawOutputs(batch), NeoModel(c, 5).RawOutputs(batch));
  EXPECT_NE(NeoModel(c, 5).RawOutputs(batch), NeoModel(c, 6).RawOutputs(batch));
}

TEST(NeoModelTest, ASavedModelReloadsToIdenticalOutputs) {
  ModelConfig c = testing::TinyModelConfig();
  c.batch_norm = true;
  c.hypotheses = 2;
  NeoModel model(c, 11);
  InputNormalization n = InputNormalization::Identity(5.0);
  for (int i = 0; i < kInertialSize; ++i) {
    n.inertial_mean[i] = 0.1 * i;
    n.inertial_std[i] = 1.0 + 0.05 * i;
  }
  model.set_normalization(n);
  const std::string path = TempPath("roundtrip.pt").string();
  model.Save(path);
  const NeoModel loaded = NeoModel::Load(path);
  EXPECT_EQ(loaded.config().ToJson(), c.ToJson());
  EXPECT_EQ(loaded.normalization().ToJson(), n.ToJson());
  const std::vector<DatasetSample> batch = {SampleFor(c, 1), SampleFor(c, 2), SampleFor(c, 3)};
  EXPECT_EQ(loaded.RawOutputs(batch), model.RawOutputs(batch));
  const auto a = model.Predict(batch[0].depth_m, SomeInertial());
  const auto b = loaded.Predict(batch[0].depth_m, SomeInertial());
  EXPECT_EQ(a[1].waypoints, b[1].waypoints);
  EXPECT_EQ(a[1].durations_s, b[1].durations_s);
}

TEST(NeoModelTest, NormalisationChangesTheOutput) {
  const ModelConfig c = testing::TinyModelConfig();
  NeoModel model(c, 4);
  const std::vector<DatasetSample> batch = {SampleFor(c, 2)};
  const auto before = model.RawOutputs(batch);
  InputNormalization n = InputNormalization::Identity(3.0);
  n.inertial_mean[5] = 2.0;
  model.set_normalization(n);
  EXPECT_NE(model.RawOutputs(batch), before);
}

TEST(NeoModelErrorTest, MissingAndCorruptFilesAreInputErrorsNamingTheFile) {
  const std::string missing = TempPath("missing.pt").string();
  EXPECT_THAT(ErrorOf([&] { NeoModel::Load(missing); }),
              HasSubstr(missing + ": model file not found"));
  const std::string garbage = TempPath("garbage.pt").string();
  std::ofstream(garbage) << "this is not a model";
  EXPECT_THAT(ErrorOf([&] { NeoModel::Load(garbage); }),
              HasSubstr(garbage + ": cannot load the model"));
  // A truncated model file.
  const std::string good = TempPath("good.pt").string();
  NeoModel(testing::TinyModelConfig(), 1).Save(good);
  const std::string truncated = TempPath("truncated.pt").string();
  fs::copy_file(good, truncated, fs::copy_options::overwrite_existing);
  fs::resize_file(truncated, fs::file_size(good) / 2);
  EXPECT_THAT(ErrorOf([&] { NeoModel::Load(truncated); }), HasSubstr(truncated + ": "));
}

TEST(NeoModelErrorTest, WeightsOfAnotherArchitectureAreAnInputError) {
  // The metadata of one architecture with the weights of another (a file assembled by hand, or
  // weights copied between runs of different configs).
  learning::ModelConfig wide = testing::TinyModelConfig();
  wide.encoder_channels = {4, 16};
  const std::string narrow_path = TempPath("narrow.pt").string();
  const std::string wide_path = TempPath("wide.pt").string();
  NeoModel(testing::TinyModelConfig(), 1).Save(narrow_path);
  NeoModel(wide, 1).Save(wide_path);
  torch::serialize::InputArchive narrow, wide_archive;
  narrow.load_from(narrow_path);
  wide_archive.load_from(wide_path);
  c10::IValue wide_meta, narrow_net;
  ASSERT_TRUE(wide_archive.try_read("neo_meta_json", wide_meta));
  ASSERT_TRUE(narrow.try_read("net", narrow_net));
  torch::serialize::OutputArchive mixed;
  mixed.write("neo_meta_json", wide_meta);
  mixed.write("net", narrow_net);
  const std::string mixed_path = TempPath("mixed.pt").string();
  mixed.save_to(mixed_path);
  const std::string error = ErrorOf([&] { NeoModel::Load(mixed_path); });
  EXPECT_THAT(error, HasSubstr(mixed_path + ": "));
  EXPECT_THAT(error, HasSubstr("architecture"));
}

TEST(ModelConfigTest, StrictJson) {
  ModelConfig c;
  const nlohmann::json bad = {{"encoder", "vgg"}};
  JsonObjectReader r(bad, "model.json");
  EXPECT_THAT(ErrorOf([&] { c.Read(&r); }), HasSubstr("model.json: encoder"));
  const nlohmann::json unknown = {{"layers", 3}};
  JsonObjectReader r2(unknown, "model.json");
  c.Read(&r2);
  EXPECT_THAT(ErrorOf([&] { r2.ExpectNoUnknownKeys(); }), HasSubstr("layers"));
}

// Found by fuzz/model_card_fuzzer (fuzz/regressions/model_card/): a piece count near INT_MAX
// was accepted and overflowed waypoint_values() / outputs_per_hypothesis() (UBSan); a layer
// width of 2^32 + 1 was read as 1.
TEST(ModelConfigTest, HugePieceCountsAndLayerWidthsAreErrors) {
  for (const int64_t piece_count : {int64_t{1073741825}, int64_t{1001}}) {
    ModelConfig c;
    const nlohmann::json json = {{"piece_count", piece_count}};
    JsonObjectReader r(json, "model.json");
    EXPECT_THAT(ErrorOf([&] { c.Read(&r); }),
                HasSubstr("model.json: piece_count: expected an integer in [1, 1000]"));
  }
  ModelConfig c;
  const nlohmann::json wide = {{"head_hidden", {48, 4294967297}}};
  JsonObjectReader r(wide, "model.json");
  EXPECT_THAT(ErrorOf([&] { c.Read(&r); }), HasSubstr("model.json: head_hidden"));
}

// libtorch's thread count is process-wide: the first setting holds, an equal one is a no-op, and a
// different one is refused rather than applied under every other user of the process.
TEST(TorchThreadsTest, TheProcessWideCountIsSetOnceAndNeverChangedUnderneath) {
  ConfigureTorchThreads(1);
  ConfigureTorchThreads(1);
  EXPECT_THAT(ErrorOf<InputError>([] { ConfigureTorchThreads(2); }),
              HasSubstr("already uses 1 intra-op thread(s)"));
  EXPECT_THAT(ErrorOf<InputError>([] { ConfigureTorchThreads(0); }), HasSubstr("expected >= 1"));
}

}  // namespace
}  // namespace warmstart::learning
