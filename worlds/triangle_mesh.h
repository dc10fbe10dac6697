#pragma once

// Triangle meshes as obstacles: loading (Assimp: STL, OBJ, DAE, ...), topology checks, and the
// geometric queries the rest of the stack needs (inside test, voxelisation, distances). Every
// query works on the mesh in the world frame: a MeshSolid is built from world-frame vertices,
// so callers transform the vertices once and never per query. Assimp types stay inside
// mesh_loading.cc.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/state.h"
#include "mapping/esdf.h"
#include "worlds/world.h"

namespace warmstart::worlds {

// A triangle soup: vertices in metres, triangles as indices into `vertices`.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

// Reads every mesh of the file's scene with node transforms applied, then multiplies each vertex
// by `scale` (per axis). InputError naming the file when it cannot be read, holds no triangle,
// or a scale component is not > 0. COLLADA's <unit> applies, its <up_axis> does not (vertices
// keep the file's axes, as in STL and OBJ).
TriangleMesh LoadTriangleMesh(const std::string& path, const Eigen::Vector3d& scale);

// Applies a rigid transform to every vertex.
TriangleMesh Transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& T);

struct MeshTopology {
  size_t triangles = 0;
  size_t degenerate_triangles = 0;  // zero area or repeated vertex index
  size_t boundary_edges = 0;        // edges used by one triangle (after welding equal vertices)
  size_t nonmanifold_edges = 0;     // edges used by three or more triangles
  bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
};
MeshTopology AnalyzeTopology(const TriangleMesh& mesh);

// The solid a mesh encloses, with its acceleration structures, in the world frame.
// Inside/outside: parity of surface crossings along rays in +x, +y and +z from the point, and the
// majority of the three votes. For a closed (watertight, manifold) mesh the three agree except on
// measure-zero sets; for an open mesh the vote is what decides, and `topology()` says so.
class MeshSolid {
 public:
  explicit MeshSolid(TriangleMesh world_mesh);
  ~MeshSolid();
  MeshSolid(MeshSolid&&) noexcept;
  MeshSolid& operator=(MeshSolid&&) noexcept;

  const TriangleMesh& mesh() const;
  const MeshTopology& topology() const;
  const AlignedBox& bounds() const;  // axis-aligned bounds of the vertices

  // Inside test by the parity vote above. False outside bounds().
  bool Contains(const Eigen::Vector3d& p) const;
  // Exact Euclidean distance from p to the nearest triangle, negative when Contains(p).
  double SignedDistance(const Eigen::Vector3d& p) const;
  // The cross-section at altitude z: signed 2D distance from (x, y) to the set of points
  // (x', y', z) inside the solid, +inf when the solid does not reach z. Exact up to the inside
  // test (distance to the segments cut from the triangles by the plane).
  double SignedDistanceAtAltitude(const Eigen::Vector2d& xy, double z) const;

  // Occupancy of every cell centre of `grid` (1 inside, 0 outside), in grid.Index order, by
  // scanning whole rows of cells per ray direction (the same parity vote as Contains). For a 2D
  // grid the cell centres lie at altitude `altitude_m`.
  std::vector<uint8_t> Voxelise(const mapping::GridGeometry& grid, double altitude_m = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads `file` (relative paths against `base_directory`; absolute ones as they are), scales and
// poses it as MeshObstacle describes, and builds its solid. InputError naming the file as
// written when it cannot be read (see LoadTriangleMesh).
MeshObstacle MakeMeshObstacle(const std::string& file, const std::string& base_directory,
                              const Eigen::Vector3d& scale, const Eigen::Vector3d& position,
                              const Eigen::Vector3d& roll_pitch_yaw_rad);

// A warning for a mesh that is not closed (boundary or non-manifold edges, degenerate
// triangles), saying how inside/outside is decided for it; empty for a closed mesh.
std::string MeshTopologyWarning(const MeshObstacle& mesh);

}  // namespace warmstart::worlds
