#pragma once

// Online occupancy mapping from depth images, with an ESDF kept up to date after each frame.
//
// One writer thread calls Integrate(); any number of reader threads query the map. Each
// Integrate() ends by publishing a new immutable EsdfSnapshot (std::shared_ptr<const>, swapped
// under a mutex); readers never see a half-updated map: a reader holding a snapshot keeps it
// unchanged for as long as it holds it. For many queries (a planning cycle), take Snapshot()
// once and query it: its Distance() is the fast path. OccupancyMap's own MapView methods fetch
// the latest snapshot on every call (a mutex and a reference-count increment each).

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string_view>
#include <utility>
#include <vector>

#include "common/depth_image.h"
#include "common/map_view.h"
#include "mapping/esdf.h"
#include "mapping/mapping_config.h"

namespace warmstart::mapping {

struct RowRayInputs;  // mapping/row_ray_ends.h

// One complete, immutable map state: occupancy states, the EDT's obstacle mask (which applies
// the unknown-space policy) and signed distances, plus what produced them.
class EsdfSnapshot : public EsdfMap {
 public:
  EsdfSnapshot(const EsdfMap& map, UnknownPolicy policy, int64_t frames_integrated, double stamp_s)
      : EsdfMap(map), policy_(policy), frames_integrated_(frames_integrated), stamp_s_(stamp_s) {}

  UnknownPolicy unknown_policy() const { return policy_; }
  std::string_view unknown_policy_name() const { return UnknownPolicyName(policy_); }
  int64_t frames_integrated() const { return frames_integrated_; }
  double stamp_s() const { return stamp_s_; }  // of the last integrated image; 0 before any

  // Writer side, on a snapshot no reader holds: overwrite in place (reuses the buffers).
  void Assign(const EsdfMap& map, int64_t frames_integrated, double stamp_s) {
    EsdfMap::operator=(map);
    frames_integrated_ = frames_integrated;
    stamp_s_ = stamp_s;
  }

 private:
  UnknownPolicy policy_;
  int64_t frames_integrated_;
  double stamp_s_;
};

struct IntegrationStats {
  int64_t rays = 0;           // pixels used (valid depth, after the stride)
  int64_t rays_traced = 0;    // distinct rays traced (rays ending in the same cell share one)
  int64_t cells_updated = 0;  // cells whose log-odds this frame changed
  int64_t cells_changed = 0;  // cells whose EDT obstacle mask or state changed
  CellBox changed = CellBox::Empty();      // bounding box of those cells
  CellBox esdf_region = CellBox::Empty();  // cells whose distances were recomputed
  double raycast_ms = 0, esdf_ms = 0, publish_ms = 0;
};

// The occupancy grid (2D flight-band layout or 3D voxels, by MappingConfig::layout), its ESDF,
// and the snapshot publication. Implements MapView by forwarding to the latest snapshot.
//
// Integration of one frame: every pixel_stride-th pixel (u, v) (centre (u + 0.5, v + 0.5)) with
// a depth z is cast from the camera centre along ((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1)
// in the camera frame (x right, y down, z forward). Pixels with NaN or non-positive depth, or a
// ray length below min_range_m, are skipped. A return within max_range_m (ray length, not
// z-depth) is a hit in the cell containing the return point; a farther return or +inf (no
// return) is a clearing ray cut at max_range_m. Rays are clipped to the map bounds (2d: also
// to the z band, and traced in horizontal projection; a return outside the band is no hit).
// The cells from the cell of the (clipped) ray start to the end cell, traced (Amanatides-Woo)
// toward the end cell's centre, get a miss; the end cell gets a hit or, for clearing rays, a
// miss. Per frame a cell gets at most one update, a hit winning over misses. Log-odds are
// clamped to [min_log_odds, max_log_odds]; a cell is occupied above the occupied threshold,
// free below the free threshold, unknown otherwise (never-observed cells hold 0: unknown).
class OccupancyMap : public MapView {
 public:
  // Throws InputError when the config is invalid.
  explicit OccupancyMap(MappingConfig config);

  // Integrates one depth image taken with the camera at T_world_camera (camera frame x right,
  // y down, z forward), recomputes the ESDF over the changed region and publishes a new
  // snapshot. One writer at a time; safe against concurrent readers.
  IntegrationStats Integrate(const DepthImage& depth, const Eigen::Isometry3d& T_world_camera);

  // The latest complete map; never null (an all-unknown map before the first frame).
  std::shared_ptr<const EsdfSnapshot> Snapshot() const;

  // MapView, each answered by the latest snapshot.
  double Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override;
  Occupancy At(const Eigen::Vector3d& p) const override;
  AlignedBox bounds() const override { return geometry_.Bounds(); }
  double resolution() const override { return geometry_.resolution_m; }

