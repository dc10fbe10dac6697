#include "reports/run_records.h"

#include <filesystem>
#include <fstream>
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/support/error_of.h"

namespace warmstart::reports {
namespace {

using ::testing::HasSubstr;

std::string MakeDir(const std::string& name, const std::string& runs) {
  const std::string dir = ::testing::TempDir() + "/" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + name;
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/runs.jsonl") << runs;
  return dir;
}

using testing::ErrorOf;

TEST(RunRecordsTest, MergesShardsAndSkipsATornLastLine) {
  const auto a = MakeDir("a", R"({"schema":"warmstart.flight/1","key":"k1","success":true})" "\n"
                              R"({"schema":"warmstart.flight/1","key":"k2","suc)");
  const auto b = MakeDir("b", R"({"schema":"warmstart.flight/1","key":"k3","success":false})" "\n");
  const auto runs = LoadRuns({a, b});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1]["key"], "k3");
}

TEST(RunRecordsTest, MalformedMixedAndDuplicateLinesNameTheLine) {
  const auto bad = MakeDir("bad", R"({"schema":"warmstart.flight/1","key":"k1"})" "\n"
                                  "not json\n");
  EXPECT_THAT(ErrorOf([&] { LoadRuns({bad}); }), HasSubstr("runs.jsonl:2: not a JSON object"));
  const auto mixed = MakeDir("mixed", R"({"schema":"warmstart.flight/1","key":"k1"})" "\n"
                                      R"({"schema":"warmstart.solves/1","key":"k2"})" "\n");
  EXPECT_THAT(ErrorOf([&] { LoadRuns({mixed}); }),
              HasSubstr("runs.jsonl:2: schema: expected \"warmstart.flight/1\""));
  const auto dup = MakeDir("dup", R"({"schema":"warmstart.flight/1","key":"k1"})" "\n"
                                  R"({"schema":"warmstart.flight/1","key":"k1"})" "\n");
  EXPECT_THAT(ErrorOf([&] { LoadRuns({dup}); }), HasSubstr("runs.jsonl:2: key: run \"k1\""));
  const auto unknown = MakeDir("unknown", R"({"schema":"warmstart.flight/9","key":"k1"})" "\n");
  EXPECT_THAT(ErrorOf([&] { LoadRuns({unknown}); }), HasSubstr("runs.jsonl:1: schema"));
  EXPECT_THAT(ErrorOf([&] { LoadRuns({"/nonexistent"}); }), HasSubstr("cannot open"));
}

}  // namespace
}  // namespace warmstart::reports
