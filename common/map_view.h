#pragma once

// MapView, the map interface the optimizer and the initializers query (distance, gradient,
// occupancy), with the Occupancy states.

#include <Eigen/Core>

#include "common/state.h"

namespace warmstart {

enum class Occupancy { kFree, kOccupied, kUnknown };

// What the optimizer and the initializers may ask of a map. Implementations: the known-map
// ESDF of a world (worlds/known_map.h) and the online map built from depth images (mapping/).
// All queries are const and safe to call from several threads at once.
class MapView {
 public:
  virtual ~MapView() = default;
  // Signed distance in metres to the nearest obstacle surface (negative inside). When
  // `gradient` is not null it receives d(distance)/d(p), the gradient of the same interpolant
  // that gives the distance. Outside bounds() the distance is that of the nearest point inside.
  virtual double Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const = 0;
  // Distance at `count` points into distances[0..count), and, when `gradients` is not null,
  // each gradient: exactly what `count` calls of Distance give. Maps override it to answer a
  // batch (the optimizer's samples of one piece) without a virtual call a point.
  virtual void Distances(const Eigen::Vector3d* points, int count, double* distances,
                         Eigen::Vector3d* gradients) const {
    for (int k = 0; k < count; ++k) {
      distances[k] = Distance(points[k], gradients != nullptr ? &gradients[k] : nullptr);
    }
  }
  virtual Occupancy At(const Eigen::Vector3d& p) const = 0;
  virtual AlignedBox bounds() const = 0;
  virtual double resolution() const = 0;  // m per cell
};

}  // namespace warmstart
