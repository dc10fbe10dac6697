#include "mapping/esdf.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"

namespace warmstart::mapping {
namespace {

using ::testing::HasSubstr;

GridGeometry MakeGeometry(int nx, int ny, int nz, double res = 0.1) {
  GridGeometry g;
  g.origin_m = Eigen::Vector3d(-1.3, 0.7, 0.4);
  g.resolution_m = res;
  g.size_cells = Eigen::Vector3i(nx, ny, nz);
  return g;
}

std::vector<uint8_t> RandomGrid(const GridGeometry& g, double density, uint32_t seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution occupied(density);
  std::vector<uint8_t> grid(g.num_cells());
  for (auto& c : grid) c = occupied(rng) ? 1 : 0;
  return grid;
}

// The documented convention, by brute force over all cell pairs.
std::vector<float> BruteForce(const GridGeometry& g, const std::vector<uint8_t>& obstacle,
                              const EsdfOptions& options) {
  const double res = g.resolution_m;
  const double shift = options.half_cell_shift ? 0.5 * res : 0.0;
  const double cap = std::min(options.max_distance_m, g.size_cells.cast<double>().norm() * res);
  std::vector<float> out(g.num_cells());
  for (int64_t a = 0; a < g.num_cells(); ++a) {
    const Eigen::Vector3i ca = g.CellOfIndex(a);
    int64_t best = -1;
    for (int64_t b = 0; b < g.num_cells(); ++b) {
      if (obstacle[b] == obstacle[a]) continue;
      const Eigen::Vector3i cb = g.CellOfIndex(b);
      const int64_t d2 = (ca - cb).cast<int64_t>().squaredNorm();
      if (best < 0 || d2 < best) best = d2;
    }
    double magnitude = cap;
    if (best >= 0) {
      magnitude = std::min(
          static_cast<double>(static_cast<float>(std::sqrt(static_cast<double>(best)) * res)) -
              shift,
          cap);
    }
    out[a] = static_cast<float>(obstacle[a] ? -magnitude : magnitude);
  }
  return out;
}

void ExpectExact(const GridGeometry& g, const std::vector<uint8_t>& grid,
                 const EsdfOptions& options) {
  const EsdfMap map(g, grid, options);
  const std::vector<float> expected = BruteForce(g, grid, options);
  int mismatches = 0;
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    if (map.DistanceAtCell(i) != expected[i] && ++mismatches < 5) {
      ADD_FAILURE() << "cell " << g.CellOfIndex(i).transpose() << ": esdf " << map.DistanceAtCell(i)
                    << " vs brute force " << expected[i];
    }
    // The interpolant passes through the cell-centre values.
    const Eigen::Vector3i c = g.CellOfIndex(i);
    EXPECT_NEAR(map.Distance(g.CellCenter(c.x(), c.y(), c.z()), nullptr), expected[i], 1e-6);
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(EsdfTest, MatchesBruteForce2d) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const GridGeometry g = MakeGeometry(37 + seed, 23 + 2 * seed, 1);
    ExpectExact(g, RandomGrid(g, 0.03 + 0.08 * seed, seed), {});
  }
}

TEST(EsdfTest, MatchesBruteForce3d) {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const GridGeometry g = MakeGeometry(13 + seed, 11, 7 + seed);
    ExpectExact(g, RandomGrid(g, 0.02 + 0.1 * seed, 100 + seed), {});
  }
}

TEST(EsdfTest, MatchesBruteForceWithShiftAndTruncation) {
  EsdfOptions options;
  options.half_cell_shift = true;
  options.max_distance_m = 0.45;
  const GridGeometry g2 = MakeGeometry(41, 29, 1);
  ExpectExact(g2, RandomGrid(g2, 0.05, 7), options);
  const GridGeometry g3 = MakeGeometry(17, 15, 12);
  ExpectExact(g3, RandomGrid(g3, 0.04, 8), options);
}

