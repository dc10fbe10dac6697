#include "common/json_reader.h"

#include <fstream>
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "tests/support/error_of.h"

namespace warmstart {
namespace {

using ::testing::HasSubstr;

using testing::ErrorOf;

TEST(JsonObjectReaderTest, ReadsTypedValuesAndDefaults) {
  auto j = nlohmann::json::parse(R"({"a": 1.5, "n": 3, "s": "x", "v": [1, 2, 3]})");
  JsonObjectReader r(j, "f.json");
  EXPECT_EQ(r.Number("a"), 1.5);
  EXPECT_EQ(r.Integer("n"), 3);
  EXPECT_EQ(r.String("s"), "x");
  EXPECT_EQ(r.Vector3("v"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r.Number("missing", 7.0), 7.0);
  EXPECT_NO_THROW(r.ExpectNoUnknownKeys());
}

TEST(JsonObjectReaderTest, ErrorsNameFileKeyAndExpectation) {
  auto j = nlohmann::json::parse(R"({"a": "no", "o": {"r": -1}, "extra": 1, "v": [1, 2]})");
  JsonObjectReader r(j, "f.json");
  EXPECT_THAT(ErrorOf([&] { r.Number("a"); }), HasSubstr("f.json: a: expected a finite number"));
  EXPECT_THAT(ErrorOf([&] { r.Object("o").PositiveNumber("r"); }),
              HasSubstr("f.json: o.r: expected a number > 0, got -1"));
  EXPECT_THAT(ErrorOf([&] { r.Vector3("v"); }), HasSubstr("v: expected an array of 3"));
  EXPECT_THAT(ErrorOf([&] { r.Number("absent"); }), HasSubstr("absent: required key is missing"));
  EXPECT_THAT(ErrorOf([&] { r.ExpectNoUnknownKeys(); }), HasSubstr("extra: unknown key"));
  EXPECT_THAT(ErrorOf([&] { r.Choice("a", {"yes"}, "yes"); }), HasSubstr("one of \"yes\""));
}

// An integer outside int's range is an error, not silently wrapped (4294967299 was read as 3).
TEST(JsonObjectReaderTest, IntegersOutsideTheIntRangeAreErrors) {
  auto j = nlohmann::json::parse(
      R"({"big": 4294967299, "huge": 18446744073709551615, "low": -2147483649,
          "max": 2147483647, "min": -2147483648})");
  JsonObjectReader r(j, "f.json");
  EXPECT_EQ(r.Integer("max"), 2147483647);
  EXPECT_EQ(r.Integer("min"), -2147483647 - 1);
  for (const char* key : {"big", "huge", "low"}) {
    EXPECT_THAT(ErrorOf([&] { r.Integer(key); }),
                HasSubstr(std::string("f.json: ") + key +
                          ": expected an integer in [-2147483648, 2147483647]"));
  }
}

TEST(JsonObjectReaderTest, RejectsNonFiniteAndSchemaMismatch) {
  nlohmann::json j = {{"x", std::numeric_limits<double>::infinity()}, {"schema", "other/1"}};
  JsonObjectReader r(j, "f.json");
  EXPECT_THAT(ErrorOf([&] { r.Number("x"); }), HasSubstr("expected a finite number"));
  EXPECT_THAT(ErrorOf([&] { r.ExpectSchema("warmstart.world/1"); }),
              HasSubstr("schema: expected \"warmstart.world/1\""));
}

TEST(ReadJsonFileTest, MissingAndMalformedFilesNameTheFile) {
  EXPECT_THAT(ErrorOf([] { ReadJsonFile("/nonexistent/x.json"); }),
              HasSubstr("/nonexistent/x.json: cannot open"));
  std::string path = ::testing::TempDir() + "/bad.json";
  { std::ofstream(path) << "{ not json"; }
  EXPECT_THAT(ErrorOf([&] { ReadJsonFile(path); }), HasSubstr("bad.json: not valid JSON"));
}

TEST(JsonColumnsTest, RoundTrip) {
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  nlohmann::json j = {{"q", ColumnsToJson(m)}};
  JsonObjectReader r(j, "f.json");
  EXPECT_EQ(r.Columns("q", 2), m);
}

}  // namespace
}  // namespace warmstart
