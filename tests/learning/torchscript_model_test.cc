// The `neural` initializer on TorchScript modules: modules written here in C++ with
// torch::jit::Module::define and Module::save (the same file format as Python's
// torch.jit.save), each with a model card beside it. tests/python/test_learning.py checks the
// export of the shipped model from Python.
#include "learning/torchscript_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/script.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "apps/builtin_initializers.h"
#include "common/json_reader.h"
#include "learning/model_interface.h"
#include "learning/neural_initializer.h"
#include "planning/guess_shapes.h"
#include "tests/support/error_of.h"

namespace warmstart {
namespace {

using ::testing::HasSubstr;
using testing::ErrorOf;

// forward(depth, inertial) for M = 3, D = 2: the straight line to the body-frame target
// (inertial[18:20]) and taus of 0.
constexpr char kStraightLine[] = R"JIT(
def forward(self, depth, inertial):
    t = inertial[:, 18:20]
    return torch.cat([t / 3.0, t * (2.0 / 3.0), torch.zeros([inertial.size(0), 3])], 1)
)JIT";

// What the module is fed: the mean depth and the first six inertial values.
constexpr char kEcho[] = R"JIT(
def forward(self, depth, inertial):
    return torch.cat([depth.mean(dim=[1, 2, 3]).unsqueeze(1), inertial[:, 0:6]], 1)
)JIT";

// Zero offsets, then durations of 1, 2 and 3 s (for waypoint_residual and "seconds").
constexpr char kResidualSeconds[] = R"JIT(
def forward(self, depth, inertial):
    z = torch.zeros([inertial.size(0), 4])
    return torch.cat([z, torch.tensor([[1.0, 2.0, 3.0]]).expand(inertial.size(0), 3)], 1)
)JIT";

class TorchScriptModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("warmstart-torchscript-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // Writes NAME.pt (the module `source`) and, unless `card` is null, NAME.json.
  std::string Write(const std::string& name, const char* source, const nlohmann::json& card) {
    torch::jit::Module module("__torch__.TestNet");
    module.define(source);
    const std::string path = (dir_ / (name + ".pt")).string();
    module.save(path);
    if (!card.is_null()) WriteJsonFile(learning::ModelCardPath(path), card);
    return path;
  }

  static nlohmann::json Card(const learning::TorchScriptInterface& interface) {
    return {{"schema", "warmstart.model-card/1"},
            {"command_line", "python3 train.py"},
            {"torchscript", interface.ToJson()}};
  }

  static learning::TorchScriptInterface SmallInterface() {
    learning::TorchScriptInterface i;
    i.depth_input.width_px = 16;
    i.depth_input.height_px = 12;
    return i;
  }

  static Observation YawedObservation() {
    Observation obs;
    obs.T_world_body.linear() =
        Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    obs.body_velocity = Eigen::Vector3d(0.6, 0, 0);
    obs.start.position = Eigen::Vector3d(1, 1, 2);
    obs.start.velocity = obs.T_world_body.linear() * obs.body_velocity;
    obs.target.position = Eigen::Vector3d(4, 4, 2);
    return obs;
  }

  std::filesystem::path dir_;
};

TEST_F(TorchScriptModelTest, TheNeuralInitializersRunAModuleWithACardBesideIt) {
  const std::string path = Write("line", kStraightLine, Card(SmallInterface()));
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  const Observation obs = YawedObservation();
  for (const char* name : {"neural", "neural-raw"}) {
    const auto init = registry.Make(name, {{"model_path", path}}, "--params");
    const InitResult result = init->Initialize(obs, Deadline::Never());
    ASSERT_EQ(result.status, InitStatus::kOk) << result.message;
    ASSERT_EQ(result.candidates.size(), 1u);
    // The body-frame straight line, back in the world, is the world's straight line.
    EXPECT_TRUE(result.candidates[0].waypoints.isApprox(StraightWaypoints(obs), 1e-6))
        << result.candidates[0].waypoints;
    const Eigen::VectorXd midpoint = Eigen::VectorXd::Constant(3, 2.75);  // tau 0 in [0.5, 5]
    EXPECT_TRUE(result.candidates[0].durations_s.isApprox(ClampDurations(obs, midpoint), 1e-12));
    EXPECT_EQ(result.metrics.count("inference_ms"), 1u);
  }
}

