#pragma once

// The per-pixel half of OccupancyMap's ray casting, for one image row at a time: where each
// ray ends, in vectors that round exactly as the scalar code does (see mapping/CMakeLists.txt).

#include <cstdint>

namespace warmstart::mapping {

// What every ray of one image row shares, for RowRayEnds.
struct RowRayInputs {
  double row_dir[3];     // the direction at ray_x = 0 (world frame, per metre of z-depth)
  double column_dir[3];  // added per unit of ray_x
  double origin[3];      // camera centre, inside the ray box
  double lo[3], hi[3];   // the ray box
  double grid_origin[3];
  double inv_res;
  int last[3];      // the last cell index per axis
  int32_t nx, nxy;  // cells per row and per layer (the grid has < 2^30 cells)
  bool is_2d;
  // The caller has shown that no ray can leave the box in x or y (the camera is farther than
  // max_range_m from those faces), so ShortenIntoBox's x and y tests are skipped.
  bool inside_xy;
  double min_range_m, max_range_m;
};

// A ray that is not integrated (invalid depth, or nearer than min_range_m); any other ray's
// code is 2 * (index of its end cell) + (1 if it ends in a hit).
constexpr int32_t kSkipRay = -1;

// Per pixel of a row whose camera centre lies inside the ray box, the code of its ray (above).
// Per column: the depth, the ray's length per metre of depth (`norm`), the depth at max range
// (max_range_m / norm) and the ray's x / z. Every array holds padded_columns (a multiple of
// kRowRayLanes, so that no scalar remainder loop runs) entries.
constexpr int kRowRayLanes = 8;
void RowRayEnds(const RowRayInputs& in, int padded_columns, const float* depth_m,
                const double* norm, const double* far_z, const double* ray_x, int32_t* end_code);

}  // namespace warmstart::mapping
