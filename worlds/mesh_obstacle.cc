// MeshObstacle construction (declared in worlds/triangle_mesh.h): reading, scaling and posing a
// mesh file, and the warning for meshes whose inside cannot be taken for granted.
#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "worlds/triangle_mesh.h"

namespace warmstart::worlds {

MeshObstacle MakeMeshObstacle(const std::string& file, const std::string& base_directory,
                              const Eigen::Vector3d& scale, const Eigen::Vector3d& position,
                              const Eigen::Vector3d& roll_pitch_yaw_rad) {
  MeshObstacle m;
  m.file = file;
  std::filesystem::path path(file);
  if (path.is_relative() && !base_directory.empty()) path = std::filesystem::path(base_directory) / path;
  m.resolved_path = path.lexically_normal().string();
  m.scale = scale;
  m.position = position;
  m.roll_rad = roll_pitch_yaw_rad.x();
  m.pitch_rad = roll_pitch_yaw_rad.y();
  m.yaw_rad = roll_pitch_yaw_rad.z();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotationFromRollPitchYaw(m.roll_rad, m.pitch_rad, m.yaw_rad);
  T.translation() = position;
  m.solid = std::make_shared<const MeshSolid>(Transformed(LoadTriangleMesh(m.resolved_path, scale), T));
  return m;
}

std::string MeshTopologyWarning(const MeshObstacle& mesh) {
  const MeshTopology& t = mesh.solid->topology();
  if (t.closed() && t.degenerate_triangles == 0) return "";
  return "mesh " + mesh.resolved_path + " is not closed (" + std::to_string(t.triangles) +
         " triangles: " + std::to_string(t.boundary_edges) + " boundary edges, " +
         std::to_string(t.nonmanifold_edges) + " non-manifold edges, " +
         std::to_string(t.degenerate_triangles) +
         " degenerate triangles): inside/outside is decided by the majority of three votes, the "
         "parity of surface crossings along +x, +y and +z rays from the point";
}

}  // namespace warmstart::worlds