TEST_F(TorchScriptModelTest, TheModuleIsFedTheEncodedInputsNormalisedWhenTheCardSaysSo) {
  learning::TorchScriptInterface interface = SmallInterface();
  interface.hypotheses = 1;
  const Observation obs = YawedObservation();  // no depth: max range everywhere
  {
    const std::string path = Write("raw", kEcho, Card(interface));
    const auto model = learning::TorchScriptModel::Load(path, learning::ModelCardPath(path),
                                                        interface);
    const auto inputs = learning::EncodeNetworkInputs(obs, interface.depth_input, std::nullopt);
    const std::vector<float> raw = model.RawOutputs(inputs);
    EXPECT_FLOAT_EQ(raw[0], 6.0f);  // metres
    EXPECT_FLOAT_EQ(raw[1], 0.6f);  // body velocity x
  }
  learning::InputNormalization n = learning::InputNormalization::Identity(3.0);
  n.inertial_mean.fill(1.0);
  n.inertial_std.fill(2.0);
  interface.normalization = n;
  const std::string path = Write("normalised", kEcho, Card(interface));
  const auto read = learning::ReadTorchScriptCard(learning::ModelCardPath(path));
  ASSERT_TRUE(read && read->normalization);
  const auto model = learning::TorchScriptModel::Load(path, learning::ModelCardPath(path), *read);
  const auto inputs = learning::EncodeNetworkInputs(obs, read->depth_input, read->normalization);
  const std::vector<float> raw = model.RawOutputs(inputs);
  EXPECT_FLOAT_EQ(raw[0], 2.0f);                // 6 m / 3 m
  EXPECT_FLOAT_EQ(raw[1], (0.6f - 1.0f) / 2.0f);  // (x - mean) / std
  EXPECT_FLOAT_EQ(inputs.raw_inertial[0], 0.6f);
}

TEST_F(TorchScriptModelTest, ResidualWaypointsAndDurationsInSeconds) {
  learning::TorchScriptInterface interface = SmallInterface();
  interface.waypoint_residual = true;
  interface.durations = "seconds";
  const std::string path = Write("residual", kResidualSeconds, Card(interface));
  NeuralConfig config;
  config.model_path = path;
  const NeuralInitializer init(config);
  ASSERT_NE(init.torchscript_model(), nullptr);
  EXPECT_EQ(init.model(), nullptr);
  const Observation obs = YawedObservation();
  const InitResult result = init.Initialize(obs, Deadline::Never());
  ASSERT_EQ(result.status, InitStatus::kOk) << result.message;
  EXPECT_TRUE(result.candidates[0].waypoints.isApprox(StraightWaypoints(obs), 1e-6));
  EXPECT_TRUE(result.candidates[0].durations_s.isApprox(
      ClampDurations(obs, Eigen::Vector3d(1, 2, 3)), 1e-12));
}

TEST_F(TorchScriptModelTest, AProblemOfAnotherShapeFailsWithAReason) {
  const std::string path = Write("line", kStraightLine, Card(SmallInterface()));
  NeuralConfig config;
  config.model_path = path;
  const NeuralInitializer init(config);
  Observation obs = YawedObservation();
  obs.dimension = 3;
  const InitResult result = init.Initialize(obs, Deadline::Never());
  EXPECT_EQ(result.status, InitStatus::kFailed);
  EXPECT_THAT(result.message, HasSubstr("M=3 D=2, the problem has M=3 D=3"));
}

TEST_F(TorchScriptModelTest, ACardThatDoesNotFitItsModuleNamesTheCardAndKey) {
  NeuralConfig config;
  auto error_of = [&](const std::string& path) {
    config.model_path = path;
    return ErrorOf([&] { NeuralInitializer init(config); });
  };
  // Outputs: the module returns 7 values, the card says 2 x 7.
  learning::TorchScriptInterface two = SmallInterface();
  two.hypotheses = 2;
  std::string path = Write("k2", kStraightLine, Card(two));
  std::string error = error_of(path);
  EXPECT_THAT(error, HasSubstr(learning::ModelCardPath(path) + ": torchscript.output: the module"));
  EXPECT_THAT(error, HasSubstr("returns 7 values"));
  EXPECT_THAT(error, HasSubstr("= 14"));
  // M = 4 wants 2 x 3 + 4 = 10.
  learning::TorchScriptInterface m4 = SmallInterface();
  m4.piece_count = 4;
  path = Write("m4", kStraightLine, Card(m4));
  EXPECT_THAT(error_of(path), HasSubstr("= 10"));
  // An input size the module cannot take.
  constexpr char kFixedSize[] = R"JIT(
def forward(self, depth, inertial):
    return depth.view([1, 48 * 64])[:, 0:7]
)JIT";
  path = Write("fixed", kFixedSize, Card(SmallInterface()));
  error = error_of(path);
  EXPECT_THAT(error, HasSubstr(path + ": forward(depth [1, 1, 12, 16]"));
  EXPECT_THAT(error, HasSubstr(learning::ModelCardPath(path) + " (torchscript.input.depth)"));
}

