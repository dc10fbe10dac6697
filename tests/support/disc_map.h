#pragma once

#include <limits>
#include <vector>

#include "common/map_view.h"

namespace warmstart::testing {

// Vertical cylinders of infinite height (discs in the xy plane) with an exact, smooth-away-from-
// the-medial-axis signed distance: a MapView for optimizer tests that needs no rasterisation.
class DiscMap : public MapView {
 public:
  struct Disc {
    double x, y, radius;
  };
  explicit DiscMap(std::vector<Disc> discs) : discs_(std::move(discs)) {}

  double Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best_gradient = Eigen::Vector3d::Zero();
    for (const auto& d : discs_) {
      const Eigen::Vector2d offset(p.x() - d.x, p.y() - d.y);
      const double r = offset.norm();
      const double distance = r - d.radius;
      if (distance < best) {
        best = distance;
        best_gradient << offset / std::max(r, 1e-12), 0;
      }
    }
    if (discs_.empty()) best = 100.0;
    if (gradient) *gradient = best_gradient;
    return best;
  }
  Occupancy At(const Eigen::Vector3d& p) const override {
    return Distance(p, nullptr) < 0 ? Occupancy::kOccupied : Occupancy::kFree;
  }
  AlignedBox bounds() const override {
    return {Eigen::Vector3d(-100, -100, -100), Eigen::Vector3d(100, 100, 100)};
  }
  double resolution() const override { return 0; }

 private:
  std::vector<Disc> discs_;
};

}  // namespace warmstart::testing
