// One contract every registered initializer must honour, run over every name in the registry.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "apps/builtin_initializers.h"
#include "apps/cli.h"
#include "planning/planner.h"
#include "planning/registry.h"
#include "tests/support/disc_map.h"
#ifdef WARMSTART_TEST_HAVE_TORCH
#include "tests/support/tiny_model.h"
#endif

namespace warmstart {
namespace {

struct ContractCase {
  std::string label;
  testing::DiscMap map;
};

std::vector<ContractCase> Cases() {
  std::vector<testing::DiscMap::Disc> wall;
  for (double y = -1.5; y <= 1.5; y += 0.3) wall.push_back({2.5, y, 0.2});
  return {
      {"free space", testing::DiscMap({})},
      {"one wall", testing::DiscMap(wall)},
      {"poles", testing::DiscMap({{1.5, 0.3, 0.3}, {2.6, -0.6, 0.4}, {3.4, 0.9, 0.25},
                                  {4.2, -0.2, 0.3}, {2.0, 2.0, 0.5}})},
  };
}

Observation MakeObservation(const MapView* map, const Trajectory* previous) {
  Observation obs;
  obs.start.position = Eigen::Vector3d(0, 0, 2);
  obs.start.velocity = Eigen::Vector3d(0.6, 0.1, 0);
  obs.target.position = Eigen::Vector3d(5, 0.2, 2);
  obs.target.velocity = Eigen::Vector3d(0.8, 0, 0);
  obs.map = map;
  obs.previous = previous;
  obs.previous_time_at_start_s = 1.0;
  obs.seed = 17;
  return obs;
}

void ExpectValidCandidates(const Observation& obs, const InitResult& result,
                           const std::string& where) {
  if (result.status != InitStatus::kOk) {
    EXPECT_FALSE(result.message.empty()) << where << ": a failure must say why";
    return;
  }
  ASSERT_FALSE(result.candidates.empty()) << where;
  for (const auto& c : result.candidates) {
    EXPECT_EQ(c.waypoints.rows(), obs.dimension) << where;
    EXPECT_EQ(c.waypoints.cols(), obs.piece_count - 1) << where;
    ASSERT_EQ(c.durations_s.size(), obs.piece_count) << where;
    EXPECT_TRUE(c.waypoints.allFinite()) << where;
    EXPECT_TRUE(c.durations_s.allFinite()) << where;
    for (int i = 0; i < obs.piece_count; ++i) {
      EXPECT_GE(c.durations_s(i), obs.min_piece_duration_s) << where;
      EXPECT_LE(c.durations_s(i), obs.max_piece_duration_s) << where;
    }
  }
}

bool SameResult(const InitResult& a, const InitResult& b) {
  if (a.status != b.status || a.candidates.size() != b.candidates.size()) return false;
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    if (a.candidates[i].waypoints != b.candidates[i].waypoints ||
        a.candidates[i].durations_s != b.candidates[i].durations_s) {
      return false;
    }
  }
  return true;
}

// The params each initializer runs the contract with: its defaults, except that the learned
// initializers get a tiny randomly initialised model (the default model file may not exist).
nlohmann::json ContractParams(const std::string& name) {
#ifdef WARMSTART_TEST_HAVE_TORCH
  if (name == "neural" || name == "neural-raw") return {{"model_path", testing::TinyModelPath()}};
#endif
  (void)name;
  return nlohmann::json::object();
}

// The built-in initializers, then those of the plugins named in $WARMSTART_CONTRACT_PLUGINS
// (':'-separated; C++ libraries or Python files, as the CLI's --plugin), so that the same suite
// runs a plugin's initializers (tests/python/CMakeLists.txt runs it over Python ones).
void RegisterUnderTest(InitializerRegistry* registry) {
  RegisterBuiltinInitializers(registry);
  const char* plugins = std::getenv("WARMSTART_CONTRACT_PLUGINS");
  if (plugins == nullptr) return;
  std::stringstream list(plugins);
  for (std::string path; std::getline(list, path, ':');) {
    if (!path.empty()) apps::LoadPlugin(path, registry);
  }
}

class InitializerContractTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { RegisterUnderTest(&registry_); }
  std::unique_ptr<Initializer> MakeUnderTest() const {
    return registry_.Make(GetParam(), ContractParams(GetParam()));
  }
  InitializerRegistry registry_;
};

TEST_P(InitializerContractTest, FiniteCandidatesOfTheRightShapeOnEveryProblem) {
  const auto initializer = MakeUnderTest();
  for (auto& c : Cases()) {
    for (int dim : {2, 3}) {
      for (int pieces : {1, 3, 5}) {
        // A previous plan through the same problem, for initializers that use one.
        Observation seed_obs = MakeObservation(&c.map, nullptr);
        seed_obs.start.position.x() = -1.0;
        seed_obs.dimension = dim;
        seed_obs.piece_count = pieces;
        Planner planner("uniform", registry_.Make("uniform"),
                        optimizer::MincoOptimizer(optimizer::OptimizerConfig{}));
        seed_obs.target.position.x() = 4.5;
        const PlanResult previous = planner.Plan(seed_obs, Deadline::Never());
        ASSERT_TRUE(previous.ok);

        Observation obs = MakeObservation(&c.map, &previous.trajectory);
        obs.dimension = dim;
        obs.piece_count = pieces;
        const std::string where = GetParam() + " on " + c.label + " D=" + std::to_string(dim) +
                                  " M=" + std::to_string(pieces);
        ExpectValidCandidates(obs, initializer->Initialize(obs, Deadline::Never()), where);
      }
    }
  }
}

