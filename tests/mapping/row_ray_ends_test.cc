// RowRayEnds against the scalar ray casting it replaces (OccupancyMap::CastRays' per-ray code,
// written out here as it reads there), lane for lane and bit for bit.
#include "mapping/row_ray_ends.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace warmstart::mapping {
namespace {

int FloorToInt(double x) {
  const int i = static_cast<int>(x);
  return x < i ? i - 1 : i;
}

// The scalar definition: skip, clip into the box axis by axis, end cell, hit.
int32_t ReferenceCode(const RowRayInputs& in, float z, double norm, double ray_x) {
  if (!(z > 0)) return kSkipRay;
  const double length_m = static_cast<double>(z) * norm;
  if (length_m < in.min_range_m) return kSkipRay;
  bool hit = length_m <= in.max_range_m;
  const double s_end = hit ? static_cast<double>(z) : in.max_range_m / norm;
  double dir[3], s1 = s_end;
  for (int a = 0; a < 3; ++a) dir[a] = in.row_dir[a] + in.column_dir[a] * ray_x;
  for (int a = 0; a < 3; ++a) {
    const double e = in.origin[a] + s1 * dir[a];
    if (e > in.hi[a]) {
      s1 = (in.hi[a] - in.origin[a]) / dir[a];
    } else if (e < in.lo[a]) {
      s1 = (in.lo[a] - in.origin[a]) / dir[a];
    }
  }
  if (s1 < s_end) hit = false;
  int cell[3];
  for (int a = 0; a < 3; ++a) {
    const double cells = (in.origin[a] + s1 * dir[a] - in.grid_origin[a]) * in.inv_res;
    cell[a] = std::clamp(FloorToInt(cells), 0, in.last[a]);
  }
  if (in.is_2d) cell[2] = 0;
  const int32_t index = cell[0] + in.nx * cell[1] + in.nxy * cell[2];
  return 2 * index + (hit ? 1 : 0);
}

RowRayInputs Inputs(bool is_2d, std::mt19937_64& rng, double* ray_y) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RowRayInputs in{};
  // The default map: x [-5, 35], y [-12, 12], 0.1 m; 2d: the band [1.5, 2.5], else z [0, 4].
  const double lo[3] = {-5, -12, is_2d ? 1.5 : 0.0}, hi[3] = {35, 12, is_2d ? 2.5 : 4.0};
  for (int a = 0; a < 3; ++a) {
    in.lo[a] = lo[a];
    in.hi[a] = hi[a];
    in.grid_origin[a] = lo[a];
  }
  // The camera's rotation, and the row's y / z (so a ray's length per metre of depth is
  // |(x, y, 1)|, as in CastRays).
  const Eigen::Matrix3d R = Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng))
                                .normalized()
                                .toRotationMatrix();
  const double row_y = 0.6 * unit(rng);
  for (int a = 0; a < 3; ++a) {
    in.row_dir[a] = R(a, 1) * row_y + R(a, 2);
    in.column_dir[a] = R(a, 0);
  }
  *ray_y = row_y;
  // The camera somewhere in the box, now and then near a face or on it.
  in.origin[0] = 35 * (0.5 + 0.5 * unit(rng)) - 4.9;
  in.origin[1] = 11.9 * unit(rng);
  in.origin[2] = is_2d ? 2.0 + 0.5 * unit(rng) : 2.0 + 1.99 * unit(rng);
  if (rng() % 4 == 0) in.origin[0] = 34.99;
  if (rng() % 4 == 0) in.origin[2] = lo[2];
  in.inv_res = 1.0 / 0.1;
  in.last[0] = 399;
  in.last[1] = 239;
  in.last[2] = is_2d ? 0 : 39;
  in.nx = 400;
  in.nxy = 400 * 240;
  in.is_2d = is_2d;
  in.min_range_m = 0.05;
  in.max_range_m = 6.0;
  // As CastRays decides it: no ray can reach the x and y faces.
  const double reach_m = in.max_range_m + 1e-3;
  in.inside_xy = true;
  for (int a = 0; a < 2; ++a) {
    in.inside_xy = in.inside_xy && in.origin[a] - lo[a] > reach_m && hi[a] - in.origin[a] > reach_m;
  }
  return in;
}

TEST(RowRayEndsTest, EveryLaneIsTheScalarRayBitForBit) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const float kSpecial[] = {std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            0.0f,
                            -0.0f,
                            -1.0f,
                            0.01f,
                            0.05f,
                            6.0f,
                            5.9999f,
                            1e-30f,
                            3e30f};
  int64_t hits = 0, clears = 0, skips = 0, inside_xy_rows = 0;
  for (bool is_2d : {true, false}) {
    for (int row = 0; row < 400; ++row) {
      double ray_y = 0;
      const RowRayInputs in = Inputs(is_2d, rng, &ray_y);
      inside_xy_rows += in.inside_xy ? 1 : 0;
      const int padded = 8 * (1 + static_cast<int>(rng() % 40));
      std::vector<float> depth(padded);
      std::vector<double> norm(padded), far_z(padded), ray_x(padded);
      std::vector<int32_t> code(padded);
      for (int c = 0; c < padded; ++c) {
        ray_x[c] = 2 * unit(rng) - 1;
        norm[c] = std::sqrt(ray_x[c] * ray_x[c] + ray_y * ray_y + 1.0);
        far_z[c] = in.max_range_m / norm[c];
        depth[c] = rng() % 5 == 0 ? kSpecial[rng() % 12] : static_cast<float>(8 * unit(rng));
      }
      RowRayEnds(in, padded, depth.data(), norm.data(), far_z.data(), ray_x.data(), code.data());
      for (int c = 0; c < padded; ++c) {
        const int32_t expected = ReferenceCode(in, depth[c], norm[c], ray_x[c]);
        ASSERT_EQ(code[c], expected) << "row " << row << " column " << c << " depth " << depth[c];
        if (expected == kSkipRay) {
          ++skips;
        } else {
          ++((expected & 1) ? hits : clears);
        }
      }
    }
  }
  // Every kind of ray was among them.
  EXPECT_GT(hits, 1000);
  EXPECT_GT(clears, 1000);
  EXPECT_GT(skips, 1000);
  EXPECT_GT(inside_xy_rows, 100);  // both loops were compared
  EXPECT_LT(inside_xy_rows, 700);
}

}  // namespace
}  // namespace warmstart::mapping
