#pragma once

// Depth images as 16-bit greyscale PNG files in millimetres (writing and reading back).

#include <cstdint>
#include <string>
#include <vector>

#include "common/depth_image.h"

namespace warmstart::sensors {

// Writes a depth image as a 16-bit greyscale PNG in millimetres (rounded; 0 = no return; depths
// beyond 65.535 m saturate). InputError when the file cannot be written.
void WriteDepthPng(const std::string& path, const DepthImage& image);

// Reads a 16-bit greyscale PNG (as written by WriteDepthPng): row-major millimetres.
struct DepthPng {
  int width_px = 0, height_px = 0;
  std::vector<uint16_t> depth_mm;
};
DepthPng ReadDepthPng(const std::string& path);

}  // namespace warmstart::sensors
