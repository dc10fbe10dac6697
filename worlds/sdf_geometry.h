#pragma once

// SDFormat geometry to warmstart obstacles, for the SDFormat importer (worlds/sdf_import.h): poses,
// and the box, cylinder, sphere and plane conversions of one collision given its pose in the
// world and its model's scale. Included only by the worlds/sdf_*.cc files (libsdformat types).

#include <Eigen/Geometry>
#include <ignition/math/Pose3.hh>
#include <sdf/Box.hh>
#include <sdf/Cylinder.hh>
#include <sdf/Geometry.hh>
#include <sdf/Plane.hh>
#include <sdf/Sphere.hh>
#include <string>

#include "worlds/world.h"

namespace warmstart::worlds {

inline constexpr double kAxisTolerance = 1e-6;
inline constexpr double kScaleTolerance = 1e-9;

Eigen::Isometry3d ToEigen(const ignition::math::Pose3d& pose);
std::string GeometryName(sdf::GeometryType type);
// "x y z", as a stream writes doubles.
std::string FormatVector(const Eigen::Vector3d& v);
// T with its translation multiplied by `scale` per axis.
Eigen::Isometry3d ScaleTranslation(Eigen::Isometry3d T, const Eigen::Vector3d& scale);

// A box collision at T, edges times `scale`: upright when one of its axes is vertical (yaw from
// the horizontal axes), else tilted (roll/pitch/yaw from T's rotation).
BoxObstacle BoxFromSdf(const sdf::Box& box, const Eigen::Isometry3d& T,
                       const Eigen::Vector3d& scale);
// A cylinder collision at T: radius times max(sx, sy), length times sz; tilted when its axis is
// not vertical.
CylinderObstacle CylinderFromSdf(const sdf::Cylinder& cylinder, const Eigen::Isometry3d& T,
                                 const Eigen::Vector3d& scale);
// A sphere collision at T: radius times the largest scale factor.
SphereObstacle SphereFromSdf(const sdf::Sphere& sphere, const Eigen::Isometry3d& T,
                             const Eigen::Vector3d& scale);
// Whether a plane collision at T is the ground (its normal vertical, pointing up).
bool IsGroundPlane(const sdf::Plane& plane, const Eigen::Isometry3d& T);

}  // namespace warmstart::worlds
