#pragma once

// The known map `solve` and tests plan on: the true world rasterised into an exact ESDF.

#include <memory>

#include "mapping/esdf.h"
#include "worlds/world.h"

namespace warmstart::worlds {

// The known-map MapView used by `solve` and by tests: the world's true obstacles rasterised
// over its bounds at the cell centres, then an exact signed ESDF with the zero level on the
// obstacle/free cell boundary (half-cell shift), bilinear (2D) or trilinear (3D) interpolation.
struct KnownMapConfig {
  double resolution_m = 0.1;  // cell size
  double altitude_m = 2.0;    // 2D: the cross-section height
  int dimension = 2;          // 2: one layer at altitude_m; 3: voxels over the world bounds
};

std::unique_ptr<mapping::EsdfMap> MakeKnownMap(const World& world, const KnownMapConfig& config);

}  // namespace warmstart::worlds