TEST_P(InitializerContractTest, HonoursAnExpiredDeadline) {
  const auto initializer = MakeUnderTest();
  auto cases = Cases();
  const Observation obs = MakeObservation(&cases[2].map, nullptr);
  const auto start = std::chrono::steady_clock::now();
  const InitResult result = initializer->Initialize(obs, Deadline::Expired());
  const double elapsed_ms = std::chrono::duration<double, std::milli>(
                                std::chrono::steady_clock::now() - start).count();
  // Either it answers at once (constant-time initializers) or it reports the timeout.
  EXPECT_TRUE(result.status == InitStatus::kOk || result.status == InitStatus::kTimeout)
      << ToString(result.status);
  EXPECT_LT(elapsed_ms, 1000.0);
  ExpectValidCandidates(obs, result, GetParam() + " with an expired deadline");
}

TEST_P(InitializerContractTest, SameSeedSameOutput) {
  const auto initializer = MakeUnderTest();
  auto cases = Cases();
  const Observation obs = MakeObservation(&cases[2].map, nullptr);
  EXPECT_TRUE(SameResult(initializer->Initialize(obs, Deadline::Never()),
                         initializer->Initialize(obs, Deadline::Never())));
}

// A flight renders the observation's image only for initializers that read it, so one that says
// it does not must answer the same whatever the image, or without one.
TEST_P(InitializerContractTest, OneThatDoesNotReadDepthIgnoresIt) {
  const auto initializer = MakeUnderTest();
  auto cases = Cases();
  const Observation without = MakeObservation(&cases[2].map, nullptr);
  DepthImage open_space, near_wall;
  for (DepthImage* image : {&open_space, &near_wall}) {
    image->intrinsics = CameraIntrinsics{64, 48, 32.0, 32.0, 32.0, 24.0};
  }
  open_space.depth_m.assign(64 * 48, DepthImage::kNoReturn);
  near_wall.depth_m.assign(64 * 48, 0.6f);
  Observation with_open = without, with_wall = without;
  with_open.depth = &open_space;
  with_wall.depth = &near_wall;
  const InitResult a = initializer->Initialize(without, Deadline::Never());
  const InitResult b = initializer->Initialize(with_open, Deadline::Never());
  const InitResult c = initializer->Initialize(with_wall, Deadline::Never());
  if (initializer->ReadsDepth()) {
    GTEST_SKIP() << GetParam() << " reads the depth image";
  }
  EXPECT_TRUE(SameResult(a, b)) << GetParam() << " says it does not read depth";
  EXPECT_TRUE(SameResult(a, c)) << GetParam() << " says it does not read depth";
}

TEST_P(InitializerContractTest, ItsCandidatesOptimize) {
  auto cases = Cases();
  const Observation obs = MakeObservation(&cases[2].map, nullptr);
  const bool optimize = registry_.Info(GetParam()).optimize_candidates;
  Planner planner(GetParam(), MakeUnderTest(),
                  optimizer::MincoOptimizer(optimizer::OptimizerConfig{}), optimize);
  const PlanResult result = planner.Plan(obs, Deadline::Never());
  ASSERT_TRUE(result.ok);
  if (GetParam().rfind("neural", 0) == 0) {
    EXPECT_FALSE(result.used_fallback) << result.init.message;  // a model always answers
  }
  if (optimize) {
    EXPECT_EQ(result.optimization.candidates.size(), result.guesses.size());
  } else {
    // An NN-only planner flies its first candidate as it is.
    EXPECT_TRUE(result.optimization.candidates.empty());
    EXPECT_FALSE(result.trajectory.empty());
    EXPECT_EQ(result.trajectory.piece_count(), obs.piece_count);
  }
}

std::vector<std::string> AllNames() {
  InitializerRegistry registry;
  RegisterUnderTest(&registry);
  std::vector<std::string> names;
  for (const auto& name : registry.Names()) {
    if (registry.Info(name).available) names.push_back(name);
  }
  return names;
}

#ifdef WARMSTART_TEST_HAVE_TORCH
// The learned initializers are in the suite (not silently skipped as unavailable).
TEST(InitializerContractCoverageTest, TheLearnedInitializersAreCovered) {
  const auto names = AllNames();
  for (const char* name : {"neural", "neural-raw"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
}
#endif

INSTANTIATE_TEST_SUITE_P(EveryRegisteredInitializer, InitializerContractTest,
                         ::testing::ValuesIn(AllNames()),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& ch : name) if (!isalnum(ch)) ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace warmstart
