// The config archive's errors: every accepted key is listed (also the keys that are absent, read
// only under a condition, or nested), the near misses are offered, and key paths are kept.
#include "common/config_archive.h"

#include <cstdint>
#include <string>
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
