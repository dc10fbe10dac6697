#include "mapping/row_ray_ends.h"

#include "common/target_clones.h"

namespace warmstart::mapping {
namespace {

// ShortenIntoBox on one axis, with one division: (hi - o) / d or (lo - o) / d, whichever the
// scalar code would have taken.
inline double Shorten(double o, double d, double lo, double hi, double s1) {
  const double e = o + s1 * d;
  const bool above = e > hi, below = e < lo;
  const double to_bound = (above ? hi - o : lo - o) / d;
  return (above | below) ? to_bound : s1;
}

// ClampedCell on one axis: FloorToInt, then the clamp to [0, last].
inline int Cell(double cells, int last) {
  const int i = static_cast<int>(cells);
  const int floor = cells < i ? i - 1 : i;
  return floor < 0 ? 0 : (floor > last ? last : floor);
}

}  // namespace

// The same arithmetic, operation for operation, as OccupancyMap::CastRays' general path
// (ShortenIntoBox, FloorToInt, ClampedCell), written branch-free so that GCC vectorises it. This
// file is compiled without FMA contraction, so the AVX2 and AVX-512 clones round as the scalar
// code does, and without trapping math, which only lets GCC select between values it computed
// anyway (an if-converted division may divide by zero in a lane whose result is not taken).
WARMSTART_TARGET_CLONES void RowRayEnds(const RowRayInputs& in, int padded_columns,
                                        const float* __restrict depth_m,
                                        const double* __restrict norm,
                                        const double* __restrict far_z,
                                        const double* __restrict ray_x,
                                        int32_t* __restrict end_code) {
  const double r0 = in.row_dir[0], r1 = in.row_dir[1], r2 = in.row_dir[2];
  const double c0 = in.column_dir[0], c1 = in.column_dir[1], c2 = in.column_dir[2];
  const double o0 = in.origin[0], o1 = in.origin[1], o2 = in.origin[2];
  const double lo0 = in.lo[0], lo1 = in.lo[1], lo2 = in.lo[2];
  const double hi0 = in.hi[0], hi1 = in.hi[1], hi2 = in.hi[2];
  const double g0 = in.grid_origin[0], g1 = in.grid_origin[1], g2 = in.grid_origin[2];
  const double inv_res = in.inv_res, min_range = in.min_range_m, max_range = in.max_range_m;
  const int last0 = in.last[0], last1 = in.last[1], last2 = in.is_2d ? 0 : in.last[2];
  const int32_t nx = in.nx, nxy = in.nxy;
  for (int column = 0; column < padded_columns; ++column) {
    const float z = depth_m[column];
    const double zd = static_cast<double>(z);
    const double length_m = zd * norm[column];
    const bool integrated = (z > 0) & !(length_m < min_range);
    const bool within_range = length_m <= max_range;
    const double s_end = within_range ? zd : far_z[column];
    const double x = ray_x[column];
    const double d0 = r0 + c0 * x, d1 = r1 + c1 * x, d2 = r2 + c2 * x;
    double s1 = Shorten(o0, d0, lo0, hi0, s_end);
    s1 = Shorten(o1, d1, lo1, hi1, s1);
    s1 = Shorten(o2, d2, lo2, hi2, s1);
    const bool hit = within_range & !(s1 < s_end);
    const int i = Cell((o0 + s1 * d0 - g0) * inv_res, last0);
    const int j = Cell((o1 + s1 * d1 - g1) * inv_res, last1);
    const int k = Cell((o2 + s1 * d2 - g2) * inv_res, last2);
    const int32_t index = i + nx * j + nxy * k;
    end_code[column] = integrated ? 2 * index + (hit ? 1 : 0) : kSkipRay;
  }
}

}  // namespace warmstart::mapping
