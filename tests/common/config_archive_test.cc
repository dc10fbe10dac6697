// The config archive's errors: every accepted key is listed (also the keys that are absent, read
// only under a condition, or nested), the near misses are offered, and key paths are kept.
#include "common/config_archive.h"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "tests/support/error_of.h"

namespace warmstart {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

using testing::ErrorOf;

struct Inner {
  double gain = 1;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("gain", &gain);
  }
};

// One key of each kind of Visit that reads nothing when its key is absent, and one key read only
// when given (as a sweep's "solves" or a flight's "retry").
struct Config {
  std::vector<uint64_t> world_seeds = {1};
  std::vector<int> counts = {1};
  uint64_t seed = 0;
  nlohmann::json flight = nlohmann::json::object();
  Inner inner;
  std::vector<Inner> entries;
  std::array<double, 2> range = {0, 1};
  std::vector<double> weights = {1};
  std::string retry = "off";

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("world_seeds", &world_seeds, NonEmpty());
    a->Visit("counts", &counts, NonEmpty(), AtLeast{0});
    a->Visit("seed", &seed);
    a->Visit("flight", &flight, AnyObject());
    a->Visit("inner", &inner);
    a->Visit("entries", &entries, NonEmpty());
    a->Visit("range", &range);
    a->Visit("weights", &weights, NonEmpty());
    if constexpr (Archive::kReading) {
      if (a->Has("retry")) a->Visit("retry", &retry);
    }
  }
};

std::string ErrorApplying(const nlohmann::json& patch, const std::string& path = "") {
  Config config;
  return ErrorOf([&] { ApplyJson(patch, "c.json", &config, path); });
}

TEST(ConfigArchiveTest, UnknownKeyListsEveryAcceptedKeyEvenAbsentOnes) {
  const std::string error = ErrorApplying({{"world_seed", {1}}});
  EXPECT_THAT(error, HasSubstr("c.json: world_seed: unknown key, did you mean \"world_seeds\"? "
                               "(known keys: counts, entries, flight, inner, range, retry, seed, "
                               "weights, world_seeds)"));
}

TEST(ConfigArchiveTest, NestedObjectsListTheirKeysAndKeepTheirPath) {
  EXPECT_THAT(ErrorApplying({{"inner", {{"gian", 2}}}}),
              HasSubstr("c.json: inner.gian: unknown key, did you mean \"gain\"? "
                        "(known keys: gain)"));
  EXPECT_THAT(ErrorApplying({{"entries", {{{"gain", 2}}, {{"gains", 2}}}}}),
              HasSubstr("c.json: entries[1].gains: unknown key, did you mean \"gain\"?"));
  // A patch read from inside a bigger file names its place there.
  EXPECT_THAT(ErrorApplying({{"retri", "paper"}}, "planners[1].overrides"),
              HasSubstr("c.json: planners[1].overrides.retri: unknown key, did you mean "
                        "\"retry\"?"));
}

TEST(ConfigArchiveTest, NoSuggestionForAFarMiss) {
  const std::string error = ErrorApplying({{"colour", 1}});
  EXPECT_THAT(error, HasSubstr("c.json: colour: unknown key (known keys: counts,"));
  EXPECT_THAT(error, ::testing::Not(HasSubstr("did you mean")));
}

// Optional fields: set only by a key that is given, checked with the field's options, written
// only when set.
struct Optionals {
  std::optional<int> count;
  std::optional<double> gap_m;
  std::optional<std::pair<double, double>> range_m;
  std::optional<Inner> inner;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("count", &count, AtLeast{1});
    a->Visit("gap_m", &gap_m, Positive());
    a->Visit("range_m", &range_m);
    a->Visit("inner", &inner);
  }
};

TEST(ConfigArchiveTest, AnAbsentOptionalKeyLeavesTheFieldUnset) {
  Optionals config;
  ApplyJson({{"count", 3}}, "o.json", &config);
  ASSERT_TRUE(config.count.has_value());
  EXPECT_EQ(*config.count, 3);
  EXPECT_FALSE(config.gap_m.has_value());
  EXPECT_FALSE(config.range_m.has_value());
  EXPECT_FALSE(config.inner.has_value());
  // A later patch without the key keeps the value set before.
  ApplyJson({{"gap_m", 0.5}}, "o.json", &config);
  EXPECT_EQ(config.count, 3);
  EXPECT_EQ(config.gap_m, 0.5);
}

