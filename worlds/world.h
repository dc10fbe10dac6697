#pragma once

// The true geometry of a scene: obstacles, start, goal and bounds. Every consumer of the true
// geometry (the depth camera, the collision checker, the known-map rasteriser) uses the exact
// shape definitions and distance functions declared here.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "common/state.h"

namespace warmstart::worlds {

// Orientation of boxes and cylinders: roll, pitch, yaw as in SDFormat and Gazebo, i.e. the body
// rotation R = Rz(yaw) Ry(pitch) Rx(roll) (fixed-axis x, then y, then z). "Upright" means
// roll == pitch == 0: the body's z axis is world z. Upright obstacles take the exact fast paths
// the scene generators have always used; tilted ones the general 6-DoF paths.
Eigen::Matrix3d RotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad);
// The inverse, with pitch in [-pi/2, pi/2] (at pitch = +-pi/2, roll is taken as 0).
Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& R);

// A box with any orientation about its centre (commonly yaw only).
struct BoxObstacle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // geometric centre, m
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    // full edge lengths along its own x, y, z, m
  double yaw_rad = 0;                                // rotation about world z
  double roll_rad = 0;                               // see RotationFromRollPitchYaw
  double pitch_rad = 0;
  bool upright() const { return roll_rad == 0 && pitch_rad == 0; }
  Eigen::Matrix3d rotation() const {
    return RotationFromRollPitchYaw(roll_rad, pitch_rad, yaw_rad);
  }
};

// A cylinder about its own z axis: vertical (world z) when upright, else any orientation.
struct CylinderObstacle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // geometric centre, m
  double radius = 0.5;                               // m
  double height = 1.0;                               // full length along its own z, m
  double roll_rad = 0;                               // see RotationFromRollPitchYaw
  double pitch_rad = 0;
  double yaw_rad = 0;  // changes nothing for an upright cylinder
  bool upright() const { return roll_rad == 0 && pitch_rad == 0; }
  Eigen::Matrix3d rotation() const {
    return RotationFromRollPitchYaw(roll_rad, pitch_rad, yaw_rad);
  }
};

// A pine-like tree: the union of
//   - a trunk: vertical cylinder of radius trunk_radius from base.z to base.z + height, and
//   - a crown: solid vertical cone whose base circle (radius crown_radius) lies at
//     z = base.z + kTreeCrownBaseFraction * height and whose apex is at base.z + height.
// Both are centred on the vertical line through `base`.
struct TreeObstacle {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // centre of the trunk's bottom, m
  double trunk_radius = 0.2;                       // m
  double height = 5.0;                             // m
  double crown_radius = 1.2;                       // m
};
inline constexpr double kTreeCrownBaseFraction = 0.35;

// A sphere (used for SDF import of sphere geometry).
struct SphereObstacle {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.5;  // m
};

class MeshSolid;  // worlds/triangle_mesh.h

// A triangle mesh read from a file (STL, OBJ, DAE, ... through Assimp): each vertex is scaled
// per axis in the mesh's own frame, then rotated by (roll, pitch, yaw) and moved to `position`.
// The solid holds the posed, world-frame triangles and their acceleration structures; copies of
// the obstacle share it. Build one with MakeMeshObstacle (worlds/triangle_mesh.h).
struct MeshObstacle {
  std::string file;                                    // as written (world JSON / SDF URI)
  std::string resolved_path;                           // the file that was read
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();     // per axis, > 0
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // the mesh frame's origin, world, m
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;     // see RotationFromRollPitchYaw
  std::shared_ptr<const MeshSolid> solid;
};

using Obstacle =
    std::variant<BoxObstacle, CylinderObstacle, TreeObstacle, SphereObstacle, MeshObstacle>;

struct World {
  std::string name;
  Eigen::Vector3d start = Eigen::Vector3d(0, 0, 2);  // m
  Eigen::Vector3d goal = Eigen::Vector3d(30, 0, 2);  // m
  AlignedBox bounds;                                 // the flyable / mapped volume
  std::vector<Obstacle> obstacles;
};

// "box", "cylinder", "tree", "sphere" or "mesh".
std::string TypeName(const Obstacle& obstacle);

// Exact signed Euclidean distance from `p` to the obstacle's surface, negative inside. For a
// tree (a union of two solids) the value is exact outside and on the surface; inside it is
// minus the penetration depth into the deeper of the two parts (a lower bound on the true depth).
double SignedDistance(const Obstacle& obstacle, const Eigen::Vector3d& p);
bool ContainsPoint(const Obstacle& obstacle, const Eigen::Vector3d& p);

// Horizontal cross-section at altitude z: signed 2D distance from (x, y) to the obstacle's
// intersection with the plane at height z (negative inside), or +inf when the obstacle does not
// reach that altitude. Exact except inside trees (see SignedDistance), for meshes up to their
// inside test (see MeshSolid), and for tilted cylinders,
// whose section (an ellipse cut by the caps) is the inscribed polygon through 256 boundary
// points and every cap-chord end: too far by at most 1e-4 x radius / |cos tilt| outside.
double SignedDistanceAtAltitude(const Obstacle& obstacle, const Eigen::Vector2d& xy, double z);

// Axis-aligned bounding box of the obstacle.
AlignedBox BoundingBox(const Obstacle& obstacle);

// The footprint: the vertical projection of the obstacle onto the ground plane. Either a disc
// (upright cylinders, trees, spheres) or a yawed rectangle (upright boxes). For tilted boxes and
// cylinders, and meshes, it is the axis-aligned rectangle around the projection (a superset).
struct Footprint {
  bool is_disc = true;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 0;                                  // disc
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  // rectangle, along its own axes
  double yaw_rad = 0;                                   // rectangle
};
Footprint FootprintOf(const Obstacle& obstacle);
// Signed 2D distance from `xy` to the footprint (negative inside).
double SignedDistance(const Footprint& footprint, const Eigen::Vector2d& xy);
// Distance between two footprints' boundaries (0 when they touch or overlap).
double Gap(const Footprint& a, const Footprint& b);

// The exact outline of the vertical projection for boxes (upright or tilted), as a convex polygon
// counter-clockwise; tilted cylinders: the hull of 64 points on each cap circle; meshes: the hull
// of their vertices (exact for a convex mesh, a superset otherwise). Empty for the
// round obstacles whose projection is a disc (use FootprintOf).
std::vector<Eigen::Vector2d> TopOutline(const Obstacle& obstacle);

// Whole-world queries (minimum over obstacles; +inf for an empty world). These loop over the
// obstacles with a bounding-box prefilter; for many queries on large worlds use CollisionWorld.
double SignedDistance(const World& world, const Eigen::Vector3d& p);
// True when p lies inside (or on) any obstacle. Cheap enough for rasterising a grid.
bool Occupied(const World& world, const Eigen::Vector3d& p);
// Minimum of SignedDistanceAtAltitude over the obstacles; +inf when none reaches altitude z.
double SignedDistanceAtAltitude(const World& world, const Eigen::Vector2d& xy, double z);

}  // namespace warmstart::worlds
