#pragma once

// The NEO training data: one sample is what the network sees (the downsampled depth image and
// the inertial vector of learning/network_input.h) and what it must predict (the expert's
// optimized waypoints, in the planning body frame, and piece durations); the dataset directory
// of shards and index.json, its writer and its strict reader. No libtorch here.

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/initial_guess.h"
#include "learning/network_input.h"
#include "planning/initializer.h"

namespace warmstart::learning {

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
