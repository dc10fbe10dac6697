// OccupancyMap's ray casting: per frame, the rays of the integrated pixels, clipped to the ray
// box, each walked cell by cell from the camera centre to its end, marking the cells it passes
// as misses and its end as a hit or a miss (occupancy_map.h declares the class).

#include <algorithm>
#include <cmath>
#include <limits>

#include "mapping/occupancy_map.h"
#include "mapping/row_ray_ends.h"

namespace warmstart::mapping {
namespace {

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

// The state of the cell walk from start_cells (grid coordinates) to the cell `end`: the start
// cell, clamped into the grid, and per axis the cells left to step, the step direction, the
// walk parameter at the next cell boundary and between boundaries.
struct CellWalk {
  Eigen::Vector3i cell;
  int remaining[3];
  int step[3];
  double t_max[3], t_delta[3];
};

CellWalk StartWalk(const Eigen::Vector3d& start_cells, const Eigen::Vector3i& end,
                   const Eigen::Vector3i& last) {
  CellWalk w;
  for (int a = 0; a < 3; ++a) {
    w.cell[a] = std::clamp(static_cast<int>(std::floor(start_cells[a])), 0, last[a]);
  }
  for (int a = 0; a < 3; ++a) {
    const int diff = end[a] - w.cell[a];
    w.remaining[a] = std::abs(diff);
    w.step[a] = diff > 0 ? 1 : -1;
    const double d = (end[a] + 0.5) - start_cells[a];
    w.t_delta[a] =
        std::abs(d) > 1e-12 ? 1.0 / std::abs(d) : std::numeric_limits<double>::infinity();
    const double to_boundary =
        w.step[a] > 0 ? w.cell[a] + 1.0 - start_cells[a] : start_cells[a] - w.cell[a];
    w.t_max[a] = w.remaining[a] > 0 ? std::max(0.0, to_boundary) * w.t_delta[a]
                                    : std::numeric_limits<double>::infinity();
  }
  return w;
}

}  // namespace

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

// What every ray of one frame shares, computed once a frame by CastRays.
struct OccupancyMap::FrameRays {
  Eigen::Matrix3d R;         // camera to world rotation
  Eigen::Vector3d o;         // camera centre
  Eigen::Vector3d lo, hi;    // the ray box (RayBox)
  Eigen::Vector3d origin_m;  // of the grid
  double inv_res;
  Eigen::Vector3i last;  // the last cell index per axis
  int64_t nx, nxy;       // cells per row and per layer
  bool is_2d;
  // With the camera inside the box every ray starts in it (s0 = 0), and clipping only shortens
  // a ray whose end point lies outside (ShortenIntoBox).
  bool camera_inside;
};

void OccupancyMap::CastRays(const DepthImage& depth, IntegrationStats* stats) {
  const CameraIntrinsics& in = depth.intrinsics;
  PrepareRayTable(in);
  FrameRays f;
  f.R = T_camera_world_.rotation().transpose();
  f.o = camera_origin_m_;
  f.is_2d = geometry_.is_2d();
  const AlignedBox ray_box = RayBox();
  f.lo = ray_box.min;
  f.hi = ray_box.max;
  f.inv_res = 1.0 / geometry_.resolution_m;
  f.last = geometry_.size_cells - Eigen::Vector3i::Ones();
  f.origin_m = geometry_.origin_m;
  f.nx = geometry_.size_cells.x();
  f.nxy = f.nx * geometry_.size_cells.y();
  f.camera_inside = (f.o.array() >= f.lo.array()).all() && (f.o.array() <= f.hi.array()).all();
  RowRayInputs row_inputs = RowInputsOf(f);
  const int padded_columns = static_cast<int>(lane_ray_x_.size());
  row_depth_m_.assign(padded_columns, std::numeric_limits<float>::quiet_NaN());  // pads: skipped
  row_end_code_.resize(padded_columns);
  for (int row = 0; row < static_cast<int>(ray_y_.size()); ++row) {
    const int pv = row * config_.pixel_stride;
    const Eigen::Vector3d row_dir = f.R.col(1) * ray_y_[row] + f.R.col(2);
    const float* depth_row = depth.depth_m.data() + static_cast<int64_t>(pv) * in.width_px;
    if (f.camera_inside) {
      for (int a = 0; a < 3; ++a) row_inputs.row_dir[a] = row_dir[a];
      CastRowFromCentre(f, row_inputs, row, row_dir, depth_row, stats);
    } else {
      CastRowClipped(f, row, row_dir, depth_row, stats);
    }
  }
}

RowRayInputs OccupancyMap::RowInputsOf(const FrameRays& f) const {
  RowRayInputs row_inputs;
  for (int a = 0; a < 3; ++a) {
    row_inputs.column_dir[a] = f.R(a, 0);
    row_inputs.origin[a] = f.o[a];
    row_inputs.lo[a] = f.lo[a];
    row_inputs.hi[a] = f.hi[a];
    row_inputs.grid_origin[a] = f.origin_m[a];
    row_inputs.last[a] = f.last[a];
  }
  row_inputs.inv_res = f.inv_res;
  row_inputs.nx = static_cast<int32_t>(f.nx);
  row_inputs.nxy = static_cast<int32_t>(f.nxy);
  row_inputs.is_2d = f.is_2d;
  // A ray ends at most max_range_m from the camera (up to rounding, far below the 1 mm here).
  const double reach_m = config_.max_range_m + 1e-3;
  const Eigen::Vector3d& o = f.o;
  row_inputs.inside_xy = o.x() - f.lo.x() > reach_m && f.hi.x() - o.x() > reach_m &&
                         o.y() - f.lo.y() > reach_m && f.hi.y() - o.y() > reach_m;
  row_inputs.min_range_m = config_.min_range_m;
  row_inputs.max_range_m = config_.max_range_m;
  return row_inputs;
}

void OccupancyMap::CastRowFromCentre(const FrameRays& f, const RowRayInputs& row_inputs, int row,
                                     const Eigen::Vector3d& row_dir, const float* depth_row,
                                     IntegrationStats* stats) {
  // Every ray starts at the camera centre: the end cells of the whole row at once, then
  // each ray in column order (the flags make the order matter).
  const int stride = config_.pixel_stride;
  const int columns = static_cast<int>(ray_x_.size());
  const int padded_columns = static_cast<int>(lane_ray_x_.size());
  const Eigen::Matrix3d R = f.R;
  const Eigen::Vector3d o = f.o, origin_m = f.origin_m;
  const double inv_res = f.inv_res;
  const bool is_2d = f.is_2d;
  uint8_t* flags = flags_.data();
  for (int column = 0; column < columns; ++column) {
    row_depth_m_[column] = depth_row[column * stride];
  }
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
}

void OccupancyMap::CastRowClipped(const FrameRays& f, int row, const Eigen::Vector3d& row_dir,
                                  const float* depth_row, IntegrationStats* stats) {
  const int stride = config_.pixel_stride;
  const int columns = static_cast<int>(ray_x_.size());
  const double min_range_m = config_.min_range_m, max_range_m = config_.max_range_m;
  const Eigen::Matrix3d R = f.R;
  const Eigen::Vector3d o = f.o, lo = f.lo, hi = f.hi, origin_m = f.origin_m;
  const double inv_res = f.inv_res;
  const Eigen::Vector3i last = f.last;
  const int64_t nx = f.nx, nxy = f.nxy;
  const bool is_2d = f.is_2d, camera_inside = f.camera_inside;
  const double* norm_row = ray_norm_.data() + static_cast<int64_t>(row) * columns;
  uint8_t* flags = flags_.data();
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
  CellWalk walk = StartWalk(start_cells, end, geometry_.size_cells - Eigen::Vector3i::Ones());
  int* remaining = walk.remaining;
  const int* step = walk.step;
  double* t_max = walk.t_max;
  const double* t_delta = walk.t_delta;
  const int64_t strides[3] = {1, geometry_.size_cells.x(),
                              int64_t{geometry_.size_cells.x()} * geometry_.size_cells.y()};
  int64_t index = geometry_.Index(walk.cell);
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

}  // namespace warmstart::mapping
