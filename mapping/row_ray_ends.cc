#include "mapping/row_ray_ends.h"

#include "common/target_clones.h"

namespace warmstart::mapping {
namespace {

// ShortenIntoBox on one axis: (hi - o) / d or (lo - o) / d, whichever the scalar code would
// have taken, or s1 unchanged.
inline double Shorten(double o, double d, double lo, double hi, double s1) {
  const double e = o + s1 * d;
  const double to_bound = (e > hi ? hi - o : lo - o) / d;
  const double outside = e > hi ? 1.0 : (e < lo ? 1.0 : 0.0);
  return outside != 0.0 ? to_bound : s1;
}

// ClampedCell on one axis. Truncation instead of FloorToInt gives the same cell: the two differ
// only below 0, where the clamp makes both 0.
inline int32_t Cell(double cells, int32_t last) {
  const int32_t i = static_cast<int32_t>(cells);
  return i < 0 ? 0 : (i > last ? last : i);
}

// The loop of RowRayEnds; kShortenXY false skips ShortenIntoBox's x and y tests, which would all
// be false. The flags are doubles (0 or 1) selected from comparisons, a form GCC vectorises
// (with C++ bools it gives up on the mask conversions).
template <bool kShortenXY>
WARMSTART_TARGET_CLONES void RowLoop(const RowRayInputs& in, int padded_columns,
                                     const float* __restrict depth_m, const double* __restrict norm,
                                     const double* __restrict far_z, const double* __restrict ray_x,
                                     int32_t* __restrict end_code) {
  const double r0 = in.row_dir[0], r1 = in.row_dir[1], r2 = in.row_dir[2];
  const double c0 = in.column_dir[0], c1 = in.column_dir[1], c2 = in.column_dir[2];
  const double o0 = in.origin[0], o1 = in.origin[1], o2 = in.origin[2];
  const double lo0 = in.lo[0], lo1 = in.lo[1], lo2 = in.lo[2];
  const double hi0 = in.hi[0], hi1 = in.hi[1], hi2 = in.hi[2];
  const double g0 = in.grid_origin[0], g1 = in.grid_origin[1], g2 = in.grid_origin[2];
  const double inv_res = in.inv_res, min_range = in.min_range_m, max_range = in.max_range_m;
  const int32_t last0 = in.last[0], last1 = in.last[1], last2 = in.is_2d ? 0 : in.last[2];
  const int32_t nx = in.nx, nxy = in.nxy;
  for (int column = 0; column < padded_columns; ++column) {
    const double z = static_cast<double>(depth_m[column]);
    const double length_m = z * norm[column];
    const double valid = z > 0 ? 1.0 : 0.0;  // not NaN, not <= 0
    const double integrated = length_m < min_range ? 0.0 : valid;
    const double within_range = length_m <= max_range ? 1.0 : 0.0;
    const double s_end = length_m <= max_range ? z : far_z[column];
    const double x = ray_x[column];
    const double d0 = r0 + c0 * x, d1 = r1 + c1 * x, d2 = r2 + c2 * x;
    double s1 = s_end;
    if constexpr (kShortenXY) {
      s1 = Shorten(o0, d0, lo0, hi0, s1);
      s1 = Shorten(o1, d1, lo1, hi1, s1);
    }
    s1 = Shorten(o2, d2, lo2, hi2, s1);
    const double hit = s1 < s_end ? 0.0 : within_range;  // a return outside the box is no hit
    const int32_t i = Cell((o0 + s1 * d0 - g0) * inv_res, last0);
    const int32_t j = Cell((o1 + s1 * d1 - g1) * inv_res, last1);
    const int32_t k = Cell((o2 + s1 * d2 - g2) * inv_res, last2);
    const int32_t code = 2 * (i + nx * j + nxy * k) + static_cast<int32_t>(hit);
    end_code[column] = integrated != 0.0 ? code : kSkipRay;
  }
}

}  // namespace

// The same arithmetic, operation for operation, as OccupancyMap::CastRays' general path
// (ShortenIntoBox, ClampedCell), written branch-free so that GCC vectorises it. This file is
// compiled without FMA contraction, so the AVX2 and AVX-512 clones round as the scalar code
// does, and without trapping math, which only lets GCC select between values it computed anyway
// (an if-converted division may divide by zero in a lane whose result is not taken).
void RowRayEnds(const RowRayInputs& in, int padded_columns, const float* depth_m,
                const double* norm, const double* far_z, const double* ray_x, int32_t* end_code) {
  if (in.inside_xy) {
    RowLoop<false>(in, padded_columns, depth_m, norm, far_z, ray_x, end_code);
  } else {
    RowLoop<true>(in, padded_columns, depth_m, norm, far_z, ray_x, end_code);
  }
}

}  // namespace warmstart::mapping
