#include "sensors/depth_preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "common/png_file.h"

namespace warmstart::sensors {
namespace {

// Viridis sampled at t = 0, 1/8, ..., 1 (dark purple to yellow), interpolated linearly.
constexpr Rgb kViridis[] = {{68, 1, 84},    {71, 45, 123},  {59, 82, 139},
                            {44, 114, 142}, {33, 145, 140}, {40, 174, 128},
                            {94, 201, 98},  {173, 220, 48}, {253, 231, 37}};
constexpr int kViridisSteps = 8;

Rgb Viridis(double t) {
  t = std::clamp(t, 0.0, 1.0) * kViridisSteps;
  const int i = std::min(static_cast<int>(t), kViridisSteps - 1);
  const double f = t - i;
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    out[c] = static_cast<uint8_t>(std::lround((1 - f) * kViridis[i][c] + f * kViridis[i + 1][c]));
  }
  return out;
}

// A 3 x 5 bitmap font for the labels: each glyph is five rows of three columns ('#' = ink).
struct Glyph {
  char c;
  const char* rows[5];
};
constexpr Glyph kFont[] = {
    {'0', {"###", "#.#", "#.#", "#.#", "###"}}, {'1', {".#.", "##.", ".#.", ".#.", "###"}},
    {'2', {"###", "..#", "###", "#..", "###"}}, {'3', {"###", "..#", "###", "..#", "###"}},
    {'4', {"#.#", "#.#", "###", "..#", "..#"}}, {'5', {"###", "#..", "###", "..#", "###"}},
    {'6', {"###", "#..", "###", "#.#", "###"}}, {'7', {"###", "..#", "..#", "..#", "..#"}},
    {'8', {"###", "#.#", "###", "#.#", "###"}}, {'9', {"###", "#.#", "###", "..#", "###"}},
    {'.', {"...", "...", "...", "...", ".#."}}, {'m', {"...", "##.", "###", "#.#", "#.#"}},
    {'n', {"...", "##.", "#.#", "#.#", "#.#"}}, {'o', {"...", "###", "#.#", "#.#", "###"}},
    {'r', {"...", "#.#", "##.", "#..", "#.."}}, {'e', {"...", "###", "###", "#..", "###"}},
    {'t', {".#.", "###", ".#.", ".#.", ".##"}}, {'u', {"...", "#.#", "#.#", "#.#", "###"}},
};
constexpr int kGlyphScale = 2;                 // screen pixels per font pixel
constexpr int kAdvancePx = 4 * kGlyphScale;    // glyph width plus one column of spacing
constexpr int kTextHeightPx = 5 * kGlyphScale;

class Canvas {
 public:
  explicit Canvas(DepthPreview* p) : p_(p) {}
  void Set(int u, int v, Rgb colour) {
    if (u < 0 || v < 0 || u >= p_->width_px || v >= p_->height_px) return;
    const size_t i = 3 * (static_cast<size_t>(v) * p_->width_px + u);
    std::copy(colour.begin(), colour.end(), p_->rgb.begin() + i);
  }
  void Fill(int left, int top, int right, int bottom, Rgb colour) {
    for (int v = top; v < bottom; ++v) {
      for (int u = left; u < right; ++u) Set(u, v, colour);
    }
  }
  static int TextWidth(const std::string& text) {
    return static_cast<int>(text.size()) * kAdvancePx - kGlyphScale;
  }
  void Text(const std::string& text, int left, int top) {
    for (size_t k = 0; k < text.size(); ++k) {
      const Glyph* glyph = nullptr;
      for (const Glyph& g : kFont) {
        if (g.c == text[k]) glyph = &g;
      }
      if (!glyph) continue;  // a space
      for (int row = 0; row < 5; ++row) {
        for (int col = 0; col < 3; ++col) {
          if (glyph->rows[row][col] != '#') continue;
          const int u = left + static_cast<int>(k) * kAdvancePx + col * kGlyphScale;
          const int v = top + row * kGlyphScale;
          Fill(u, v, u + kGlyphScale, v + kGlyphScale, {0, 0, 0});
        }
      }
    }
  }

