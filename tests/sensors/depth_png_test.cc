#include "sensors/depth_png.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "common/error.h"

namespace warmstart::sensors {
namespace {

TEST(DepthPngTest, WritesMillimetresWithZeroForNoReturn) {
  DepthImage image;
  image.intrinsics.width_px = 3;
  image.intrinsics.height_px = 2;
  image.depth_m = {1.2345f, DepthImage::kNoReturn, 0.2f, 9.9999f, 70.0f, 0.0f};
  std::string path = ::testing::TempDir() + "/depth.png";
  WriteDepthPng(path, image);
  DepthPng png = ReadDepthPng(path);
  EXPECT_EQ(png.width_px, 3);
  EXPECT_EQ(png.height_px, 2);
  EXPECT_EQ(png.depth_mm, (std::vector<uint16_t>{1235, 0, 200, 10000, 65535, 0}));
}

TEST(DepthPngTest, ErrorsNameTheFile) {
  DepthImage image;
  image.intrinsics.width_px = 1;
  image.intrinsics.height_px = 1;
  image.depth_m = {1.0f};
  try {
    WriteDepthPng("/nonexistent/dir/d.png", image);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/dir/d.png: cannot write"));
  }
  std::string path = ::testing::TempDir() + "/not_png.png";
  std::ofstream(path) << "hello";
  try {
    ReadDepthPng(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not_png.png: not a readable PNG"));
  }
}

}  // namespace
}  // namespace warmstart::sensors
