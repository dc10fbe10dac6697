#pragma once

// The reference implementation's distance grid (unsigned nearest-cell ESDF with unscaled central
// differences), for `"distance": "reference_grid"`.

#include <vector>

#include <Eigen/Core>

#include "common/map_view.h"

namespace warmstart::optimizer {

// The reference implementation's distance map (its map_server/esdf.py), for
// `"distance": "reference_grid"`:
// - the occupancy grid of `source` at the planning altitude, cells of `resolution_m` aligned
//   with source.bounds().min; a cell is occupied when source.At(its centre) is kOccupied
//   (unknown space is free);
// - the unsigned Euclidean distance transform: each cell holds the distance between its centre
//   and the nearest occupied cell's centre (0 in an occupied cell);
// - the gradient by central differences of those values between neighbouring cells (one-sided
//   at the grid's edges), not divided by the cell size: it is resolution_m times the true slope;
// - a point reads its cell's value and gradient, the cell found by truncating
//   (p - origin) / resolution_m toward zero (Python's int()); outside the grid: 10000 m and a
//   zero gradient.
// Unlike the reference, the grid covers only `window` (grown to whole cells and clipped to the
// map), not the whole map: inside the window distances below window_margin_m are exact where the
// window extends that far beyond the point; beyond the window a point reads as outside the map.
class ReferenceDistanceGrid : public MapView {
 public:
  ReferenceDistanceGrid(const MapView& source, double resolution_m, double altitude_m,
                        const AlignedBox& window);

  double Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override;
  Occupancy At(const Eigen::Vector3d& p) const override;
  AlignedBox bounds() const override { return map_bounds_; }
  double resolution() const override { return resolution_m_; }

  static constexpr double kOutsideDistanceM = 10000.0;

 private:
  // The window's cell of p, or false when p is outside the map or the window.
  bool CellOf(const Eigen::Vector3d& p, int* row, int* col) const;
  int Index(int row, int col) const { return row * cols_ + col; }

  AlignedBox map_bounds_;
  double resolution_m_;
  int first_row_ = 0, first_col_ = 0;  // the window's first cell, in map cells
  int rows_ = 0, cols_ = 0;            // the window's size in cells
  int map_rows_ = 0, map_cols_ = 0;
  std::vector<unsigned char> occupied_;
  std::vector<double> distance_m_;
  std::vector<double> gradient_x_, gradient_y_;  // per cell, unscaled central differences
};

// Squared Euclidean distance transform of a rows x cols grid in cell units: for every cell, the
// squared distance to the nearest cell with `occupied` set (Felzenszwalb & Huttenlocher's
// lower-envelope method, one pass per axis); +inf everywhere when none is.
std::vector<double> SquaredDistanceTransform(const std::vector<unsigned char>& occupied, int rows,
                                             int cols);

}  // namespace warmstart::optimizer
