#include "worlds/sdf_geometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace warmstart::worlds {

Eigen::Isometry3d ToEigen(const ignition::math::Pose3d& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(pose.Pos().X(), pose.Pos().Y(), pose.Pos().Z());
  const auto& q = pose.Rot();
  T.linear() = Eigen::Quaterniond(q.W(), q.X(), q.Y(), q.Z()).normalized().toRotationMatrix();
  return T;
}

std::string GeometryName(sdf::GeometryType type) {
  switch (type) {
    case sdf::GeometryType::EMPTY:
      return "empty";
    case sdf::GeometryType::BOX:
      return "box";
    case sdf::GeometryType::CYLINDER:
      return "cylinder";
    case sdf::GeometryType::PLANE:
      return "plane";
    case sdf::GeometryType::SPHERE:
      return "sphere";
    case sdf::GeometryType::MESH:
      return "mesh";
    case sdf::GeometryType::HEIGHTMAP:
      return "heightmap";
    case sdf::GeometryType::CAPSULE:
      return "capsule";
    case sdf::GeometryType::ELLIPSOID:
      return "ellipsoid";
  }
  return "unknown";
}

std::string FormatVector(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << v.x() << " " << v.y() << " " << v.z();
  return out.str();
}

Eigen::Isometry3d ScaleTranslation(Eigen::Isometry3d T, const Eigen::Vector3d& scale) {
  T.translation() = scale.cwiseProduct(T.translation());
  return T;
}

BoxObstacle BoxFromSdf(const sdf::Box& box, const Eigen::Isometry3d& T,
                       const Eigen::Vector3d& scale) {
  const Eigen::Matrix3d R = T.rotation();
  const Eigen::Vector3d center = T.translation();
  const auto s = box.Size();
  const Eigen::Vector3d size = scale.cwiseProduct(Eigen::Vector3d(s.X(), s.Y(), s.Z()));
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(R(2, k)) - 1.0) > kAxisTolerance) continue;
    // Local axis k is vertical; axes i and j are horizontal.
    int i = (k + 1) % 3, j = (k + 2) % 3;
    BoxObstacle b;
    b.center = center;
    b.size = Eigen::Vector3d(size(i), size(j), size(k));
    b.yaw_rad = std::atan2(R(1, i), R(0, i));
    return b;
  }
  BoxObstacle b;  // tilted: no local axis is vertical
  b.center = center;
  b.size = size;
  const Eigen::Vector3d rpy = RollPitchYawFromRotation(R);
  b.roll_rad = rpy.x();
  b.pitch_rad = rpy.y();
  b.yaw_rad = rpy.z();
  return b;
}

CylinderObstacle CylinderFromSdf(const sdf::Cylinder& cylinder, const Eigen::Isometry3d& T,
                                 const Eigen::Vector3d& scale) {
  const Eigen::Matrix3d R = T.rotation();
  CylinderObstacle c;
  c.center = T.translation();
  c.radius = cylinder.Radius() * std::max(scale.x(), scale.y());
  c.height = cylinder.Length() * scale.z();
  if (std::abs(std::abs(R(2, 2)) - 1.0) > kAxisTolerance) {  // tilted out of the vertical
    const Eigen::Vector3d rpy = RollPitchYawFromRotation(R);
    c.roll_rad = rpy.x();
    c.pitch_rad = rpy.y();
    c.yaw_rad = rpy.z();
  }
  return c;
}

SphereObstacle SphereFromSdf(const sdf::Sphere& sphere, const Eigen::Isometry3d& T,
                             const Eigen::Vector3d& scale) {
  SphereObstacle s;
  s.center = T.translation();
  s.radius = sphere.Radius() * scale.maxCoeff();
  return s;
}

bool IsGroundPlane(const sdf::Plane& plane, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.rotation();
  const auto n = plane.Normal();
  Eigen::Vector3d normal = R * Eigen::Vector3d(n.X(), n.Y(), n.Z()).normalized();
  return std::abs(normal.z() - 1.0) < kAxisTolerance;
}

}  // namespace warmstart::worlds
