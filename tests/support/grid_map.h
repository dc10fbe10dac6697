#pragma once

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "common/map_view.h"

namespace warmstart::testing {

// A hand-made 2D occupancy grid of 0.1 m cells with origin (0, 0): Distance() is -1 inside an
// occupied cell and +1 elsewhere, so a planner that blocks below a small clearance blocks
// exactly the occupied cells. Also an independent shortest-path reference (Bellman-Ford
// relaxation over the 8-connected grid) for checking planners.
class GridMap : public MapView {
 public:
  GridMap(int nx, int ny, const std::vector<std::pair<int, int>>& occupied)
      : nx_(nx), ny_(ny), occupied_(nx * ny, 0) {
    for (auto [x, y] : occupied) occupied_[x + nx_ * y] = 1;
  }
  Eigen::Vector2d Centre(int x, int y) const { return {(x + 0.5) * 0.1, (y + 0.5) * 0.1}; }
  double Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override {
    if (gradient) gradient->setZero();
    return At(p) == Occupancy::kOccupied ? -1.0 : 1.0;
  }
  Occupancy At(const Eigen::Vector3d& p) const override {
    const int x = static_cast<int>(std::floor(p.x() / 0.1));
    const int y = static_cast<int>(std::floor(p.y() / 0.1));
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return Occupancy::kUnknown;
    return occupied_[x + nx_ * y] ? Occupancy::kOccupied : Occupancy::kFree;
  }
  AlignedBox bounds() const override {
    return {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(nx_ * 0.1, ny_ * 0.1, 4)};
  }
  double resolution() const override { return 0.1; }

  double ShortestPathLength(int x0, int y0, int x1, int y1) const {
    std::vector<double> d(nx_ * ny_, std::numeric_limits<double>::infinity());
    d[x0 + nx_ * y0] = 0;
    for (bool changed = true; changed;) {
      changed = false;
      for (int y = 0; y < ny_; ++y)
        for (int x = 0; x < nx_; ++x) {
          if (occupied_[x + nx_ * y]) continue;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int u = x + dx, v = y + dy;
              if ((!dx && !dy) || u < 0 || v < 0 || u >= nx_ || v >= ny_) continue;
              if (occupied_[u + nx_ * v]) continue;
              const double through = d[u + nx_ * v] + 0.1 * std::sqrt(dx * dx + dy * dy);
              if (through < d[x + nx_ * y] - 1e-12) {
                d[x + nx_ * y] = through;
                changed = true;
              }
            }
        }
    }
    return d[x1 + nx_ * y1];
  }

 private:
  int nx_, ny_;
  std::vector<uint8_t> occupied_;
};

}  // namespace warmstart::testing
