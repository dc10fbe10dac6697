// Every config type of the project through its one declaration (common/config_archive.h): what
// is written reads back to the same config, every field reads from the key it is written to,
// and every key is strict (a wrong type or an unknown key is an InputError naming the key).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "common/config_archive.h"
#include "common/error.h"
#include "initializers/astar_initializer.h"
#include "initializers/multistart_initializer.h"
#include "initializers/ompl_initializer.h"
#include "initializers/previous_initializer.h"
#include "initializers/uniform_initializer.h"
#include "learning/dataset.h"
#include "learning/model.h"
#include "learning/neural_initializer.h"
#include "learning/trainer.h"
#include "mapping/mapping_config.h"
#include "optimizer/optimizer.h"
#include "planning/planner.h"
#include "sensors/depth_camera.h"
#include "sim/controller.h"
#include "sim/flight_config.h"
#include "sim/quadrotor.h"

namespace warmstart {
namespace {

using ::testing::HasSubstr;

template <class T>
T Defaults() {
  return T{};
}
template <>
learning::InputNormalization Defaults() {  // statistics have no defaults
  return learning::InputNormalization::Identity(6.0);
}

// JSON pointers ("/flight/timeout_s") of every leaf of `json`; arrays count as leaves.
void Leaves(const nlohmann::json& json, const std::string& pointer,
            std::vector<std::string>* out) {
  if (json.is_object()) {
    for (auto it = json.begin(); it != json.end(); ++it) {
      Leaves(it.value(), pointer + "/" + it.key(), out);
    }
  } else {
    out->push_back(pointer);
  }
}

// A different value of the same type that every field's bounds still accept.
nlohmann::json Perturbed(const nlohmann::json& value) {
  if (value.is_boolean()) return !value.get<bool>();
  if (value.is_number_unsigned()) return value.get<uint64_t>() + 1;
  if (value.is_number_integer()) return value.get<int64_t>() + 1;
  if (value.is_number()) return value.get<double>() + 0.5;
  if (value.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : value) out.push_back(Perturbed(x));
    return out;
  }
  return value;  // strings (names and paths): left alone
}

template <class T>
class ConfigRoundTripTest : public ::testing::Test {};

using ConfigTypes =
    ::testing::Types<optimizer::OptimizerConfig, mapping::MappingConfig, sim::FlightConfig,
                     sim::VehicleParams, sim::ControllerGains, sim::IrisParams, sim::Px4Params,
                     sim::WindConfig, sensors::CameraConfig, RetryPolicy,
                     AstarConfig, OmplConfig, MultistartConfig, PreviousConfig, UniformConfig,
                     NeuralConfig, learning::ModelConfig, learning::InputNormalization,
                     learning::DepthInputConfig, learning::TrainConfig>;
TYPED_TEST_SUITE(ConfigRoundTripTest, ConfigTypes);

TYPED_TEST(ConfigRoundTripTest, WhatIsWrittenReadsBackTheSame) {
  const nlohmann::json written = WriteJson(Defaults<TypeParam>());
  ASSERT_TRUE(written.is_object());
  ASSERT_FALSE(written.empty());
  TypeParam read = Defaults<TypeParam>();
  ApplyJson(written, "config.json", &read);
  EXPECT_EQ(WriteJson(read), written);
  // Applied over a config whose every field differs, it restores every field.
  std::vector<std::string> leaves;
  Leaves(written, "", &leaves);
  nlohmann::json all_changed = written;
  for (const auto& leaf : leaves) {
    const nlohmann::json::json_pointer p(leaf);
    all_changed[p] = Perturbed(written[p]);
  }
  TypeParam changed = Defaults<TypeParam>();
  ApplyJson(all_changed, "changed.json", &changed);
  ASSERT_EQ(WriteJson(changed), all_changed);
  ApplyJson(written, "config.json", &changed);
  EXPECT_EQ(WriteJson(changed), written);
}

TYPED_TEST(ConfigRoundTripTest, EveryFieldReadsFromTheKeyItIsWrittenTo) {
  const nlohmann::json written = WriteJson(Defaults<TypeParam>());
  std::vector<std::string> leaves;
  Leaves(written, "", &leaves);
  int changed = 0;
  for (const auto& leaf : leaves) {
    const nlohmann::json::json_pointer p(leaf);
    nlohmann::json patch = written;
    patch[p] = Perturbed(written[p]);
    if (patch == written) continue;  // a string
    TypeParam config = Defaults<TypeParam>();
    ApplyJson(patch, "config.json", &config);
    // Only that key changed, and to the value given.
    EXPECT_EQ(WriteJson(config), patch) << leaf;
    ++changed;
  }
  EXPECT_GT(changed, 0);
}

TYPED_TEST(ConfigRoundTripTest, WrongTypesAndUnknownKeysNameTheKey) {
  const nlohmann::json written = WriteJson(Defaults<TypeParam>());
  std::vector<std::string> leaves;
  Leaves(written, "", &leaves);
  for (const auto& leaf : leaves) {
    const nlohmann::json::json_pointer p(leaf);
    nlohmann::json patch = written;
    patch[p] = written[p].is_string() ? nlohmann::json(12345) : nlohmann::json("twelve");
    TypeParam config = Defaults<TypeParam>();
    const nlohmann::json before = WriteJson(config);
    std::string dotted = leaf.substr(1);
    std::replace(dotted.begin(), dotted.end(), '/', '.');
    try {
      ApplyJson(patch, "config.json", &config);
      ADD_FAILURE() << leaf << ": a wrong type was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("config.json: " + dotted)) << leaf;
    }
    EXPECT_EQ(WriteJson(config), before) << leaf << ": a failed read changed the config";
  }
  // An unknown key, at the top and in every nested object.
  std::vector<std::string> objects = {""};
  for (auto it = written.begin(); it != written.end(); ++it) {
    if (it.value().is_object()) objects.push_back("/" + it.key());
  }
  for (const auto& object : objects) {
    nlohmann::json patch = written;
    patch[nlohmann::json::json_pointer(object + "/no_such_key")] = 1;
    std::string dotted = object.empty() ? "no_such_key" : object.substr(1) + ".no_such_key";
    TypeParam config = Defaults<TypeParam>();
    try {
      ApplyJson(patch, "config.json", &config);
      ADD_FAILURE() << object << ": an unknown key was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("config.json: " + dotted + ": unknown key")) << object;
    }
  }
}

TEST(KeyValuePatchTest, NestsTheKeyAndParsesTheValue) {
  std::string key;
  EXPECT_EQ(KeyValuePatch("flight.timeout_s=5", "--set", 2, "section.key", "", &key),
            (nlohmann::json{{"flight", {{"timeout_s", 5}}}}));
  EXPECT_EQ(key, "flight.timeout_s");
  EXPECT_EQ(KeyValuePatch("unknown_policy=occupied", "--set", 1, "key", "", &key),
            (nlohmann::json{{"unknown_policy", "occupied"}}));
  EXPECT_EQ(KeyValuePatch("a.b=[1, 2]", "--set", 2, "section.key", "", &key),
            (nlohmann::json{{"a", {{"b", {1, 2}}}}}));
  auto error_of = [](const std::string& item, int parts) {
    std::string key;
    try {
      KeyValuePatch(item, "--set", parts, parts == 2 ? "section.key" : "key", " (help)", &key);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of("flight.timeout_s", 2), HasSubstr("--set: expected section.key=value"));
  EXPECT_THAT(error_of("=3", 2), HasSubstr("expected section.key=value"));
  EXPECT_THAT(error_of("timeout_s=3", 2),
              HasSubstr("--set: timeout_s: expected a key of the form section.key (help)"));
  EXPECT_THAT(error_of("a..b=3", 2), HasSubstr("a key of the form"));
  EXPECT_THAT(error_of("a.b=3", 1), HasSubstr("a key of the form key"));
}

}  // namespace
}  // namespace warmstart
