#include "planning/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "apps/builtin_initializers.h"
#include "common/error.h"
#include "initializers/uniform_initializer.h"
#include "tests/support/error_of.h"

namespace warmstart {
namespace {

using testing::ErrorOf;

using ::testing::HasSubstr;

TEST(RegistryTest, BuiltinsAreSortedAndMakeable) {
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  const auto names = registry.Names();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const auto& name : {"astar", "multistart", "previous", "uniform"}) {
    ASSERT_TRUE(registry.Contains(name)) << name;
    EXPECT_FALSE(registry.Info(name).summary.empty());
    EXPECT_TRUE(registry.Info(name).default_config.is_object());
    // The defaults are a valid config.
    EXPECT_NE(registry.Make(name, registry.Info(name).default_config), nullptr) << name;
  }
}

TEST(RegistryTest, DuplicateNameIsRejected) {
  InitializerRegistry registry;
  registry.Add(UniformInitializerInfo());
  EXPECT_THAT(ErrorOf<std::exception>([&] { registry.Add(UniformInitializerInfo()); }),
              HasSubstr("\"uniform\" is already registered"));
}

TEST(RegistryTest, UnknownNameListsTheKnownOnes) {
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  EXPECT_THAT(ErrorOf<std::exception>([&] { registry.Make("nope"); }),
              HasSubstr("unknown initializer \"nope\" (known: astar, multistart"));
}

TEST(RegistryTest, UnknownNameOffersTheNearMissAndHintsAtPlugins) {
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  const std::string error = ErrorOf<std::exception>([&] { registry.Make("unifrom"); });
  EXPECT_THAT(error, HasSubstr("unknown initializer \"unifrom\", did you mean \"uniform\"? "
                               "(known: astar,"));
  EXPECT_THAT(error, HasSubstr("); is it from a plugin? pass --plugin LIB"));
}

TEST(RegistryTest, MalformedConfigNamesSourceAndKey) {
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  EXPECT_THAT(ErrorOf<std::exception>([&] { registry.Make("astar", {{"clearance_m", -1}}, "sweep.json"); }),
              HasSubstr("sweep.json: clearance_m: expected a number >= 0"));
  EXPECT_THAT(ErrorOf<std::exception>([&] { registry.Make("uniform", {{"speed", 2}}, "sweep.json"); }),
              HasSubstr("sweep.json: speed: unknown key"));
  EXPECT_THAT(ErrorOf<std::exception>([&] { registry.Make("multistart", {{"offsets_m", "wide"}}, "x"); }),
              HasSubstr("x: offsets_m: expected an array"));
  // Params read from inside a file name their key path there.
  EXPECT_THAT(ErrorOf<std::exception>([&] {
                registry.Make("astar", {{"resolution", 1}}, "sweep.json", "planners[1].params");
              }),
              HasSubstr("sweep.json: planners[1].params.resolution: unknown key, did you mean "
                        "\"resolution_m\"?"));
}

TEST(RegistryTest, UnavailableInitializerSaysWhy) {
  InitializerRegistry registry;
  InitializerInfo info = UniformInitializerInfo();
  info.name = "needs-gpu";
  info.available = false;
  info.unavailable_reason = "built without CUDA";
  registry.Add(info);
  EXPECT_THAT(ErrorOf<std::exception>([&] { registry.Make("needs-gpu"); }),
              HasSubstr("\"needs-gpu\" is not available: built without CUDA"));
}

TEST(PluginTest, LoadsAndRegisters) {
  InitializerRegistry registry;
  LoadInitializerPlugin(GOOD_PLUGIN_PATH, &registry);
  ASSERT_TRUE(registry.Contains("plugin-uniform"));
  EXPECT_NE(registry.Make("plugin-uniform"), nullptr);
}

TEST(PluginTest, LibraryWithoutEntryPointIsAClearError) {
  InitializerRegistry registry;
  EXPECT_THAT(ErrorOf<std::exception>([&] { LoadInitializerPlugin(BAD_PLUGIN_PATH, &registry); }),
              HasSubstr("not a warmstart plugin"));
  EXPECT_THAT(ErrorOf<std::exception>([&] { LoadInitializerPlugin("/nonexistent/libx.so", &registry); }),
              HasSubstr("/nonexistent/libx.so: cannot load plugin"));
}

}  // namespace
}  // namespace warmstart
