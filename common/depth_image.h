#pragma once

// A depth image and its pinhole intrinsics: what the depth camera renders and the online map
// integrates.

#include <cmath>
#include <limits>
#include <vector>

namespace warmstart {

// Pinhole intrinsics in pixels; pixel (u, v) has its centre at (u + 0.5, v + 0.5).
struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;

  bool operator==(const CameraIntrinsics& o) const {
    return width_px == o.width_px && height_px == o.height_px && fx_px == o.fx_px &&
           fy_px == o.fy_px && cx_px == o.cx_px && cy_px == o.cy_px;
  }
};

// Depth along the optical axis (z-depth, metres), row-major; pixels with no return hold +inf.
// Camera frame: x right, y down, z forward (optical axis).
struct DepthImage {
  CameraIntrinsics intrinsics;
  std::vector<float> depth_m;
  double stamp_s = 0;  // sim time of the exposure

  static constexpr float kNoReturn = std::numeric_limits<float>::infinity();
  int width() const { return intrinsics.width_px; }
  int height() const { return intrinsics.height_px; }
  float at(int u, int v) const { return depth_m[static_cast<size_t>(v) * width() + u]; }
  float& at(int u, int v) { return depth_m[static_cast<size_t>(v) * width() + u]; }
};

}  // namespace warmstart
