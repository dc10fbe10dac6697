#include "mapping/occupancy_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "common/error.h"

namespace warmstart::mapping {
namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

MappingConfig Validated(MappingConfig config) {
  config.Validate();
  return config;
}

EsdfMap InitialMap(const MappingConfig& config) {
  const GridGeometry g = config.Geometry();
  const uint8_t unknown_is_obstacle = config.unknown_policy == UnknownPolicy::kFree ? 0 : 1;
  return EsdfMap(g, std::vector<uint8_t>(g.num_cells(), static_cast<uint8_t>(Occupancy::kUnknown)),
                 std::vector<uint8_t>(g.num_cells(), unknown_is_obstacle), config.Esdf());
}

}  // namespace

OccupancyMap::OccupancyMap(MappingConfig config)
    : config_(Validated(std::move(config))),
      geometry_(config_.Geometry()),
      working_(InitialMap(config_)),
      log_odds_(geometry_.num_cells(), 0.0f),
      flags_(geometry_.num_cells(), 0) {
  pool_ = std::make_shared<SnapshotPool>();
  pool_->free.reserve(1);  // so that handing a buffer back never allocates
  published_ = Share(std::make_unique<EsdfSnapshot>(working_, config_.unknown_policy, 0, 0.0));
  // The second buffer, allocated (and its pages touched) now rather than in the first frame.
  pool_->free.push_back(std::make_unique<EsdfSnapshot>(working_, config_.unknown_policy, 0, 0.0));
  touched_.resize(geometry_.num_cells());  // a cell is listed at most once a frame
}

std::shared_ptr<const EsdfSnapshot> OccupancyMap::Share(
    std::unique_ptr<EsdfSnapshot> snapshot) const {
  return std::shared_ptr<const EsdfSnapshot>(snapshot.release(),
                                             [pool = pool_](EsdfSnapshot* released) {
                                               std::unique_ptr<EsdfSnapshot> owned(released);
                                               std::lock_guard<std::mutex> lock(pool->mutex);
                                               if (pool->free.empty())
                                                 pool->free.push_back(std::move(owned));
                                             });
}

std::shared_ptr<const EsdfSnapshot> OccupancyMap::Snapshot() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return published_;
}

double OccupancyMap::Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  return Snapshot()->Distance(p, gradient);
}

Occupancy OccupancyMap::At(const Eigen::Vector3d& p) const { return Snapshot()->At(p); }

Occupancy OccupancyMap::Classify(float log_odds) const {
  if (log_odds > config_.occupied_threshold_log_odds) return Occupancy::kOccupied;
  if (log_odds < config_.free_threshold_log_odds) return Occupancy::kFree;
  return Occupancy::kUnknown;
}

bool OccupancyMap::InView(const Eigen::Vector3i& cell) const {
  if (!have_view_) return false;
  Eigen::Vector3d c = geometry_.CellCenter(cell.x(), cell.y(), cell.z());
  if (geometry_.is_2d()) {
    c.z() = std::clamp(camera_origin_m_.z(), config_.band_min_z_m, config_.band_max_z_m);
  }
  const Eigen::Vector3d p = T_camera_world_ * c;
  if (!(p.z() > 0) || p.squaredNorm() > config_.max_range_m * config_.max_range_m) return false;
  const double u = intrinsics_.fx_px * p.x() / p.z() + intrinsics_.cx_px;
  const double v = intrinsics_.fy_px * p.y() / p.z() + intrinsics_.cy_px;
  return u >= 0 && u < intrinsics_.width_px && v >= 0 && v < intrinsics_.height_px;
}

bool OccupancyMap::ObstacleFor(Occupancy state, const Eigen::Vector3i& cell) const {
  switch (state) {
    case Occupancy::kOccupied:
      return true;
    case Occupancy::kFree:
      return false;
    case Occupancy::kUnknown:
      break;
  }
  switch (config_.unknown_policy) {
    case UnknownPolicy::kFree:
      return false;
    case UnknownPolicy::kOccupied:
      return true;
    case UnknownPolicy::kOptimisticWithinView:
      return !InView(cell);
  }
  return true;
}

CellBox OccupancyMap::ViewBox() const {
  // The in-view region lies inside the pyramid from the camera centre to the image corners at
  // z-depth max_range_m.
  const double z = config_.max_range_m;
  const double w = intrinsics_.width_px, h = intrinsics_.height_px;
  const Eigen::Isometry3d T_world_camera = T_camera_world_.inverse();
  CellBox box = CellBox::Empty();
  auto extend = [&](const Eigen::Vector3d& p_camera) {
    Eigen::Vector3d p = T_world_camera * p_camera;
    Eigen::Vector3i c = geometry_.CellOf(p);
    box.Extend(c);
  };
  extend(Eigen::Vector3d::Zero());
  for (double u : {0.0, w}) {
    for (double v : {0.0, h}) {
      extend(Eigen::Vector3d((u - intrinsics_.cx_px) / intrinsics_.fx_px * z,
                             (v - intrinsics_.cy_px) / intrinsics_.fy_px * z, z));
    }
  }
  return box.Dilated(1, geometry_);
}