 private:
  DepthPreview* p_;
};

// A tick step of 1, 2 or 5 times a power of ten giving about five ticks over `span`.
double TickStep(double span) {
  const double raw = span / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw * 0.999) return m * magnitude;
  }
  return 10.0 * magnitude;
}

}  // namespace

Rgb DepthColour(float depth_m, double near_m, double far_m) {
  if (!std::isfinite(depth_m) || depth_m <= 0) return kNoReturnRgb;
  return Viridis((far_m - depth_m) / (far_m - near_m));
}

DepthPreview MakeDepthPreview(const DepthImage& image, double near_m, double far_m) {
  if (!(near_m >= 0 && near_m < far_m)) {
    throw InputError("depth preview: expected 0 <= near (" + std::to_string(near_m) +
                     " m) < far (" + std::to_string(far_m) + " m)");
  }
  DepthPreview p;
  p.near_m = near_m;
  p.far_m = far_m;
  p.width_px = std::max(image.width(), kMinPreviewWidthPx);
  p.image_height_px = image.height();
  p.height_px = image.height() + kScaleStripHeightPx;
  p.rgb.assign(static_cast<size_t>(p.width_px) * p.height_px * 3, 255);
  Canvas canvas(&p);
  for (int v = 0; v < image.height(); ++v) {
    for (int u = 0; u < image.width(); ++u) {
      canvas.Set(u, v, DepthColour(image.at(u, v), near_m, far_m));
    }
  }

  // Scale strip: the ramp, its ticks and labels, then the no-return swatch and its label.
  const std::string no_return = "no return";
  const int swatch_px = 14;
  const int swatch_left = p.width_px - 8 - Canvas::TextWidth(no_return) - 6 - swatch_px;
  p.ramp_left_px = 12;
  p.ramp_right_px = swatch_left - 28;
  p.ramp_top_px = image.height() + 6;
  p.ramp_bottom_px = p.ramp_top_px + 14;
  const int ramp_width = p.ramp_right_px - p.ramp_left_px;
  for (int u = p.ramp_left_px; u < p.ramp_right_px; ++u) {
    const double t = (u - p.ramp_left_px + 0.5) / ramp_width;  // 0 at near, 1 at far
    canvas.Fill(u, p.ramp_top_px, u + 1, p.ramp_bottom_px,
                DepthColour(static_cast<float>(near_m + t * (far_m - near_m)), near_m, far_m));
  }
  const double step = TickStep(far_m - near_m);
  const int label_top = p.ramp_bottom_px + 7;
  for (long k = std::lround(std::ceil(near_m / step - 1e-9));
       k * step <= far_m + 1e-9 * step; ++k) {
    const double value_m = k * step;
    const int u = p.ramp_left_px +
                  static_cast<int>(std::lround((value_m - near_m) / (far_m - near_m) *
                                               (ramp_width - 1)));
    canvas.Fill(u, p.ramp_bottom_px, u + 1, p.ramp_bottom_px + 4, {0, 0, 0});
    char label[32];
    std::snprintf(label, sizeof(label), "%g", value_m);
    const std::string number = label;
    canvas.Text(number, u - Canvas::TextWidth(number) / 2, label_top);
  }
  canvas.Text("m", p.ramp_right_px + 14, label_top);
  canvas.Fill(swatch_left, p.ramp_top_px, swatch_left + swatch_px, p.ramp_bottom_px, kNoReturnRgb);
  canvas.Text(no_return, swatch_left + swatch_px + 6,
              (p.ramp_top_px + p.ramp_bottom_px - kTextHeightPx) / 2);
  return p;
}

void WriteDepthPreviewPng(const std::string& path, const DepthPreview& preview) {
  WritePngFile(path, preview.width_px, preview.height_px, PngPixels::kRgb8, preview.rgb);
}

}  // namespace warmstart::sensors
