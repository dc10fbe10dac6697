#include "sensors/depth_png.h"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "common/error.h"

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
  // Big-endian 16-bit rows, prepared before libpng can longjmp.
  std::vector<png_byte> pixels(static_cast<size_t>(width) * height * 2);
  for (size_t i = 0; i < static_cast<size_t>(width) * height; ++i) {
    uint16_t mm = ToMillimetres(image.depth_m[i]);
    pixels[2 * i] = static_cast<png_byte>(mm >> 8);
    pixels[2 * i + 1] = static_cast<png_byte>(mm & 0xFF);
  }
  std::vector<png_bytep> rows(height);
  for (int v = 0; v < height; ++v) rows[v] = pixels.data() + static_cast<size_t>(v) * width * 2;

  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw InputError(path + ": cannot write file");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path + ": libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path + ": writing the PNG failed");
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, width, height, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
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
