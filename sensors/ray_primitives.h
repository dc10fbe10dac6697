#pragma once

// Analytic ray intersection with the convex solids of a World (boxes, cylinders, tree trunks and
// crowns as cylinders and cones, spheres), upright or tilted: pure geometry in double, shared by
// the depth camera's Embree user geometry and its Embree-free row tracer.

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <vector>

#include "common/state.h"
#include "worlds/world.h"

namespace warmstart::sensors {

// One convex solid, in a form cheap to intersect. A tilted box or cylinder is described in its
// own frame (centre at the origin, axes aligned) and rays are rotated into that frame first;
// rotation preserves the ray parameter, so the hit distance needs no conversion.
struct Primitive {
  enum Kind { kBox, kCylinder, kCone, kSphere } kind = kBox;
  bool tilted = false;
  Eigen::Vector3d frame_origin = Eigen::Vector3d::Zero();        // tilted: centre in the world
  Eigen::Matrix3d world_to_local = Eigen::Matrix3d::Identity();  // tilted: R^T
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // box/sphere centre; cylinder/cone axis xy
  double cos_yaw = 1, sin_yaw = 0;                   // box
  Eigen::Vector3d half = Eigen::Vector3d::Zero();    // box half extents
  double radius = 0;                                 // cylinder/cone base/sphere
  double z_lo = 0, z_hi = 0;                         // cylinder span; cone base (lo), apex (hi)
  AlignedBox bounds;
};

// The primitives of every obstacle but meshes, in obstacle order (a tree gives two: its trunk,
// then its crown).
std::vector<Primitive> Primitives(const worlds::World& world);

// An interval of the ray parameter.
struct Span {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool empty() const { return !(lo <= hi); }
  void Clip(double a, double b) {
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
};

// Interval of t where the ray o + t d (world frame) is inside the primitive (all primitives are
// convex); empty when the ray misses it.
Span Inside(const Primitive& p, const Eigen::Vector3d& world_o, const Eigen::Vector3d& world_d);

// First surface crossing of o + t d in [tnear, tfar), or +inf.
double FirstHit(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double tnear, double tfar);

}  // namespace warmstart::sensors
