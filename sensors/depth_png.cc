#include "sensors/depth_png.h"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "common/error.h"
#include "common/png_file.h"

namespace warmstart::sensors {
namespace {

struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};

uint16_t ToMillimetres(float depth_m) {
  if (!std::isfinite(depth_m) || depth_m <= 0) return 0;
  double mm = std::round(static_cast<double>(depth_m) * 1000.0);
  return static_cast<uint16_t>(std::min(mm, 65535.0));
}

}  // namespace

void WriteDepthPng(const std::string& path, const DepthImage& image) {
  const int width = image.width(), height = image.height();
  std::vector<uint8_t> pixels(static_cast<size_t>(width) * height * 2);  // big-endian 16-bit
  for (size_t i = 0; i < static_cast<size_t>(width) * height; ++i) {
    uint16_t mm = ToMillimetres(image.depth_m[i]);
    pixels[2 * i] = static_cast<uint8_t>(mm >> 8);
    pixels[2 * i + 1] = static_cast<uint8_t>(mm & 0xFF);
  }
  WritePngFile(path, width, height, PngPixels::kGray16, pixels);
}

DepthPng ReadDepthPng(const std::string& path) {
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError(path + ": cannot open file");
  DepthPng out;
  std::vector<png_byte> pixels;
  std::vector<png_bytep> rows;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path + ": libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path + ": not a readable PNG");
  }
  png_init_io(png, file.get());
  png_read_info(png, info);
  if (png_get_bit_depth(png, info) != 16 || png_get_color_type(png, info) != PNG_COLOR_TYPE_GRAY) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path + ": expected a 16-bit greyscale PNG");
  }
  out.width_px = static_cast<int>(png_get_image_width(png, info));
  out.height_px = static_cast<int>(png_get_image_height(png, info));
  pixels.resize(static_cast<size_t>(out.width_px) * out.height_px * 2);
  rows.resize(out.height_px);
  for (int v = 0; v < out.height_px; ++v) {
    rows[v] = pixels.data() + static_cast<size_t>(v) * out.width_px * 2;
  }
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  out.depth_mm.resize(static_cast<size_t>(out.width_px) * out.height_px);
  for (size_t i = 0; i < out.depth_mm.size(); ++i) {
    out.depth_mm[i] = static_cast<uint16_t>((pixels[2 * i] << 8) | pixels[2 * i + 1]);
  }
  return out;
}

}  // namespace warmstart::sensors
