#include "worlds/known_map.h"

#include <cmath>

#include "worlds/collision_world.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::worlds {

std::unique_ptr<mapping::EsdfMap> MakeKnownMap(const World& world, const KnownMapConfig& config) {
  mapping::GridGeometry geometry;
  geometry.origin_m = world.bounds.min;
  geometry.resolution_m = config.resolution_m;
  const Eigen::Vector3d extent = world.bounds.max - world.bounds.min;
  for (int a = 0; a < 3; ++a) {
    geometry.size_cells(a) = std::max(1, static_cast<int>(std::ceil(extent(a) / config.resolution_m - 1e-9)));
  }
  if (config.dimension == 2) geometry.size_cells.z() = 1;
  geometry.Validate();

  // Meshes are voxelised row by row; every other obstacle is tested at each cell centre.
  World primitives = world;
  primitives.obstacles.clear();
  std::vector<const MeshSolid*> meshes;
  for (const auto& o : world.obstacles) {
    if (const auto* m = std::get_if<MeshObstacle>(&o)) {
      meshes.push_back(m->solid.get());
    } else {
      primitives.obstacles.push_back(o);
    }
  }
  const CollisionWorld collision(primitives);
  std::vector<uint8_t> occupied(geometry.num_cells(), 0);
  for (const MeshSolid* mesh : meshes) {
    const std::vector<uint8_t> inside = mesh->Voxelise(geometry, config.altitude_m);
    for (size_t i = 0; i < inside.size(); ++i) occupied[i] |= inside[i];
  }
  for (int k = 0; k < geometry.size_cells.z(); ++k) {
    for (int j = 0; j < geometry.size_cells.y(); ++j) {
      for (int i = 0; i < geometry.size_cells.x(); ++i) {
        Eigen::Vector3d centre = geometry.CellCenter(i, j, k);
        if (config.dimension == 2) centre.z() = config.altitude_m;
        if (collision.Occupied(centre)) occupied[geometry.Index(i, j, k)] = 1;
      }
    }
  }
  mapping::EsdfOptions options;
  options.half_cell_shift = true;
  return std::make_unique<mapping::EsdfMap>(geometry, std::move(occupied), options);
}

}  // namespace warmstart::worlds
