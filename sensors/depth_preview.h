#pragma once

// A human-readable colour picture of a depth image, with a scale bar, as an 8-bit PNG.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/depth_image.h"

namespace warmstart::sensors {

using Rgb = std::array<uint8_t, 3>;

// The colour map's ends (viridis): depths at or nearer than near_m are kNearRgb (yellow), at or
// beyond far_m kFarRgb (dark purple); pixels with no return are kNoReturnRgb (neutral grey).
inline constexpr Rgb kNearRgb = {253, 231, 37};
inline constexpr Rgb kFarRgb = {68, 1, 84};
inline constexpr Rgb kNoReturnRgb = {160, 160, 160};

// The colour of one depth: viridis from near (kNearRgb) to far (kFarRgb), clamped; no return
// (+inf, NaN, <= 0) is kNoReturnRgb.
Rgb DepthColour(float depth_m, double near_m, double far_m);

// A human-readable picture of a depth image: the image colour-mapped with DepthColour, above a
// white strip holding the colour ramp (near on the left) with tick marks labelled in metres and a
// "no return" swatch. The picture is at least kMinPreviewWidthPx wide (the image sits at the
// left, padded with white) so that the labels fit.
struct DepthPreview {
  int width_px = 0, height_px = 0;
  int image_height_px = 0;  // rows above this hold the image, rows from it the scale strip
  int ramp_left_px = 0, ramp_right_px = 0, ramp_top_px = 0, ramp_bottom_px = 0;  // [left, right)
  double near_m = 0, far_m = 0;
  std::vector<uint8_t> rgb;  // row-major, 3 bytes per pixel
  Rgb at(int u, int v) const {
    const size_t i = 3 * (static_cast<size_t>(v) * width_px + u);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};
inline constexpr int kMinPreviewWidthPx = 320;
inline constexpr int kScaleStripHeightPx = 44;

// InputError unless 0 <= near_m < far_m.
DepthPreview MakeDepthPreview(const DepthImage& image, double near_m, double far_m);

// Writes the preview as an 8-bit RGB PNG; InputError naming `path` when it cannot be written.
void WriteDepthPreviewPng(const std::string& path, const DepthPreview& preview);

}  // namespace warmstart::sensors
