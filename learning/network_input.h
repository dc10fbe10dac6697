#pragma once

// What the NEO network sees, for training and inference alike: a full depth image downsampled
// to the network's metric input, the 24-value inertial vector, and waypoints between the world
// frame and the planning body frame (the frame the network predicts in). No libtorch here.
//
// Frames. The *planning body frame* B has its origin at the planning start position
// (Observation::start.position, the reference at t + dT_f) and the orientation of the drone's
// current attitude (Observation::T_world_body.linear()). x_B = R^T (x_W - p_start).

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/config_archive.h"
#include "common/depth_image.h"
#include "common/json_reader.h"
#include "planning/initializer.h"

namespace warmstart::learning {

// How a full depth image becomes the network's input.
struct DepthInputConfig {
  int width_px = 64;              // network input width (640 / 10)
  int height_px = 48;             // network input height (480 / 10)
  double max_range_m = 6.0;       // depth is clipped to [0, max_range_m]; no return -> max_range_m
  std::string reduction = "min";  // "min" (block minimum, keeps thin poles) or "mean" (area mean)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("width_px", &width_px, InRange{1, 4096});
    a->Visit("height_px", &height_px, InRange{1, 4096});
    a->Visit("max_range_m", &max_range_m, Positive());
    a->Visit("reduction", &reduction, OneOf{{"min", "mean"}});
  }
  // Applies `reader`'s keys (the caller rejects unknown keys); every field as JSON.
  void Read(JsonObjectReader* reader) {
    JsonReadArchive archive(reader);
    Serialize(&archive);
  }
  nlohmann::json ToJson() const { return WriteJson(*this); }
};

// Downsamples metric depth to width_px x height_px (row-major, metres). Each output pixel
// reduces the source block [floor(u W / w), floor((u + 1) W / w)) (at least one pixel) by the
// block minimum or mean. NaN, +inf and values beyond max_range_m become max_range_m; negative
// values (and -inf) become 0. No per-image normalisation: the values stay metric. A null image (no
// camera, e.g. known-map solves) gives an image of max_range_m everywhere ("nothing seen").
std::vector<float> DownsampleDepth(const DepthImage* image, const DepthInputConfig& config);

// The planning body frame B as T_world_B (origin at the planning start, drone attitude).
Eigen::Isometry3d BodyFrameOfPlanningStart(const Observation& obs);

// The 24-value inertial vector, in this order (R = drone attitude R_world_body, p0 = start
// position, all vectors expressed in the planning body frame B unless noted):
//   [0, 3)   body velocity (Observation::body_velocity, body axes)
//   [3, 12)  attitude R_world_body, row-major (world-frame attitude: carries roll/pitch and the
//            gravity direction; in B itself it would be the identity)
//   [12, 15) start position R^T (p0 - p0): identically zero with B's origin at the planning
//            start, kept so the layout matches the paper's (the normaliser gives it std 1)
//   [15, 18) start velocity R^T v0
//   [18, 21) target position R^T (p_target - p0)
//   [21, 24) target velocity R^T v_target
constexpr int kInertialSize = 24;
// Where InertialVector puts the body-frame start and target positions (3 values each).
constexpr int kInertialStartPosition = 12;
constexpr int kInertialTargetPosition = 18;
using InertialVector24 = Eigen::Matrix<double, kInertialSize, 1>;
InertialVector24 InertialVector(const Observation& obs);

// Waypoints (D x (M-1)) between the world frame and B. D = 3: x_B = R^T (x_W - p0). D = 2 (the
// plane z = start altitude): the body coordinates kept are the x_B, y_B of the 3D point
// (x_W, y_W, z_start); back in the world, the missing z_B is the one that puts the point on the
// plane, z_B = -(R20 x_B + R21 y_B) / R22, which is exact for any attitude with R22 != 0.
Eigen::MatrixXd WaypointsToBody(const Observation& obs, const Eigen::MatrixXd& world_waypoints);
Eigen::MatrixXd WaypointsToWorld(const Observation& obs, const Eigen::MatrixXd& body_waypoints);

}  // namespace warmstart::learning
