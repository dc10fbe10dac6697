#include "common/png_file.h"

#include <png.h>

#include <cstdio>
#include <memory>

#include "common/error.h"

namespace warmstart {

void WritePngFile(const std::string& path, int width, int height, PngPixels format,
                  const std::vector<uint8_t>& pixels) {
  const int bytes_per_pixel = format == PngPixels::kGray16 ? 2 : 3;
  const size_t row_bytes = static_cast<size_t>(width) * bytes_per_pixel;
  if (width < 1 || height < 1 || pixels.size() != row_bytes * height) {
    throw InputError(path + ": cannot write a " + std::to_string(width) + " x " +
                     std::to_string(height) + " PNG from " + std::to_string(pixels.size()) +
                     " bytes");
  }
  // Everything that can throw happens before libpng can longjmp.
  std::vector<png_bytep> rows(height);
  for (int v = 0; v < height; ++v) {
    rows[v] = const_cast<png_bytep>(pixels.data() + static_cast<size_t>(v) * row_bytes);
  }
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) throw InputError(path + ": cannot write file");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path + ": cannot initialise libpng");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path + ": libpng failed to write the image");
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, width, height, format == PngPixels::kGray16 ? 16 : 8,
               format == PngPixels::kGray16 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0) throw InputError(path + ": write failed");
}

}  // namespace warmstart
