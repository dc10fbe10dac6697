#include "optimizer/reference_grid.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace warmstart::optimizer {
namespace {

// Occupied cells given by index on a 0.1 m grid over [0, 2] x [0, 1]; one cell outside them is
// unknown, which the reference reads as free.
class CellMap : public MapView {
 public:
  CellMap(std::vector<std::pair<int, int>> occupied, std::pair<int, int> unknown)
      : occupied_(std::move(occupied)), unknown_(unknown) {}
  double Distance(const Eigen::Vector3d&, Eigen::Vector3d* gradient) const override {
    if (gradient) gradient->setZero();
    return 0;
  }
  Occupancy At(const Eigen::Vector3d& p) const override {
    const std::pair<int, int> cell{static_cast<int>(std::floor(p.y() / 0.1)),
                                   static_cast<int>(std::floor(p.x() / 0.1))};
    if (cell == unknown_) return Occupancy::kUnknown;
    for (const auto& o : occupied_) {
      if (o == cell) return Occupancy::kOccupied;
    }
    return Occupancy::kFree;
  }
  AlignedBox bounds() const override {
    return {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2.0, 1.0, 3.0)};
  }
  double resolution() const override { return 0.1; }

 private:
  std::vector<std::pair<int, int>> occupied_;
  std::pair<int, int> unknown_;
};

const AlignedBox kWholeMap{Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)};

Eigen::Vector3d Centre(int row, int col) { return {(col + 0.5) * 0.1, (row + 0.5) * 0.1, 1.0}; }

TEST(ReferenceGridTest, DistancesAreTheBruteForceTransformTimesTheCellSize) {
  const std::vector<std::pair<int, int>> occupied = {{2, 3}, {7, 15}, {8, 15}, {0, 19}};
  const CellMap map(occupied, {5, 5});
  const ReferenceDistanceGrid grid(map, 0.1, 1.0, kWholeMap);
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 20; ++c) {
      double best = 1e9;
      for (const auto& [orow, ocol] : occupied) best = std::min(best, std::hypot(r - orow, c - ocol));
      EXPECT_NEAR(grid.Distance(Centre(r, c), nullptr), 0.1 * best, 1e-12) << r << "," << c;
    }
  }
  EXPECT_EQ(grid.At(Centre(5, 5)), Occupancy::kFree);  // unknown reads as free
  EXPECT_EQ(grid.At(Centre(2, 3)), Occupancy::kOccupied);
}

TEST(ReferenceGridTest, TheGradientIsUnscaledCentralDifferencesOneSidedAtTheEdges) {
  const CellMap map({{4, 10}}, {-1, -1});
  const ReferenceDistanceGrid grid(map, 0.1, 1.0, kWholeMap);
  auto d = [&](int r, int c) { return grid.Distance(Centre(r, c), nullptr); };
  Eigen::Vector3d g;
  grid.Distance(Centre(4, 13), &g);
  EXPECT_NEAR(g.x(), 0.5 * (d(4, 14) - d(4, 12)), 1e-12);  // 0.1 per cell, not 1 per metre
  EXPECT_NEAR(g.x(), 0.1, 1e-12);
  EXPECT_NEAR(g.y(), 0.5 * (d(5, 13) - d(3, 13)), 1e-12);
  EXPECT_EQ(g.z(), 0.0);
  grid.Distance(Centre(0, 0), &g);
  EXPECT_NEAR(g.x(), d(0, 1) - d(0, 0), 1e-12);
  EXPECT_NEAR(g.y(), d(1, 0) - d(0, 0), 1e-12);
}

TEST(ReferenceGridTest, CellsAreFoundByTruncationAndOutsideIsFarAndFlat) {
  const CellMap map({{0, 0}}, {-1, -1});
  const ReferenceDistanceGrid grid(map, 0.1, 1.0, kWholeMap);
  // int() truncates toward zero: -0.05 m is still cell 0, as in the reference.
  EXPECT_EQ(grid.Distance({-0.05, 0.05, 1.0}, nullptr), 0.0);
  // Anywhere inside a cell reads the cell's value: piecewise constant.
  EXPECT_EQ(grid.Distance({0.31, 0.01, 1.0}, nullptr), grid.Distance({0.39, 0.09, 1.0}, nullptr));
  Eigen::Vector3d g;
  EXPECT_EQ(grid.Distance({-0.15, 0.5, 1.0}, &g), ReferenceDistanceGrid::kOutsideDistanceM);
  EXPECT_EQ(g, Eigen::Vector3d::Zero());
  EXPECT_EQ(grid.Distance({2.05, 0.5, 1.0}, &g), ReferenceDistanceGrid::kOutsideDistanceM);
}

TEST(ReferenceGridTest, AWindowKeepsTheValuesNearItsCentre) {
  const CellMap map({{3, 4}, {6, 16}}, {-1, -1});
  const ReferenceDistanceGrid whole(map, 0.1, 1.0, kWholeMap);
  const AlignedBox window{Eigen::Vector3d(0.2, 0.1, 0), Eigen::Vector3d(1.0, 0.8, 3)};
  const ReferenceDistanceGrid part(map, 0.1, 1.0, window);
  EXPECT_EQ(part.Distance(Centre(3, 6), nullptr), whole.Distance(Centre(3, 6), nullptr));
  EXPECT_EQ(part.Distance(Centre(3, 15), nullptr), ReferenceDistanceGrid::kOutsideDistanceM);
}

TEST(SquaredDistanceTransformTest, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 9), cols = 1 + static_cast<int>(rng() % 11);
    std::vector<unsigned char> occupied(rows * cols);
    for (auto& o : occupied) o = rng() % 7 == 0;
    const std::vector<double> d = SquaredDistanceTransform(occupied, rows, cols);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        double best = std::numeric_limits<double>::infinity();
        for (int i = 0; i < rows * cols; ++i) {
          if (!occupied[i]) continue;
          const int dr = r - i / cols, dc = c - i % cols;
          best = std::min(best, static_cast<double>(dr * dr + dc * dc));
        }
        EXPECT_EQ(d[r * cols + c], best) << trial << ": " << r << "," << c;
      }
    }
  }
}

}  // namespace
}  // namespace warmstart::optimizer