TEST(EsdfTest, SparseAndDegenerateGrids) {
  const GridGeometry g = MakeGeometry(30, 20, 1);
  std::vector<uint8_t> single(g.num_cells(), 0);
  single[g.Index(29, 0, 0)] = 1;  // one obstacle in a corner
  ExpectExact(g, single, {});
  const double diagonal_m = g.size_cells.cast<double>().norm() * g.resolution_m;
  const EsdfMap empty(g, std::vector<uint8_t>(g.num_cells(), 0));
  EXPECT_FLOAT_EQ(empty.DistanceAtCell(0), diagonal_m);
  const EsdfMap full(g, std::vector<uint8_t>(g.num_cells(), 1));
  EXPECT_FLOAT_EQ(full.DistanceAtCell(17), -diagonal_m);
  const GridGeometry line = MakeGeometry(1, 25, 1);
  ExpectExact(line, RandomGrid(line, 0.2, 9), {});
}

TEST(EsdfTest, SubRegionRecomputationEqualsFullTransform) {
  for (const bool is_3d : {false, true}) {
    const GridGeometry g = is_3d ? MakeGeometry(40, 30, 14) : MakeGeometry(90, 70, 1);
    EsdfOptions options;
    options.max_distance_m = 0.6;
    std::vector<uint8_t> grid = RandomGrid(g, 0.02, 11);
    EsdfMap incremental(g, grid, options);
    std::mt19937 rng(5);
    for (int round = 0; round < 5; ++round) {
      CellBox changed = CellBox::Empty();
      const Eigen::Vector3i corner(rng() % (g.size_cells.x() - 6), rng() % (g.size_cells.y() - 6),
                                   is_3d ? rng() % (g.size_cells.z() - 3) : 0);
      for (int k = 0; k < (is_3d ? 3 : 1); ++k) {
        for (int j = 0; j < 6; ++j) {
          for (int i = 0; i < 6; ++i) {
            const Eigen::Vector3i c = corner + Eigen::Vector3i(i, j, k);
            const int64_t idx = g.Index(c);
            const bool obstacle = rng() % 3 == 0;
            grid[idx] = obstacle;
            incremental.SetCell(idx, obstacle ? Occupancy::kOccupied : Occupancy::kFree, obstacle);
            changed.Extend(c);
          }
        }
      }
      const CellBox written = incremental.RecomputeDistances(changed);
      EXPECT_LT(written.num_cells(), g.num_cells());
      const EsdfMap full(g, grid, options);
      EXPECT_EQ(incremental.distances_m(), full.distances_m()) << "round " << round;
    }
  }
}

// Points whose continuous cell coordinates stay `margin` away from cell-centre lines, where
// the interpolant has kinks.
Eigen::Vector3d RandomInteriorPoint(const GridGeometry& g, std::mt19937* rng, double margin) {
  std::uniform_real_distribution<double> frac(margin, 1.0 - margin);
  Eigen::Vector3d p;
  for (int a = 0; a < 3; ++a) {
    const int n = g.size_cells[a];
    const int base = n > 1 ? static_cast<int>((*rng)() % (n - 1)) : 0;
    p[a] = g.origin_m[a] + (base + 0.5 + (n > 1 ? frac(*rng) : 0.0)) * g.resolution_m;
  }
  return p;
}

TEST(EsdfTest, GradientMatchesFiniteDifferences) {
  for (const bool is_3d : {false, true}) {
    const GridGeometry g = is_3d ? MakeGeometry(20, 18, 16) : MakeGeometry(50, 40, 1);
    const EsdfMap map(g, RandomGrid(g, 0.05, 3));
    std::mt19937 rng(17);
    const double h = 1e-6;
    for (int n = 0; n < 500; ++n) {
      const Eigen::Vector3d p = RandomInteriorPoint(g, &rng, 0.01);
      Eigen::Vector3d gradient;
      const double d = map.Distance(p, &gradient);
      EXPECT_EQ(d, map.Distance(p, nullptr));
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[a] = h;
        const double fd = (map.Distance(p + e, nullptr) - map.Distance(p - e, nullptr)) / (2 * h);
        EXPECT_NEAR(gradient[a], fd, 1e-5) << "axis " << a << " at " << p.transpose();
      }
      if (!is_3d) {
        EXPECT_EQ(gradient.z(), 0.0);
      }
    }
  }
}

