#include "sensors/depth_preview.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "common/error.h"

namespace warmstart::sensors {
namespace {

// 40 x 30: left half at the near limit, right half at the far limit, one no-return column.
DepthImage HalfNearHalfFar(float near_m, float far_m) {
  DepthImage image;
  image.intrinsics.width_px = 40;
  image.intrinsics.height_px = 30;
  image.depth_m.resize(40 * 30);
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 40; ++u) image.at(u, v) = u < 20 ? near_m : far_m;
    image.at(39, v) = DepthImage::kNoReturn;
  }
  return image;
}

int Distance(Rgb a, Rgb b) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a[c] - b[c]));
  return d;
}

bool IsBlack(Rgb c) { return c == Rgb{0, 0, 0}; }

TEST(DepthPreviewTest, ColourMapEndsAndNoReturn) {
  EXPECT_EQ(DepthColour(1.0f, 1.0, 9.0), kNearRgb);
  EXPECT_EQ(DepthColour(0.5f, 1.0, 9.0), kNearRgb);  // clamped
  EXPECT_EQ(DepthColour(9.0f, 1.0, 9.0), kFarRgb);
  EXPECT_EQ(DepthColour(20.0f, 1.0, 9.0), kFarRgb);
  EXPECT_EQ(DepthColour(DepthImage::kNoReturn, 1.0, 9.0), kNoReturnRgb);
  EXPECT_EQ(DepthColour(0.0f, 1.0, 9.0), kNoReturnRgb);
  // Ordered: the luminance falls monotonically from near to far.
  auto luma = [](Rgb c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; };
  double previous = luma(kNearRgb) + 1;
  for (double d = 1.0; d <= 9.0; d += 0.25) {
    const double l = luma(DepthColour(static_cast<float>(d), 1.0, 9.0));
    EXPECT_LT(l, previous) << d;
    previous = l;
  }
  // No return is a neutral grey, not a colour of the map.
  EXPECT_EQ(kNoReturnRgb[0], kNoReturnRgb[1]);
  EXPECT_EQ(kNoReturnRgb[1], kNoReturnRgb[2]);
}

TEST(DepthPreviewTest, ImageAboveALabelledScaleStrip) {
  const DepthPreview p = MakeDepthPreview(HalfNearHalfFar(0.0f, 10.0f), 0.0, 10.0);
  EXPECT_EQ(p.width_px, kMinPreviewWidthPx);  // a narrow image is padded so the labels fit
  EXPECT_EQ(p.image_height_px, 30);
  EXPECT_EQ(p.height_px, 30 + kScaleStripHeightPx);
  ASSERT_EQ(p.rgb.size(), static_cast<size_t>(p.width_px) * p.height_px * 3);
  EXPECT_EQ(p.at(0, 0), kNoReturnRgb);  // depth 0 is no return
  const DepthPreview q = MakeDepthPreview(HalfNearHalfFar(1.0f, 9.0f), 1.0, 9.0);
  EXPECT_EQ(q.at(5, 10), kNearRgb);
  EXPECT_EQ(q.at(25, 10), kFarRgb);
  EXPECT_EQ(q.at(39, 10), kNoReturnRgb);
  EXPECT_EQ(q.at(100, 10), (Rgb{255, 255, 255}));  // padding

  // The ramp runs from the near colour to the far colour, left to right, below the image.
  ASSERT_GE(p.ramp_top_px, p.image_height_px);
  ASSERT_GT(p.ramp_right_px - p.ramp_left_px, 150);
  const int mid_v = (p.ramp_top_px + p.ramp_bottom_px) / 2;
  EXPECT_LE(Distance(p.at(p.ramp_left_px, mid_v), kNearRgb), 4);
  EXPECT_LE(Distance(p.at(p.ramp_right_px - 1, mid_v), kFarRgb), 4);
  EXPECT_GE(Distance(p.at((p.ramp_left_px + p.ramp_right_px) / 2, mid_v), kNearRgb), 100);
  EXPECT_EQ(p.at(p.ramp_left_px - 1, mid_v), (Rgb{255, 255, 255}));
  // Ticks (black) below the ramp at 0, 2, ..., 10 m: six of them.
  int ticks = 0;
  for (int u = 0; u < p.width_px; ++u) ticks += IsBlack(p.at(u, p.ramp_bottom_px + 1));
  EXPECT_EQ(ticks, 6);
  // Labels (black ink) under the ticks, and the grey no-return swatch right of the ramp.
  int ink = 0;
  for (int v = p.ramp_bottom_px + 5; v < p.height_px; ++v) {
    for (int u = 0; u < p.width_px; ++u) ink += IsBlack(p.at(u, v));
  }
  EXPECT_GT(ink, 6 * 8);
  int swatch = 0;
  for (int u = p.ramp_right_px; u < p.width_px; ++u) swatch += p.at(u, mid_v) == kNoReturnRgb;
  EXPECT_GE(swatch, 10);
}

TEST(DepthPreviewTest, WritesAnEightBitRgbPng) {
  const DepthPreview p = MakeDepthPreview(HalfNearHalfFar(1.0f, 9.0f), 0.0, 10.0);
  const std::string path = ::testing::TempDir() + "/preview.png";
  WriteDepthPreviewPng(path, p);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  auto be32 = [&bytes](size_t at) {
    return (static_cast<uint8_t>(bytes[at]) << 24) | (static_cast<uint8_t>(bytes[at + 1]) << 16) |
           (static_cast<uint8_t>(bytes[at + 2]) << 8) | static_cast<uint8_t>(bytes[at + 3]);
  };
  EXPECT_EQ(be32(16), static_cast<uint32_t>(p.width_px));
  EXPECT_EQ(be32(20), static_cast<uint32_t>(p.height_px));
  EXPECT_EQ(bytes[24], 8);  // bit depth
  EXPECT_EQ(bytes[25], 2);  // colour type RGB
}

TEST(DepthPreviewTest, RejectsAnEmptyRange) {
  EXPECT_THROW(MakeDepthPreview(HalfNearHalfFar(1.0f, 9.0f), 5.0, 5.0), InputError);
  EXPECT_THROW(MakeDepthPreview(HalfNearHalfFar(1.0f, 9.0f), -1.0, 5.0), InputError);
}

}  // namespace
}  // namespace warmstart::sensors
