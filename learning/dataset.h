#pragma once

// The NEO training data: what the network sees (a downsampled metric depth image and the
// 24-value inertial vector) and what it must predict (the expert's optimized waypoints, in the
// body frame of the planning start, and piece durations). No libtorch here.
//
// Frames. The *planning body frame* B has its origin at the planning start position
// (Observation::start.position, the reference at t + dT_f) and the orientation of the drone's
// current attitude (Observation::T_world_body.linear()). x_B = R^T (x_W - p_start).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/config_archive.h"
#include "common/depth_image.h"
#include "common/initial_guess.h"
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

// One training example. Waypoints are column-major: q0.x, q0.y[, q0.z], q1.x, ...
struct DatasetSample {
  uint32_t flight_index = 0;   // which expert flight it came from
  uint32_t replan_index = 0;   // which replan in that flight
  std::vector<float> depth_m;  // height_px * width_px, row-major, metres
  std::array<float, kInertialSize> inertial{};
  std::vector<float> waypoints_body_m;  // D * (M-1), planning body frame
  std::vector<float> durations_s;       // M
};

// The same situation reflected in the body x-z plane (left and right swapped): the depth image
// flipped horizontally (exact for a centred principal point), every body-frame y component
// negated (velocity, start and target states, waypoints), the attitude as D R D with
// D = diag(1, -1, 1) (still a rotation, gravity reflected with the rest); durations unchanged.
// For training-set augmentation; Mirror(Mirror(s)) == s.
DatasetSample MirrorSample(const DatasetSample& sample, int width_px, int height_px, int dimension);

// Builds a sample from the observation the expert planned on and its optimized solution
// (waypoints in the world frame).
DatasetSample MakeSample(const Observation& obs, const InitialGuess& expert_solution,
                         const DepthInputConfig& depth_config, uint32_t flight_index = 0,
                         uint32_t replan_index = 0);

// Why a sample is not in the dataset.
enum class DropReason {
  kExpertFailed,   // the expert's solve did not succeed
  kCollision,      // the expert's trajectory collided (ground truth)
  kFlightCrashed,  // the whole flight crashed; its buffered samples are dropped
  kNonFinite,      // a NaN/inf in the inputs or targets (checked by the writer)
  kBadShape,       // sizes that do not match the dataset's meta (checked by the writer)
};
const char* ToString(DropReason reason);
std::vector<DropReason> AllDropReasons();

// The most pieces M a dataset or a model may have: far above any planner's (3 in the paper), low
// enough that the sizes derived from it (D (M - 1) waypoint values, network outputs) fit an int.
constexpr int kMaxPieceCount = 1000;

// Everything index.json says about the dataset besides its shards.
struct DatasetMeta {
  DepthInputConfig depth;
  int piece_count = 3;                // M
  int dimension = 2;                  // D
  double min_piece_duration_s = 0.5;  // the expert's time map bounds
  double max_piece_duration_s = 5.0;
  std::string scene;                                        // e.g. "poles"
  std::vector<uint64_t> seeds;                              // seeds of the recorded flights
  nlohmann::json expert_config = nlohmann::json::object();  // the expert's resolved config
  nlohmann::json notes = nlohmann::json::object();          // free-form provenance
  int samples_per_shard = 4096;

  int waypoint_values() const { return dimension * (piece_count - 1); }
  int depth_values() const { return depth.width_px * depth.height_px; }
};

struct ShardInfo {
  std::string file;  // relative to the dataset directory
  int64_t samples = 0;
  std::string fnv1a64;  // hex FNV-1a 64 of the whole file
};

// Writes a dataset directory: shard-00000.bin, shard-00001.bin, ... and index.json
// (warmstart.dataset/1, see docs/formats.md). Not thread-safe.
class DatasetWriter {
 public:
  // Creates `dir` (and parents). Throws InputError when `dir` already holds an index.json.
  DatasetWriter(std::string dir, DatasetMeta meta);
  ~DatasetWriter();  // finishes when Finish() was not called; errors are swallowed there
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // Appends a sample; returns false (and counts the drop) when it has non-finite values
  // (kNonFinite) or sizes not matching the meta (kBadShape).
  bool Add(const DatasetSample& sample);
  // Counts a sample that was not recorded.
  void Drop(DropReason reason, int64_t count = 1);
  // Flushes the last shard and writes index.json. Idempotent.
  void Finish();

  int64_t sample_count() const { return sample_count_; }
  const std::map<std::string, int64_t>& dropped() const { return dropped_; }

 private:
  void FlushShard();

  std::string dir_;
  DatasetMeta meta_;
  std::vector<DatasetSample> pending_;
  std::vector<ShardInfo> shards_;
  std::map<std::string, int64_t> dropped_;
  int64_t sample_count_ = 0;
  bool finished_ = false;
};

// Reads a dataset directory written by DatasetWriter, strictly: unknown schema or keys, missing
// or truncated shards, header/shape mismatches and hash mismatches are InputErrors naming the
// file (and key).
class DatasetReader {
 public:
  explicit DatasetReader(std::string dir);

  const DatasetMeta& meta() const { return meta_; }
  const std::vector<ShardInfo>& shards() const { return shards_; }
  const std::map<std::string, int64_t>& dropped() const { return dropped_; }
  int64_t sample_count() const { return sample_count_; }
  // FNV-1a 64 (hex) of index.json's bytes: identifies the data a model was trained on.
  const std::string& index_hash() const { return index_hash_; }
  const std::string& dir() const { return dir_; }

  // Every sample of every shard, in order (verifies each shard's hash).
  std::vector<DatasetSample> ReadAll() const;
  std::vector<DatasetSample> ReadShard(size_t shard) const;

 private:
  std::string dir_;
  DatasetMeta meta_;
  std::vector<ShardInfo> shards_;
  std::map<std::string, int64_t> dropped_;
  int64_t sample_count_ = 0;
  std::string index_hash_;
};

// FNV-1a 64 of bytes, as 16 lowercase hex digits.
std::string Fnv1a64Hex(const std::string& bytes);

}  // namespace warmstart::learning
