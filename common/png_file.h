#pragma once

// Writing PNG files (16-bit grey or 8-bit RGB) from raw pixel bytes.

#include <cstdint>
#include <string>
#include <vector>

namespace warmstart {

enum class PngPixels {
  kGray16,  // 2 bytes per pixel, big-endian
  kRgb8,    // 3 bytes per pixel
};

// Writes a width x height PNG from row-major pixel bytes in `format` (no interlacing, default
// compression). InputError naming `path` when it cannot be opened or written.
void WritePngFile(const std::string& path, int width, int height, PngPixels format,
                  const std::vector<uint8_t>& pixels);

}  // namespace warmstart
