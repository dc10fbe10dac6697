#include "mapping/occupancy_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "mapping/row_ray_ends.h"

namespace warmstart::mapping {
namespace {

constexpr uint8_t kTraced = 1;  // a ray from the camera centre to this end cell was traced
constexpr uint8_t kHit = 2;
constexpr uint8_t kMiss = 4;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// std::floor for values well inside the int range, without the libm call or its emulation
// (the build targets baseline x86-64, which has no rounding instruction).
int FloorToInt(double x) {
  const int i = static_cast<int>(x);
  return x < i ? i - 1 : i;
}

// The cell at grid coordinates `cells`, clamped into the grid (the only layer in 2D).
Eigen::Vector3i ClampedCell(const Eigen::Vector3d& cells, const Eigen::Vector3i& last, bool is_2d) {
  return Eigen::Vector3i(std::clamp(FloorToInt(cells.x()), 0, last.x()),
                         std::clamp(FloorToInt(cells.y()), 0, last.y()),
                         is_2d ? 0 : std::clamp(FloorToInt(cells.z()), 0, last.z()));
}

// Shortens the ray o + s * dir, s in [0, s1], whose start lies in the box [lo, hi], so that it
// ends in the box. Checked per axis, which is what makes the common case (no clipping) cheap;
// shortening along one axis keeps the earlier axes inside (the box is convex and contains the
// start).
void ShortenIntoBox(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi, double* s1) {
  for (int a = 0; a < 3; ++a) {
    const double e = o[a] + *s1 * dir[a];
    if (e > hi[a]) {
      *s1 = (hi[a] - o[a]) / dir[a];
    } else if (e < lo[a]) {
      *s1 = (lo[a] - o[a]) / dir[a];
    }
  }
}

// Clips o + s * dir, s in [s0, s1], to the box [lo, hi] (slab method); false when nothing of it
// is left.
bool ClipToBox(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi, double* s0, double* s1) {
  bool empty = false;
  for (int a = 0; a < 3 && !empty; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      empty = o[a] < lo[a] || o[a] > hi[a];
      continue;
    }
    const double ta = (lo[a] - o[a]) / dir[a], tb = (hi[a] - o[a]) / dir[a];
    *s0 = std::max(*s0, std::min(ta, tb));
    *s1 = std::min(*s1, std::max(ta, tb));
    empty = *s0 > *s1;
  }
  return !empty;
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

void OccupancyMap::PrepareRayTable(const CameraIntrinsics& in) {
  const int stride = config_.pixel_stride;
  // Integrate() only accepts fx, fy > 0, so the default (fx = 0) never matches a real image.
  if (ray_table_intrinsics_ == in) return;
  ray_x_.clear();
  ray_y_.clear();
  ray_norm_.clear();
  ray_norm_.reserve((in.width_px / stride + 1) * static_cast<size_t>(in.height_px / stride + 1));
  for (int pu = 0; pu < in.width_px; pu += stride) ray_x_.push_back((pu + 0.5 - in.cx_px) / in.fx_px);
  for (int pv = 0; pv < in.height_px; pv += stride) ray_y_.push_back((pv + 0.5 - in.cy_px) / in.fy_px);
  for (const double y : ray_y_) {
    for (const double x : ray_x_) ray_norm_.push_back(std::sqrt(x * x + y * y + 1.0));
  }
  // RowRayEnds' copies, each row padded to whole vectors (the padding is never read back).
  const size_t columns = ray_x_.size();
  const size_t padded = (columns + kRowRayLanes - 1) / kRowRayLanes * kRowRayLanes;
  lane_ray_x_.assign(padded, 0.0);
  std::copy(ray_x_.begin(), ray_x_.end(), lane_ray_x_.begin());
  lane_norm_.assign(padded * ray_y_.size(), 1.0);
  lane_far_z_.assign(padded * ray_y_.size(), 1.0);
  for (size_t row = 0; row < ray_y_.size(); ++row) {
    for (size_t column = 0; column < columns; ++column) {
      const double norm = ray_norm_[row * columns + column];
      lane_norm_[row * padded + column] = norm;
      lane_far_z_[row * padded + column] = config_.max_range_m / norm;
    }
  }
  ray_table_intrinsics_ = in;
}

AlignedBox OccupancyMap::RayBox() const {
  AlignedBox box = geometry_.Bounds();
  if (geometry_.is_2d()) {
    box.min.z() = config_.band_min_z_m;
    box.max.z() = config_.band_max_z_m;
  }
  return box;
}

void OccupancyMap::CastRays(const DepthImage& depth, IntegrationStats* stats) {
  const CameraIntrinsics& in = depth.intrinsics;
  PrepareRayTable(in);
  const Eigen::Matrix3d R = T_camera_world_.rotation().transpose();
  const Eigen::Vector3d o = camera_origin_m_;
  const bool is_2d = geometry_.is_2d();
  const AlignedBox ray_box = RayBox();
  const Eigen::Vector3d lo = ray_box.min, hi = ray_box.max;
  const double inv_res = 1.0 / geometry_.resolution_m;
  const Eigen::Vector3i last = geometry_.size_cells - Eigen::Vector3i::Ones();
  const Eigen::Vector3d origin_m = geometry_.origin_m;
  const int64_t nx = geometry_.size_cells.x(), nxy = nx * geometry_.size_cells.y();
  const float* depth_m = depth.depth_m.data();
  const int stride = config_.pixel_stride;
  const double min_range_m = config_.min_range_m, max_range_m = config_.max_range_m;
  // With the camera inside the box every ray starts in it (s0 = 0), and clipping only shortens
  // a ray whose end point lies outside (ShortenIntoBox).
  const bool camera_inside = (o.array() >= lo.array()).all() && (o.array() <= hi.array()).all();
  uint8_t* flags = flags_.data();
  const int columns = static_cast<int>(ray_x_.size());
  RowRayInputs row_inputs;
  for (int a = 0; a < 3; ++a) {
    row_inputs.column_dir[a] = R(a, 0);
    row_inputs.origin[a] = o[a];
    row_inputs.lo[a] = lo[a];
    row_inputs.hi[a] = hi[a];
    row_inputs.grid_origin[a] = origin_m[a];
    row_inputs.last[a] = last[a];
  }
  row_inputs.inv_res = inv_res;
  row_inputs.nx = static_cast<int32_t>(nx);
  row_inputs.nxy = static_cast<int32_t>(nxy);
  row_inputs.is_2d = is_2d;
  // A ray ends at most max_range_m from the camera (up to rounding, far below the 1 mm here).
  const double reach_m = max_range_m + 1e-3;
  row_inputs.inside_xy = o.x() - lo.x() > reach_m && hi.x() - o.x() > reach_m &&
                         o.y() - lo.y() > reach_m && hi.y() - o.y() > reach_m;
  row_inputs.min_range_m = min_range_m;
  row_inputs.max_range_m = max_range_m;
  const int padded_columns = static_cast<int>(lane_ray_x_.size());
  row_depth_m_.assign(padded_columns, std::numeric_limits<float>::quiet_NaN());  // pads: skipped
  row_end_code_.resize(padded_columns);
  for (int row = 0; row < static_cast<int>(ray_y_.size()); ++row) {
    const int pv = row * stride;
    const Eigen::Vector3d row_dir = R.col(1) * ray_y_[row] + R.col(2);
    const float* depth_row = depth_m + static_cast<int64_t>(pv) * in.width_px;
    const double* norm_row = ray_norm_.data() + static_cast<int64_t>(row) * columns;
    if (camera_inside) {
      // Every ray starts at the camera centre: the end cells of the whole row at once, then
      // each ray in column order (the flags make the order matter).
      for (int column = 0; column < columns; ++column) {
        row_depth_m_[column] = depth_row[column * stride];
      }
      for (int a = 0; a < 3; ++a) row_inputs.row_dir[a] = row_dir[a];
      const int64_t lane_row = static_cast<int64_t>(row) * padded_columns;
      RowRayEnds(row_inputs, padded_columns, row_depth_m_.data(), lane_norm_.data() + lane_row,
                 lane_far_z_.data() + lane_row, lane_ray_x_.data(), row_end_code_.data());
      // Counted in locals: the byte stores to flags may alias *stats.
      const int32_t* codes = row_end_code_.data();
      int64_t rays = 0, rays_traced = 0;
      for (int column = 0; column < columns; ++column) {
        const int32_t code = codes[column];
        if (code == kSkipRay) continue;
        ++rays;
        const bool hit = code & 1;
        const int64_t end_index = code >> 1;
        if (flags[end_index] & kTraced) {
          flags[end_index] |= hit ? kHit : kMiss;
          continue;
        }
        const Eigen::Vector3d dir = row_dir + R.col(0) * ray_x_[column];
        // The general path's start with s0 = 0, written the same way so it rounds the same.
        Eigen::Vector3d start_cells = (o + 0.0 * dir - origin_m) * inv_res;
        if (is_2d) start_cells.z() = 0.5;
        Trace(start_cells, geometry_.CellOfIndex(end_index), hit, true);
        ++rays_traced;
      }
      stats->rays += rays;
      stats->rays_traced += rays_traced;
      continue;
    }
    for (int column = 0; column < columns; ++column) {
      const float z = depth_row[column * stride];
      if (!(z > 0)) continue;  // NaN or non-positive: invalid pixel
      // Direction (ray_x, ray_y, 1) in the camera frame; its length per metre of z-depth.
      const double norm = norm_row[column];
      const double length_m = static_cast<double>(z) * norm;
      if (length_m < min_range_m) continue;
      ++stats->rays;
      bool hit = length_m <= max_range_m;
      const double s_end = hit ? static_cast<double>(z) : max_range_m / norm;
      const Eigen::Vector3d dir = row_dir + R.col(0) * ray_x_[column];
      double s0 = 0.0, s1 = s_end;
      if (camera_inside) {
        ShortenIntoBox(o, dir, lo, hi, &s1);
      } else if (!ClipToBox(o, dir, lo, hi, &s0, &s1)) {
        continue;
      }
      if (s1 < s_end) hit = false;  // the return lies outside the map (or the band)
      const Eigen::Vector3d end_cells = (o + s1 * dir - origin_m) * inv_res;
      const Eigen::Vector3i end = ClampedCell(end_cells, last, is_2d);
      const int64_t end_index = end.x() + nx * end.y() + nxy * end.z();
      if (s0 == 0.0 && (flags[end_index] & kTraced)) {
        // A ray from the camera centre to this end cell was traced: the same cells again.
        flags[end_index] |= hit ? kHit : kMiss;
        continue;
      }
      Eigen::Vector3d start_cells = (o + s0 * dir - origin_m) * inv_res;
      if (is_2d) start_cells.z() = 0.5;
      Trace(start_cells, end, hit, s0 == 0.0);
      ++stats->rays_traced;
    }
  }
}

void OccupancyMap::Trace(const Eigen::Vector3d& start_cells, const Eigen::Vector3i& end, bool hit,
                         bool from_camera) {
  // Locals, not members: a store to the byte flags may alias any member, so the compiler would
  // reload them after each one.
  uint8_t* flags = flags_.data();
  int32_t* touched = touched_.data();
  int64_t touched_count = touched_count_;
  auto mark = [&](int64_t index, uint8_t bit) {
    if (flags[index] == 0) touched[touched_count++] = static_cast<int32_t>(index);
    flags[index] |= bit;
  };
  const int64_t end_index = geometry_.Index(end);
  if (from_camera) mark(end_index, kTraced);
  const Eigen::Vector3i last = geometry_.size_cells - Eigen::Vector3i::Ones();
  Eigen::Vector3i cell;
  for (int a = 0; a < 3; ++a) {
    cell[a] = std::clamp(static_cast<int>(std::floor(start_cells[a])), 0, last[a]);
  }
  const int64_t strides[3] = {1, geometry_.size_cells.x(),
                              int64_t{geometry_.size_cells.x()} * geometry_.size_cells.y()};
  int remaining[3];
  int step[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    const int diff = end[a] - cell[a];
    remaining[a] = std::abs(diff);
    step[a] = diff > 0 ? 1 : -1;
    const double d = (end[a] + 0.5) - start_cells[a];
    t_delta[a] = std::abs(d) > 1e-12 ? 1.0 / std::abs(d) : std::numeric_limits<double>::infinity();
    const double to_boundary =
        step[a] > 0 ? cell[a] + 1.0 - start_cells[a] : start_cells[a] - cell[a];
    t_max[a] = remaining[a] > 0 ? std::max(0.0, to_boundary) * t_delta[a]
                                : std::numeric_limits<double>::infinity();
  }
  int64_t index = geometry_.Index(cell);
  if (remaining[2] == 0) {
    // The same walk restricted to x and y (every ray of the 2D layout), in scalars.
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double tx = t_max[0], ty = t_max[1];
    int rx = remaining[0], ry = remaining[1];
    const int64_t step_x = step[0], step_y = step[1] * strides[1];
    for (int total = rx + ry; total > 0; --total) {
      mark(index, kMiss);
      if (ty < tx) {
        index += step_y;
        ty = --ry > 0 ? ty + t_delta[1] : kInf;
      } else {
        index += step_x;
        tx = --rx > 0 ? tx + t_delta[0] : kInf;
      }
    }
    mark(end_index, hit ? kHit : kMiss);
    touched_count_ = touched_count;
    return;
  }
  int total = remaining[0] + remaining[1] + remaining[2];
  for (; total > 0; --total) {
    mark(index, kMiss);
    int a = 0;
    if (remaining[1] > 0 && (remaining[a] == 0 || t_max[1] < t_max[a])) a = 1;
    if (remaining[2] > 0 && (remaining[a] == 0 || t_max[2] < t_max[a])) a = 2;
    index += step[a] * strides[a];
    --remaining[a];
    t_max[a] = remaining[a] > 0 ? t_max[a] + t_delta[a] : std::numeric_limits<double>::infinity();
  }
  mark(end_index, hit ? kHit : kMiss);
  touched_count_ = touched_count;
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
