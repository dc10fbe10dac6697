#include "worlds/collision_world.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cone.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "worlds/triangle_mesh.h"

namespace warmstart::worlds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Part {
  std::shared_ptr<fcl::CollisionObjectd> object;
  AlignedBox box;                     // axis-aligned bounds of the part
  const MeshSolid* mesh = nullptr;    // set for a mesh: FCL sees its surface, not its inside
};

// The mesh's world-frame triangles as an FCL bounding-volume hierarchy.
std::shared_ptr<fcl::CollisionGeometryd> MeshGeometry(const MeshSolid& solid) {
  const TriangleMesh& mesh = solid.mesh();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t.x(), t.y(), t.z());
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
  model->addSubModel(mesh.vertices, triangles);
  model->endModel();
  return model;
}

Part MakePart(std::shared_ptr<fcl::CollisionGeometryd> geometry, const Eigen::Vector3d& center,
              const Eigen::Matrix3d& rotation) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.translation() = center;
  T.linear() = rotation;
  Part part;
  part.object = std::make_shared<fcl::CollisionObjectd>(std::move(geometry), T);
  part.object->computeAABB();
  const auto& aabb = part.object->getAABB();
  part.box.min = aabb.min_;
  part.box.max = aabb.max_;
  return part;
}

double BoxLowerBound(const AlignedBox& box, const Eigen::Vector3d& p) {
  return (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0).norm();
}

}  // namespace

struct CollisionWorld::Impl {
  std::vector<Part> parts;
  std::vector<AlignedBox> obstacle_boxes;  // one per world obstacle
};

CollisionWorld::CollisionWorld(const World& world) : world_(world), impl_(new Impl) {
  for (const auto& obstacle : world_.obstacles) {
    impl_->obstacle_boxes.push_back(BoundingBox(obstacle));
    if (const auto* b = std::get_if<BoxObstacle>(&obstacle)) {
      impl_->parts.push_back(
          MakePart(std::make_shared<fcl::Boxd>(b->size), b->center, b->rotation()));
    } else if (const auto* c = std::get_if<CylinderObstacle>(&obstacle)) {
      impl_->parts.push_back(MakePart(std::make_shared<fcl::Cylinderd>(c->radius, c->height),
                                      c->center, c->rotation()));
    } else if (const auto* t = std::get_if<TreeObstacle>(&obstacle)) {
      impl_->parts.push_back(MakePart(std::make_shared<fcl::Cylinderd>(t->trunk_radius, t->height),
                                      t->base + Eigen::Vector3d(0, 0, 0.5 * t->height),
                                      Eigen::Matrix3d::Identity()));
      // FCL's cone is centred on its axis midpoint, base at -lz/2, apex at +lz/2.
      double crown_height = (1.0 - kTreeCrownBaseFraction) * t->height;
      double z_mid = t->base.z() + kTreeCrownBaseFraction * t->height + 0.5 * crown_height;
      impl_->parts.push_back(MakePart(std::make_shared<fcl::Coned>(t->crown_radius, crown_height),
                                      Eigen::Vector3d(t->base.x(), t->base.y(), z_mid),
                                      Eigen::Matrix3d::Identity()));
    } else if (const auto* s = std::get_if<SphereObstacle>(&obstacle)) {
      impl_->parts.push_back(MakePart(std::make_shared<fcl::Sphered>(s->radius), s->center,
                                      Eigen::Matrix3d::Identity()));
    } else if (const auto* m = std::get_if<MeshObstacle>(&obstacle)) {
      Part part = MakePart(MeshGeometry(*m->solid), Eigen::Vector3d::Zero(),
                           Eigen::Matrix3d::Identity());
      part.mesh = m->solid.get();
      impl_->parts.push_back(std::move(part));
    }
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

size_t CollisionWorld::part_count() const { return impl_->parts.size(); }

bool CollisionWorld::SphereCollides(const Eigen::Vector3d& p, double radius_m) const {
  std::shared_ptr<fcl::CollisionGeometryd> sphere;
  std::unique_ptr<fcl::CollisionObjectd> query;
  fcl::CollisionRequestd request;
  for (const auto& part : impl_->parts) {
    if (BoxLowerBound(part.box, p) > radius_m) continue;  // cheap prefilter
    if (!query) {
      sphere = std::make_shared<fcl::Sphered>(radius_m);
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.translation() = p;
      query = std::make_unique<fcl::CollisionObjectd>(sphere, T);
    }
    if (part.mesh && part.mesh->Contains(p)) return true;  // wholly inside the solid
    fcl::CollisionResultd result;
    if (fcl::collide(part.object.get(), query.get(), request, result) > 0) return true;
  }
  return false;
}

bool CollisionWorld::Occupied(const Eigen::Vector3d& p) const {
  for (size_t i = 0; i < world_.obstacles.size(); ++i) {
    if (impl_->obstacle_boxes[i].Contains(p) && ContainsPoint(world_.obstacles[i], p)) return true;
  }
  return false;
}

double CollisionWorld::Clearance(const Eigen::Vector3d& p) const {
  const size_t n = world_.obstacles.size();
  if (n == 0) return kInf;
  // Start from the obstacle with the nearest bounding box, then visit only those whose box is
  // nearer than the best distance so far.
  double lower[64];
  std::vector<double> lower_heap;
  double* lb = lower;
  if (n > 64) {
    lower_heap.resize(n);
    lb = lower_heap.data();
  }
  size_t first = 0;
  for (size_t i = 0; i < n; ++i) {
    lb[i] = BoxLowerBound(impl_->obstacle_boxes[i], p);
    if (lb[i] < lb[first]) first = i;
  }
  double best = SignedDistance(world_.obstacles[first], p);
  for (size_t i = 0; i < n; ++i) {
    if (i == first || lb[i] >= best) continue;
    best = std::min(best, SignedDistance(world_.obstacles[i], p));
  }
  return best;
}

double CollisionWorld::FclDistance(const Eigen::Vector3d& p) const {
  constexpr double kProbeRadiusM = 1e-6;
  auto sphere = std::make_shared<fcl::Sphered>(kProbeRadiusM);
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.translation() = p;
  fcl::CollisionObjectd query(sphere, T);
  fcl::DistanceRequestd request;
  request.enable_signed_distance = true;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = 1e-9;
  fcl::DistanceRequestd mesh_request = request;  // FCL's mesh distance is unsigned
  mesh_request.enable_signed_distance = false;
  double best = kInf;
  for (const auto& part : impl_->parts) {
    fcl::DistanceResultd result;
    fcl::distance(part.object.get(), &query, part.mesh ? mesh_request : request, result);
    double distance = result.min_distance + kProbeRadiusM;
    if (part.mesh && part.mesh->Contains(p)) distance = -distance;
    best = std::min(best, distance);
  }
  return best;
}

std::optional<size_t> CollisionWorld::SweptCheck(const std::vector<Eigen::Vector3d>& points,
                                                 double radius_m) const {
  for (size_t i = 0; i < points.size(); ++i) {
    if (SphereCollides(points[i], radius_m)) return i;
  }
  return std::nullopt;
}

}  // namespace warmstart::worlds