void OccupancyMap::PrepareFrame(const DepthImage& depth, const Eigen::Isometry3d& T_world_camera) {
  T_camera_world_ = T_world_camera.inverse();
  camera_origin_m_ = T_world_camera.translation();
  intrinsics_ = depth.intrinsics;
  have_view_ = true;
  previous_view_box_ = view_box_;
  view_box_ = ViewBox();
}

void OccupancyMap::ApplyUpdates(IntegrationStats* stats) {
  const float hit = static_cast<float>(config_.hit_log_odds);
  const float miss = static_cast<float>(config_.miss_log_odds);
  const float lo = static_cast<float>(config_.min_log_odds);
  const float hi = static_cast<float>(config_.max_log_odds);
  for (int64_t t = 0; t < touched_count_; ++t) {
    const int64_t index = touched_[t];
    const uint8_t f = flags_[index];
    flags_[index] = 0;
    if ((f & (kHit | kMiss)) == 0) continue;
    const float old_l = log_odds_[index];
    const float new_l = (f & kHit) ? std::min(old_l + hit, hi) : std::max(old_l + miss, lo);
    if (new_l == old_l) continue;
    ++stats->cells_updated;
    log_odds_[index] = new_l;
    const Occupancy state = Classify(new_l);
    const Eigen::Vector3i cell = geometry_.CellOfIndex(index);
    const bool obstacle = ObstacleFor(state, cell);
    if (state != working_.StateAtCell(index) || obstacle != working_.ObstacleAtCell(index)) {
      working_.SetCell(index, state, obstacle);
      stats->changed.Extend(cell);
      ++stats->cells_changed;
    }
  }
  touched_count_ = 0;
}

void OccupancyMap::UpdateViewDependentCells(IntegrationStats* stats) {
  CellBox box = view_box_;
  box.Extend(previous_view_box_);
  for (int k = box.min.z(); k < box.max.z(); ++k) {
    for (int j = box.min.y(); j < box.max.y(); ++j) {
      for (int i = box.min.x(); i < box.max.x(); ++i) {
        const int64_t index = geometry_.Index(i, j, k);
        if (working_.StateAtCell(index) != Occupancy::kUnknown) continue;
        const Eigen::Vector3i cell(i, j, k);
        const bool obstacle = !InView(cell);
        if (obstacle != working_.ObstacleAtCell(index)) {
          working_.SetCell(index, Occupancy::kUnknown, obstacle);
          stats->changed.Extend(cell);
          ++stats->cells_changed;
        }
      }
    }
  }
}

void OccupancyMap::Publish(double stamp_s, IntegrationStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<EsdfSnapshot> next;
  {
    std::lock_guard<std::mutex> lock(pool_->mutex);
    if (!pool_->free.empty()) {
      next = std::move(pool_->free.back());
      pool_->free.pop_back();
    }
  }
  if (next) {
    next->Assign(working_, frames_integrated_, stamp_s);
  } else {  // every buffer is held by a reader
    next = std::make_unique<EsdfSnapshot>(working_, config_.unknown_policy, frames_integrated_,
                                          stamp_s);
  }
  std::shared_ptr<const EsdfSnapshot> shared = Share(std::move(next));
  {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    published_.swap(shared);
  }
  shared.reset();  // the previous snapshot: back to the pool unless a reader still holds it
  stats->publish_ms = MsSince(start);
}

IntegrationStats OccupancyMap::Integrate(const DepthImage& depth,
                                         const Eigen::Isometry3d& T_world_camera) {
  const CameraIntrinsics& in = depth.intrinsics;
  if (in.width_px < 1 || in.height_px < 1 || !(in.fx_px > 0) || !(in.fy_px > 0) ||
      depth.depth_m.size() != static_cast<size_t>(in.width_px) * in.height_px) {
    throw InputError("OccupancyMap::Integrate: depth image: expected " +
                     std::to_string(in.width_px) + " x " + std::to_string(in.height_px) +
                     " pixels with fx, fy > 0, got " + std::to_string(depth.depth_m.size()) +
                     " pixels");
  }
  IntegrationStats stats;
  auto start = std::chrono::steady_clock::now();
  PrepareFrame(depth, T_world_camera);
  CastRays(depth, &stats);
  ApplyUpdates(&stats);
  if (config_.unknown_policy == UnknownPolicy::kOptimisticWithinView) {
    UpdateViewDependentCells(&stats);
  }
  stats.raycast_ms = MsSince(start);
  start = std::chrono::steady_clock::now();
  stats.esdf_region = working_.RecomputeDistances(stats.changed);
  stats.esdf_ms = MsSince(start);
  ++frames_integrated_;
  Publish(depth.stamp_s, &stats);
  return stats;
}

}  // namespace warmstart::mapping