TEST_F(TorchScriptModelTest, BadCardsAreRejectedNamingTheFileAndKey) {
  const nlohmann::json good = Card(SmallInterface());
  struct Case {
    std::function<void(nlohmann::json*)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json* c) { (*c)["torchscript"]["output"]["piece_cout"] = 3; },
       "torchscript.output.piece_cout: unknown key, did you mean \"piece_count\"?"},
      {[](nlohmann::json* c) { (*c)["torchscript"]["output"].erase("durations"); },
       "torchscript.output.durations: required key is missing"},
      {[](nlohmann::json* c) { (*c)["torchscript"]["output"]["dimension"] = 4; },
       "torchscript.output.dimension: expected 2 or 3, got 4"},
      {[](nlohmann::json* c) { (*c)["torchscript"]["output"]["durations"] = "tau"; },
       "torchscript.output.durations: expected"},
      {[](nlohmann::json* c) { (*c)["torchscript"]["output"]["max_piece_duration_s"] = 0.2; },
       "torchscript.output.max_piece_duration_s: expected a number > min_piece_duration_s"},
      {[](nlohmann::json* c) { (*c)["torchscript"]["input"]["depth"]["reduction"] = "max"; },
       "torchscript.input.depth.reduction"},
      {[](nlohmann::json* c) { (*c)["torchscript"]["input"]["depth"].erase("width_px"); },
       "torchscript.input.depth.width_px: required key is missing"},
      {[](nlohmann::json* c) { (*c)["torchscript"]["input"]["inertial"] = "mine/1"; },
       "torchscript.input.inertial: expected \"warmstart.inertial24/1\""},
      {[](nlohmann::json* c) {
         (*c)["torchscript"]["input"]["normalization"] = {{"depth_scale_m", 6.0}};
       },
       "torchscript.input.normalization.inertial_mean: required key is missing"},
      {[](nlohmann::json* c) { (*c)["torchscript"]["format"] = "onnx"; },
       "torchscript.format: expected \"warmstart.torchscript/1\""},
      {[](nlohmann::json* c) { (*c)["schema"] = "mine"; }, "schema: expected"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    nlohmann::json card = good;
    cases[i].edit(&card);
    const std::string path = Write("bad" + std::to_string(i), kStraightLine, card);
    NeuralConfig config;
    config.model_path = path;
    const std::string error = ErrorOf([&] { NeuralInitializer init(config); });
    EXPECT_THAT(error, HasSubstr(learning::ModelCardPath(path) + ": " + cases[i].message))
        << "case " << i;
  }
}

TEST_F(TorchScriptModelTest, AModuleWithoutItsCardOrACardWithoutAModuleIsAnError) {
  NeuralConfig config;
  config.model_path = Write("alone", kStraightLine, nullptr);
  std::string error = ErrorOf([&] { NeuralInitializer init(config); });
  EXPECT_THAT(error, HasSubstr(config.model_path + ": not a warmstart NEO model"));
  EXPECT_THAT(error, HasSubstr("needs its model card " + learning::ModelCardPath(config.model_path)));
  // Not a TorchScript file, with a card that says it is.
  config.model_path = (dir_ / "garbage.pt").string();
  std::ofstream(config.model_path) << "not a zip";
  WriteJsonFile(learning::ModelCardPath(config.model_path), Card(SmallInterface()));
  error = ErrorOf([&] { NeuralInitializer init(config); });
  EXPECT_THAT(error, HasSubstr(config.model_path + ": cannot load the TorchScript module"));
  // A card that is not JSON.
  config.model_path = Write("badjson", kStraightLine, nullptr);
  std::ofstream(learning::ModelCardPath(config.model_path)) << "{ torchscript";
  EXPECT_THAT(ErrorOf([&] { NeuralInitializer init(config); }),
              HasSubstr(learning::ModelCardPath(config.model_path)));
}

TEST_F(TorchScriptModelTest, TheInterfaceRoundTripsThroughJson) {
  learning::TorchScriptInterface i = SmallInterface();
  i.hypotheses = 3;
  i.waypoint_residual = true;
  i.normalization = learning::InputNormalization::Identity(5.0);
  const nlohmann::json card = Card(i);
  JsonObjectReader r(card, "card.json");
  JsonObjectReader ts = r.Object("torchscript");
  const learning::TorchScriptInterface back = learning::TorchScriptInterface::Read(&ts);
  EXPECT_EQ(back.ToJson(), i.ToJson());
  EXPECT_EQ(back.output_size(), 3 * 7);
  // A built-in model's card: normalisation and residual are inside NeoNet's forward.
  learning::ModelConfig c;
  c.waypoint_residual = true;
  const auto of = learning::TorchScriptInterface::OfModelConfig(c);
  EXPECT_FALSE(of.waypoint_residual);
  EXPECT_FALSE(of.normalization.has_value());
  EXPECT_EQ(of.output_size(), c.hypotheses * c.outputs_per_hypothesis());
}

}  // namespace
}  // namespace warmstart
