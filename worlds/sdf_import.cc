#include "worlds/sdf_import.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sdf/Box.hh>
#include <sdf/Collision.hh>
#include <sdf/Cylinder.hh>
#include <sdf/Geometry.hh>
#include <sdf/Link.hh>
#include <sdf/Model.hh>
#include <sdf/Plane.hh>
#include <sdf/Root.hh>
#include <sdf/Sphere.hh>
#include <sdf/World.hh>
#include <sstream>

#include "common/error.h"

namespace warmstart::worlds {
namespace {

constexpr double kAxisTolerance = 1e-6;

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

class Importer {
 public:
  explicit Importer(SdfImportResult* result) : result_(result) {}

  void AddModel(const sdf::Model& model, const Eigen::Isometry3d& T_world_parent,
                const std::string& prefix) {
    const std::string name = prefix + model.Name();
    Eigen::Isometry3d T_world_model = T_world_parent * ToEigen(model.RawPose());
    for (uint64_t i = 0; i < model.LinkCount(); ++i) {
      const sdf::Link* link = model.LinkByIndex(i);
      Eigen::Isometry3d T_world_link = T_world_model * ToEigen(link->RawPose());
      for (uint64_t c = 0; c < link->CollisionCount(); ++c) {
        const sdf::Collision* collision = link->CollisionByIndex(c);
        AddCollision(*collision, T_world_link * ToEigen(collision->RawPose()),
                     name + "::" + link->Name() + "::" + collision->Name());
      }
    }
    for (uint64_t i = 0; i < model.ModelCount(); ++i) {
      AddModel(*model.ModelByIndex(i), T_world_model, name + "::");
    }
  }

 private:
  void Warn(const std::string& where, const std::string& what) {
    result_->warnings.push_back("model " + where + ": " + what + " skipped");
  }

  void AddCollision(const sdf::Collision& collision, const Eigen::Isometry3d& T,
                    const std::string& where) {
    const sdf::Geometry* geometry = collision.Geom();
    const sdf::GeometryType type = geometry->Type();
    const Eigen::Matrix3d R = T.rotation();
    const Eigen::Vector3d center = T.translation();
    if (type == sdf::GeometryType::BOX && geometry->BoxShape()) {
      const auto s = geometry->BoxShape()->Size();
      const Eigen::Vector3d size(s.X(), s.Y(), s.Z());
      for (int k = 0; k < 3; ++k) {
        if (std::abs(std::abs(R(2, k)) - 1.0) > kAxisTolerance) continue;
        // Local axis k is vertical; axes i and j are horizontal.
        int i = (k + 1) % 3, j = (k + 2) % 3;
        BoxObstacle b;
        b.center = center;
        b.size = Eigen::Vector3d(size(i), size(j), size(k));
        b.yaw_rad = std::atan2(R(1, i), R(0, i));
        result_->world.obstacles.push_back(b);
        return;
      }
      Warn(where, "box tilted out of the vertical");
      return;
    }
    if (type == sdf::GeometryType::CYLINDER && geometry->CylinderShape()) {
      if (std::abs(std::abs(R(2, 2)) - 1.0) > kAxisTolerance) {
        Warn(where, "non-vertical cylinder");
        return;
      }
      CylinderObstacle c;
      c.center = center;
      c.radius = geometry->CylinderShape()->Radius();
      c.height = geometry->CylinderShape()->Length();
      result_->world.obstacles.push_back(c);
      return;
    }
    if (type == sdf::GeometryType::SPHERE && geometry->SphereShape()) {
      SphereObstacle s;
      s.center = center;
      s.radius = geometry->SphereShape()->Radius();
      result_->world.obstacles.push_back(s);
      return;
    }
    if (type == sdf::GeometryType::PLANE && geometry->PlaneShape()) {
      const auto n = geometry->PlaneShape()->Normal();
      Eigen::Vector3d normal = R * Eigen::Vector3d(n.X(), n.Y(), n.Z()).normalized();
      if (std::abs(normal.z() - 1.0) < kAxisTolerance) return;  // the ground: skipped by design
      Warn(where, "non-horizontal plane");
      return;
    }
    Warn(where, GeometryName(type) + " geometry");
  }

  SdfImportResult* result_;
};

}  // namespace

SdfImportResult ImportSdfWorld(const std::string& path) {
  sdf::Root root;
  sdf::Errors errors = root.Load(path);
  if (root.WorldCount() == 0) {
    std::string text = path + ": no SDFormat world could be loaded";
    for (const auto& e : errors) text += "; " + e.Message();
    throw InputError(text);
  }
  SdfImportResult result;
  for (const auto& e : errors) result.warnings.push_back("sdformat: " + e.Message());
  const sdf::World* sdf_world = root.WorldByIndex(0);
  result.world.name = sdf_world->Name();
  Importer importer(&result);
  for (uint64_t i = 0; i < sdf_world->ModelCount(); ++i) {
    importer.AddModel(*sdf_world->ModelByIndex(i), Eigen::Isometry3d::Identity(), "");
  }

  World& world = result.world;
  Eigen::Vector3d lo = world.start.cwiseMin(world.goal), hi = world.start.cwiseMax(world.goal);
  for (const auto& o : world.obstacles) {
    AlignedBox b = BoundingBox(o);
    lo = lo.cwiseMin(b.min);
    hi = hi.cwiseMax(b.max);
  }
  world.bounds.min = Eigen::Vector3d(lo.x() - 2, lo.y() - 2, std::min(0.0, lo.z()));
  world.bounds.max = Eigen::Vector3d(hi.x() + 2, hi.y() + 2, std::max(hi.z(), 4.0) + 1.0);
  return result;
}

}  // namespace warmstart::worlds