TEST(EsdfTest, QueriesOutsideClampToTheNearestInsidePoint) {
  for (const bool is_3d : {false, true}) {
    const GridGeometry g = is_3d ? MakeGeometry(12, 10, 8) : MakeGeometry(30, 20, 1);
    const EsdfMap map(g, RandomGrid(g, 0.1, 21));
    // The box of cell centres.
    const Eigen::Vector3d lo = g.CellCenter(0, 0, 0);
    const Eigen::Vector3d hi =
        g.CellCenter(g.size_cells.x() - 1, g.size_cells.y() - 1, g.size_cells.z() - 1);
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    for (int n = 0; n < 300; ++n) {
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) p[a] = lo[a] + u(rng) * (hi[a] - lo[a] + 1.0);
      const Eigen::Vector3d clamped = p.cwiseMax(lo).cwiseMin(hi);
      Eigen::Vector3d gradient, gradient_clamped;
      Eigen::Vector3d q = clamped;
      if (!is_3d) q.z() = p.z();  // 2D: z is ignored
      EXPECT_NEAR(map.Distance(p, &gradient), map.Distance(q, &gradient_clamped), 1e-12);
      for (int a = 0; a < (is_3d ? 3 : 2); ++a) {
        if (p[a] < lo[a] || p[a] > hi[a]) {
          EXPECT_EQ(gradient[a], 0.0);
        } else {
          EXPECT_NEAR(gradient[a], gradient_clamped[a], 1e-9);
        }
      }
    }
    // Far outside.
    EXPECT_NEAR(map.Distance(Eigen::Vector3d(1e6, -1e6, 1e6), nullptr),
                map.Distance(Eigen::Vector3d(hi.x(), lo.y(), is_3d ? hi.z() : 0.0), nullptr),
                1e-12);
  }
}

TEST(EsdfTest, TwoDimensionalGridIgnoresZ) {
  const GridGeometry g = MakeGeometry(30, 20, 1);
  const EsdfMap map(g, RandomGrid(g, 0.1, 2));
  const Eigen::Vector3d p(0.33, 1.61, 0.0);
  Eigen::Vector3d g1, g2;
  EXPECT_EQ(map.Distance(p, &g1), map.Distance(p + Eigen::Vector3d(0, 0, 17.0), &g2));
  EXPECT_EQ(g1, g2);
  EXPECT_EQ(map.At(p), map.At(p + Eigen::Vector3d(0, 0, -3.0)));
  EXPECT_TRUE(map.bounds().Contains(Eigen::Vector3d(0.0, 1.0, 100.0)));
}

TEST(EsdfTest, AtReportsCellStatesAndUnknownOutside) {
  const GridGeometry g = MakeGeometry(10, 10, 5);
  std::vector<uint8_t> grid(g.num_cells(), 0);
  grid[g.Index(3, 4, 2)] = 1;
  const EsdfMap map(g, grid);
  EXPECT_EQ(map.At(g.CellCenter(3, 4, 2)), Occupancy::kOccupied);
  EXPECT_EQ(map.At(g.CellCenter(3, 5, 2)), Occupancy::kFree);
  EXPECT_EQ(map.At(g.origin_m - Eigen::Vector3d(0.01, 0, 0)), Occupancy::kUnknown);
  EXPECT_EQ(map.resolution(), 0.1);
  EXPECT_TRUE(map.bounds().min.isApprox(g.origin_m));
  EXPECT_TRUE(map.bounds().max.isApprox(g.origin_m + Eigen::Vector3d(1.0, 1.0, 0.5)));
}

TEST(EsdfTest, RejectsBadInput) {
  const GridGeometry g = MakeGeometry(10, 10, 1);
  try {
    EsdfMap map(g, std::vector<uint8_t>(7, 0));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 100 cells, got 7"));
  }
  GridGeometry bad = g;
  bad.resolution_m = -1;
  try {
    EsdfMap map(bad, std::vector<uint8_t>(100, 0));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("resolution_m: expected a number > 0, got -1"));
  }
}

}  // namespace
}  // namespace warmstart::mapping