  // The box every ray is clipped to: the grid's bounds (2d: in z, the band). Together with
  // min_range_m and max_range_m it bounds what Integrate() reads of a depth image.
  AlignedBox RayBox() const;

  const MappingConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return geometry_; }
  std::string_view unknown_policy_name() const { return UnknownPolicyName(config_.unknown_policy); }
  // Writer side (not synchronised with Integrate()): the log-odds of one cell.
  float LogOddsAtCell(int64_t index) const { return log_odds_[index]; }

 private:
  Occupancy Classify(float log_odds) const;
  bool InView(const Eigen::Vector3i& cell) const;
  bool ObstacleFor(Occupancy state, const Eigen::Vector3i& cell) const;
  void PrepareFrame(const DepthImage& depth, const Eigen::Isometry3d& T_world_camera);
  // Camera-frame ray directions of the integrated pixels, cached while the intrinsics hold.
  void PrepareRayTable(const CameraIntrinsics& intrinsics);
  // Casts the rays of the integrated pixels (occupancy_ray_casting.cc), a row at a time: from
  // the centre when the camera is inside the ray box, else each ray clipped to the box first.
  void CastRays(const DepthImage& depth, IntegrationStats* stats);
  struct FrameRays;
  RowRayInputs RowInputsOf(const FrameRays& frame) const;
  void CastRowFromCentre(const FrameRays& frame, const RowRayInputs& row_inputs, int row,
                         const Eigen::Vector3d& row_dir, const float* depth_row,
                         IntegrationStats* stats);
  void CastRowClipped(const FrameRays& frame, int row, const Eigen::Vector3d& row_dir,
                      const float* depth_row, IntegrationStats* stats);
  // Marks the cells from start_cells to `end` (from_camera: and `end` as traced this frame).
  void Trace(const Eigen::Vector3d& start_cells, const Eigen::Vector3i& end, bool hit,
             bool from_camera);
  void Publish(double stamp_s, IntegrationStats* stats);
  void ApplyUpdates(IntegrationStats* stats);
  void UpdateViewDependentCells(IntegrationStats* stats);
  CellBox ViewBox() const;

  // flags_ bits. kTraced: a ray from the camera centre to this end cell was traced.
  static constexpr uint8_t kTraced = 1;
  static constexpr uint8_t kHit = 2;
  static constexpr uint8_t kMiss = 4;

  MappingConfig config_;
  GridGeometry geometry_;
  EsdfMap working_;               // writer-side state; copied into each snapshot
  std::vector<float> log_odds_;   // per cell
  std::vector<uint8_t> flags_;    // per cell, this frame: kTraced, kHit, kMiss
  std::vector<int32_t> touched_;  // cells with flags set this frame: the first touched_count_
  int64_t touched_count_ = 0;
  int64_t frames_integrated_ = 0;

  // The current frame's camera, for tracing and the view test.
  Eigen::Isometry3d T_camera_world_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d camera_origin_m_ = Eigen::Vector3d::Zero();
  CameraIntrinsics intrinsics_;
  bool have_view_ = false;
  CameraIntrinsics ray_table_intrinsics_;  // of the cached table (fx = 0: none yet)
  std::vector<double> ray_x_, ray_y_;  // per integrated column / row: x / z, y / z
  std::vector<double> ray_norm_;       // per integrated pixel, row-major: |(x, y, 1)|
  // The same per row, padded to whole vectors for RowRayEnds, with max_range_m / ray_norm_.
  std::vector<double> lane_ray_x_, lane_norm_, lane_far_z_;
  // CastRays' per-row scratch, padded as above: the row's depths and ray codes (RowRayEnds).
  std::vector<float> row_depth_m_;
  std::vector<int32_t> row_end_code_;
  CellBox view_box_ = CellBox::Empty();  // cells that may be in view for the current frame
  CellBox previous_view_box_ = CellBox::Empty();

  // Snapshot buffers that no reader holds any more, for the next Publish() to overwrite. The
  // last holder's deleter hands a buffer back under the pool's mutex, which orders every read of
  // it before the writer's reuse. Snapshots keep the pool alive past the map.
  struct SnapshotPool {
    std::mutex mutex;
    std::vector<std::unique_ptr<EsdfSnapshot>> free;  // at most one: the rest are deleted
  };
  std::shared_ptr<const EsdfSnapshot> Share(std::unique_ptr<EsdfSnapshot> snapshot) const;

  std::shared_ptr<SnapshotPool> pool_;
  mutable std::mutex publish_mutex_;
  std::shared_ptr<const EsdfSnapshot> published_;  // guarded by publish_mutex_
};

}  // namespace warmstart::mapping
