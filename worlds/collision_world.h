#pragma once

// Ground-truth collision checking against a World's true geometry. Collision queries go through
// FCL (boxes and cylinders in any orientation, cones for tree crowns, spheres, meshes as OBBRSS
// bounding-volume hierarchies plus their inside test); clearance uses the exact
// analytic distances of world.h behind a bounding-box prefilter, and FclDistance offers FCL's
// own distance for cross-checking. All queries are const and thread-safe.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "worlds/world.h"

namespace warmstart::worlds {

class CollisionWorld {
 public:
  explicit CollisionWorld(const World& world);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  // True when a sphere of radius_m centred at p touches or overlaps any obstacle (FCL).
  bool SphereCollides(const Eigen::Vector3d& p, double radius_m) const;
  // True when p lies inside or on an obstacle (exact geometry, cached bounding boxes): the fast
  // path for rasterising a known map at cell centres.
  bool Occupied(const Eigen::Vector3d& p) const;
  // Signed distance from p to the nearest obstacle surface (negative inside; +inf when the
  // world has no obstacles). Exact analytic distance, see SignedDistance in world.h.
  double Clearance(const Eigen::Vector3d& p) const;
  // The same distance computed by FCL (distance between a point-sized sphere and each part,
  // GJK/EPA signed distance inside). Slower; for validation.
  double FclDistance(const Eigen::Vector3d& p) const;
  // Index of the first sample of a sampled trajectory at which a sphere of radius_m collides,
  // or nullopt when none does.
  std::optional<size_t> SweptCheck(const std::vector<Eigen::Vector3d>& points,
                                   double radius_m) const;

  size_t part_count() const;  // FCL objects (a tree is two: trunk and crown)
  const World& world() const { return world_; }

 private:
  struct Impl;
  World world_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace warmstart::worlds
