#include "learning/neural_initializer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "apps/builtin_initializers.h"
#include "common/error.h"
#include "learning/dataset.h"
#include "learning/model.h"
#include "planning/guess_shapes.h"
#include "planning/planner.h"
#include "tests/support/error_of.h"
#include "tests/support/tiny_model.h"

namespace warmstart {
namespace {

using ::testing::HasSubstr;

using testing::ErrorOf;

Observation YawedObservation(const DepthImage* depth) {
  Observation obs;
  obs.T_world_body.linear() = Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  obs.body_velocity = Eigen::Vector3d(0.6, 0, 0);
  obs.start.position = Eigen::Vector3d(1, 1, 2);
  obs.start.velocity = obs.T_world_body.linear() * obs.body_velocity;
  obs.target.position = Eigen::Vector3d(4, 4, 2);
  obs.target.velocity = Eigen::Vector3d(0.5, 0.5, 0);
  obs.depth = depth;
  return obs;
}

TEST(NeuralInitializerTest, BothEntriesAreRegisteredAndOnlyNeuralRawSkipsTheOptimizer) {
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  ASSERT_TRUE(registry.Contains("neural"));
  ASSERT_TRUE(registry.Contains("neural-raw"));
  EXPECT_TRUE(registry.Info("neural").available);
  EXPECT_TRUE(registry.Info("neural").optimize_candidates);
  EXPECT_FALSE(registry.Info("neural-raw").optimize_candidates);
  EXPECT_EQ(registry.Info("neural").default_config["model_path"], "models/neo-poles.pt");
}

TEST(NeuralInitializerTest, AMissingModelFailsAtCreationNamingTheFile) {
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  for (const char* name : {"neural", "neural-raw"}) {
    const std::string error = ErrorOf([&] {
      registry.Make(name, {{"model_path", "no/such/model.pt"}}, "--params");
    });
    EXPECT_THAT(error, HasSubstr("no/such/model.pt: model file not found"));
    EXPECT_THAT(error, HasSubstr("warmstart train"));
  }
  EXPECT_THAT(ErrorOf([&] {
                registry.Make("neural", {{"modle_path", "x.pt"}}, "--params");
              }),
              HasSubstr("--params: modle_path: unknown key"));
}

TEST(NeuralInitializerTest, ACorruptModelFailsAtCreationNamingTheFile) {
  const std::string path = ::testing::TempDir() + "/corrupt-neo.pt";
  std::ofstream(path) << "PK\x03\x04 not really";
  NeuralConfig config;
  config.model_path = path;
  EXPECT_THAT(ErrorOf([&] { NeuralInitializer init(config); }), HasSubstr(path + ": "));
}

TEST(NeuralInitializerTest, ThePredictionIsTheModelsBodyFramePredictionMovedToTheWorld) {
  NeuralConfig config;
  config.model_path = testing::TinyModelPath();
  const NeuralInitializer init(config);
  DepthImage depth;
  depth.depth_m.assign(640 * 480, 3.0f);
  const Observation obs = YawedObservation(&depth);
  const InitResult result = init.Initialize(obs, Deadline::Never());
  ASSERT_EQ(result.status, InitStatus::kOk) << result.message;
  ASSERT_EQ(result.candidates.size(), 1u);
  EXPECT_EQ(result.metrics.count("inference_ms"), 1u);
  EXPECT_EQ(result.metrics.at("depth_missing"), 0.0);

  ASSERT_NE(init.model(), nullptr);
  const auto& model = *init.model();
  const auto body = model.Predict(learning::DownsampleDepth(&depth, model.config().depth_input),
                                  learning::InertialVector(obs));
  const Eigen::MatrixXd expected = learning::WaypointsToWorld(obs, body[0].waypoints);
  EXPECT_TRUE(result.candidates[0].waypoints.isApprox(expected, 1e-12));
  EXPECT_TRUE(result.candidates[0].durations_s.isApprox(body[0].durations_s, 1e-12));
  // A different image gives a different answer (the depth branch is wired in).
  DepthImage near = depth;
  for (size_t i = 0; i < near.depth_m.size() / 2; ++i) near.depth_m[i] = 0.5f;
  const Observation obs_near = YawedObservation(&near);
  EXPECT_FALSE(init.Initialize(obs_near, Deadline::Never())
                   .candidates[0]
                   .waypoints.isApprox(result.candidates[0].waypoints));
}

// The ablations take one part of the prediction and the other from the uniform guess.
TEST(NeuralInitializerTest, SpaceOnlyAndTimeOnlyTakeOnePartOfThePrediction) {
  DepthImage depth;
  depth.depth_m.assign(640 * 480, 3.0f);
  const Observation obs = YawedObservation(&depth);
  NeuralConfig config;
  config.model_path = testing::TinyModelPath();
  const InitialGuess both = NeuralInitializer(config).Initialize(obs, Deadline::Never()).candidates[0];
  const InitialGuess uniform = UniformGuess(obs);
  config.use = "waypoints";
  const InitialGuess space =
      NeuralInitializer(config).Initialize(obs, Deadline::Never()).candidates[0];
  EXPECT_TRUE(space.waypoints.isApprox(both.waypoints, 1e-12));
  EXPECT_TRUE(space.durations_s.isApprox(uniform.durations_s, 1e-12));
  config.use = "durations";
  const InitialGuess time =
      NeuralInitializer(config).Initialize(obs, Deadline::Never()).candidates[0];
  EXPECT_TRUE(time.waypoints.isApprox(uniform.waypoints, 1e-12));
  EXPECT_TRUE(time.durations_s.isApprox(both.durations_s, 1e-12));
  EXPECT_FALSE(both.durations_s.isApprox(uniform.durations_s, 1e-6));  // the test can fail
  // Written only when set; another value names the key and the choices.
  EXPECT_FALSE(WriteJson(NeuralConfig{}).contains("use"));
  EXPECT_EQ(WriteJson(config)["use"], "durations");
  NeuralConfig bad;
  EXPECT_THAT(ErrorOf([&] { ApplyJson({{"use", "space"}}, "p.json", &bad); }),
              HasSubstr("use"));
}

TEST(NeuralInitializerTest, AProblemOfAnotherShapeFailsWithAReason) {
  NeuralConfig config;
  config.model_path = testing::TinyModelPath();
  const NeuralInitializer init(config);
  Observation obs = YawedObservation(nullptr);
  obs.piece_count = 5;
  const InitResult result = init.Initialize(obs, Deadline::Never());
  EXPECT_EQ(result.status, InitStatus::kFailed);
  EXPECT_THAT(result.message, HasSubstr("M=3 D=2"));
}

TEST(NeuralInitializerTest, MaxCandidatesLimitsTheHypotheses) {
  learning::ModelConfig c = testing::TinyModelConfig();
  c.hypotheses = 4;
  const std::string path = ::testing::TempDir() + "/neo-k4.pt";
  learning::NeoModel(c, 3).Save(path);
  NeuralConfig config;
  config.model_path = path;
  EXPECT_EQ(NeuralInitializer(config)
                .Initialize(YawedObservation(nullptr), Deadline::Never())
                .candidates.size(),
            4u);
  config.max_candidates = 2;
  EXPECT_EQ(NeuralInitializer(config)
                .Initialize(YawedObservation(nullptr), Deadline::Never())
                .candidates.size(),
            2u);
}

TEST(ResolveModelPathTest, RelativePathsFallBackToTheSourceTree) {
  // The test binaries run with WARMSTART_SOURCE_DIR set; a file that exists there resolves.
  EXPECT_THAT(ResolveModelPath("CMakeLists.txt"), HasSubstr("CMakeLists.txt"));
  EXPECT_THAT(ErrorOf([] { ResolveModelPath("models/none.pt"); }), HasSubstr("looked at"));
}

}  // namespace
}  // namespace warmstart
