#pragma once

// Analytic depth images of axis-aligned boxes, for mapping tests and benchmarks (the mapping
// module never sees worlds/; these boxes are test fixtures).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/depth_image.h"

namespace warmstart::mapping::testing {

struct Box {
  Eigen::Vector3d min, max;
};

// 640 x 480 with the field of view of a RealSense D435 depth stream (87 x 58 deg).
inline CameraIntrinsics D435Intrinsics() {
  CameraIntrinsics in;
  in.width_px = 640;
  in.height_px = 480;
  in.fx_px = 320.0 / std::tan(43.5 * M_PI / 180.0);
  in.fy_px = 240.0 / std::tan(29.0 * M_PI / 180.0);
  in.cx_px = 320.0;
  in.cy_px = 240.0;
  return in;
}

// A camera at `position` looking horizontally along yaw (0: world +x), camera frame x right,
// y down, z forward.
inline Eigen::Isometry3d CameraPose(const Eigen::Vector3d& position, double yaw_rad) {
  Eigen::Matrix3d camera_in_body;
  camera_in_body.col(0) = Eigen::Vector3d(0, -1, 0);  // x right
  camera_in_body.col(1) = Eigen::Vector3d(0, 0, -1);  // y down
  camera_in_body.col(2) = Eigen::Vector3d(1, 0, 0);   // z forward
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * camera_in_body;
  T.translation() = position;
  return T;
}

// Z-depth of the nearest box along each pixel ray, +inf where no box is hit.
inline DepthImage RenderBoxes(const CameraIntrinsics& in, const Eigen::Isometry3d& T_world_camera,
                              const std::vector<Box>& boxes) {
  DepthImage image;
  image.intrinsics = in;
  image.depth_m.assign(static_cast<size_t>(in.width_px) * in.height_px, DepthImage::kNoReturn);
  const Eigen::Vector3d o = T_world_camera.translation();
  for (int v = 0; v < in.height_px; ++v) {
    for (int u = 0; u < in.width_px; ++u) {
      // Direction with camera-frame z = 1: the ray parameter is the z-depth.
      const Eigen::Vector3d d =
          T_world_camera.linear() *
          Eigen::Vector3d((u + 0.5 - in.cx_px) / in.fx_px, (v + 0.5 - in.cy_px) / in.fy_px, 1.0);
      double best = std::numeric_limits<double>::infinity();
      for (const Box& b : boxes) {
        double t0 = 0, t1 = best;
        bool miss = false;
        for (int a = 0; a < 3 && !miss; ++a) {
          if (std::abs(d[a]) < 1e-15) {
            miss = o[a] < b.min[a] || o[a] > b.max[a];
            continue;
          }
          const double ta = (b.min[a] - o[a]) / d[a], tb = (b.max[a] - o[a]) / d[a];
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
          miss = t0 > t1;
        }
        if (!miss && t0 > 0) best = std::min(best, t0);
      }
      image.at(u, v) = static_cast<float>(best);
    }
  }
  return image;
}

}  // namespace warmstart::mapping::testing
