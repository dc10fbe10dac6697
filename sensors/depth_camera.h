#pragma once

// A pinhole depth camera that ray-casts the exact geometry of a World with Embree 3, and its
// config. Obstacles are Embree user geometries with analytic ray-box, ray-cylinder, ray-cone and
// ray-sphere intersection (sensors/ray_primitives.h), so the depth is exact up to float ray
// storage (~1e-6 m at 10 m); meshes are Embree's native triangle geometry (vertices stored in
// float). Worlds without meshes may be traced without Embree (sensors/direct_row_tracer.h).
// Embree types stay inside depth_camera.cc.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>

#include "common/config_archive.h"
#include "common/depth_image.h"
#include "worlds/world.h"

namespace warmstart::sensors {

// The default mount: camera at the body origin looking along body x; camera z = body x,
// camera x = -body y, camera y = -body z.
Eigen::Isometry3d DefaultCameraMount();

struct CameraConfig {
  int width_px = 640;                // image width
  int height_px = 480;               // image height
  double horizontal_fov_deg = 87.0;  // full horizontal field of view (RealSense D435 depth)
  double vertical_fov_deg = 58.0;    // full vertical field of view
  double min_range_m = 0.2;          // z-depth below which nothing is returned
  double max_range_m = 10.0;         // z-depth beyond which nothing is returned
  Eigen::Isometry3d T_body_camera = DefaultCameraMount();  // camera pose in the body frame
  double noise_stddev_per_m2 = 0.0;  // Gaussian noise sigma = this * depth^2 (0: no noise)
  uint64_t noise_seed = 0;           // noise of one Render call: f(noise_seed, stamp_s)
  int num_threads = 1;               // threads tracing rows (>= 1)
  // Not configured (a test and benchmark hook): trace analytic primitives through Embree even
  // when Render could trace them without it, with the same result bit for bit (see Render).
  bool embree_always = false;

  // JSON: the fields above but the mount, the noise seed (set per flight, not configured) and
  // embree_always.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("width_px", &width_px, AtLeast{1});
    a->Visit("height_px", &height_px, AtLeast{1});
    a->Visit("horizontal_fov_deg", &horizontal_fov_deg, Positive());
    a->Visit("vertical_fov_deg", &vertical_fov_deg, Positive());
    a->Visit("min_range_m", &min_range_m, NonNegative());
    a->Visit("max_range_m", &max_range_m, Positive());
    a->Visit("noise_stddev_per_m2", &noise_stddev_per_m2, NonNegative());
    a->Visit("num_threads", &num_threads, AtLeast{1});
  }
  // The camera's rules: InputError "camera config: <key>: expected ..., got ..." for sizes <= 0,
  // FOV outside (0, 180), ranges not 0 <= min < max (max finite), noise < 0, threads < 1.
  void Validate() const;
};

// The part of each pixel's ray that a consumer of the image uses: from the camera centre until
// the ray leaves `box` (world frame) or is max_length_m long. A return beyond that part, by more
// than a margin of 1 mm + 0.1% of its depth, may be reported as no return (+inf); every other
// pixel is exactly as without a region. Returns nearer than min_length_m are always kept (the
// consumer skips them by their own depth). Saves tracing what nobody reads: the map reads only
// its box (the flight band in 2d) and max range.
struct TraceRegion {
  AlignedBox box;                                                 // world frame
  double max_length_m = std::numeric_limits<double>::infinity();  // Euclidean, from the centre
  double min_length_m = 0;
};

// Intrinsics of the configured pinhole: fx = (width/2) / tan(hfov/2), cx = width/2, same in y.
CameraIntrinsics IntrinsicsOf(const CameraConfig& config);

class DepthCamera {
 public:
  // Builds the ray-tracing scene of `world` once. InputError for an invalid config (see
  // CameraConfig::Validate).
  DepthCamera(const worlds::World& world, CameraConfig config = {});
  ~DepthCamera();
  DepthCamera(DepthCamera&&) noexcept;
  DepthCamera& operator=(DepthCamera&&) noexcept;

  // Renders z-depth (metres along the optical axis) from the body pose; pixels whose ray hits
  // nothing with depth in [min_range_m, max_range_m) hold +inf. With a `region`, returns outside
  // it may also hold +inf (see TraceRegion); a noisy camera ignores the region, since noise can
  // move a return from outside it back in. With a region, a world without meshes is traced
  // without Embree: per image row, the primitives whose boxes its rays can reach are intersected
  // directly, which gives Embree's result exactly (the nearest intersection over all
  // primitives, rounded to float, does not depend on the order they are tested in) and is
  // faster for short rays. Thread-safe (const).
  DepthImage Render(const Eigen::Isometry3d& T_world_body, double stamp_s,
                    const TraceRegion* region = nullptr) const;

  const CameraConfig& config() const { return config_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  struct Impl;
  CameraConfig config_;
  CameraIntrinsics intrinsics_;
  std::unique_ptr<Impl> impl_;
};

// Fraction of pixels with a finite depth.
double HitFraction(const DepthImage& image);

// Body pose at position p with yaw about world z (no roll or pitch).
Eigen::Isometry3d PoseFromYaw(const Eigen::Vector3d& position_m, double yaw_rad);

}  // namespace warmstart::sensors