TEST(ConfigArchiveTest, APresentOptionalKeyIsReadAsItsType) {
  Optionals config;
  ApplyJson({{"range_m", {0.5, 0.8}}, {"inner", {{"gain", 4}}}}, "o.json", &config);
  ASSERT_TRUE(config.range_m.has_value());
  EXPECT_EQ(config.range_m->first, 0.5);
  EXPECT_EQ(config.range_m->second, 0.8);
  ASSERT_TRUE(config.inner.has_value());
  EXPECT_EQ(config.inner->gain, 4);
}

TEST(ConfigArchiveTest, AnInvalidOptionalValueNamesTheKeyAndKeepsTheConfig) {
  Optionals config;
  const auto error_of = [&](const nlohmann::json& patch) {
    return ErrorOf([&] { ApplyJson(patch, "o.json", &config, "scenes[2].overrides"); });
  };
  EXPECT_THAT(error_of({{"count", 0}}),
              HasSubstr("o.json: scenes[2].overrides.count: expected an integer >= 1, got 0"));
  EXPECT_THAT(error_of({{"gap_m", -1}}),
              HasSubstr("o.json: scenes[2].overrides.gap_m: expected a number > 0"));
  EXPECT_THAT(error_of({{"range_m", {1, 2, 3}}}),
              HasSubstr("o.json: scenes[2].overrides.range_m: expected an array of 2 finite "
                        "numbers"));
  EXPECT_THAT(error_of({{"inner", {{"gian", 1}}}}),
              HasSubstr("o.json: scenes[2].overrides.inner.gian: unknown key"));
  EXPECT_THAT(error_of({{"cont", 1}}),
              HasSubstr("(known keys: count, gap_m, inner, range_m)"));
  EXPECT_FALSE(config.count.has_value());
}

TEST(ConfigArchiveTest, AnOptionalIsWrittenOnlyWhenSet) {
  Optionals config;
  EXPECT_EQ(WriteJson(config), nlohmann::json::object());
  EXPECT_TRUE(IsDefault(config));
  config.count = 2;
  config.range_m = std::make_pair(0.5, 0.8);
  config.inner = Inner{3};
  const nlohmann::json written = WriteJson(config);
  EXPECT_EQ(written, nlohmann::json::parse(R"({"count": 2, "range_m": [0.5, 0.8],
                                                "inner": {"gain": 3}})"));
  // What is written reads back as the same config.
  Optionals read;
  ApplyJson(written, "o.json", &read);
  EXPECT_EQ(WriteJson(read), written);
}

TEST(NearMissesTest, WithinTwoEditsClosestFirstTiesByName) {
  EXPECT_THAT(NearMisses("world_seed", {"world_seeds", "scenes", "name"}),
              ElementsAre("world_seeds"));
  EXPECT_THAT(NearMisses("retri", {"retry", "timeout_s"}), ElementsAre("retry"));
  // An adjacent swap is one edit (Damerau): "ba" is 1 from "ab", closer than "abxy" (2).
  EXPECT_THAT(NearMisses("ab", {"abxy", "ba"}), ElementsAre("ba", "abxy"));
  EXPECT_THAT(NearMisses("rtery", {"retry"}), ElementsAre("retry"));
  EXPECT_THAT(NearMisses("abc", {"abd", "abe", "xbc", "ab", "abcdef"}),
              ElementsAre("ab", "abd", "abe", "xbc"));
  EXPECT_THAT(NearMisses("speed", {"speed", "seeds", "spend"}), ElementsAre("spend", "seeds"));
  EXPECT_THAT(NearMisses("colour", {"counts", "seed"}), IsEmpty());
}

TEST(NearMissesTest, DidYouMeanNamesAtMostThree) {
  EXPECT_EQ(DidYouMean("retri", {"retry"}), ", did you mean \"retry\"?");
  EXPECT_EQ(DidYouMean("ab", {"ab1", "ab2"}), ", did you mean \"ab1\" or \"ab2\"?");
  EXPECT_EQ(DidYouMean("ab", {"ab4", "ab1", "ab3", "ab2"}),
            ", did you mean \"ab1\", \"ab2\" or \"ab3\"?");
  EXPECT_EQ(DidYouMean("colour", {"counts"}), "");
}

}  // namespace
}  // namespace warmstart
