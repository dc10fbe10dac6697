#include "worlds/world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace warmstart::worlds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

// Signed distance to an axis-aligned box of half extents `half` centred at the origin.
template <int N>
double BoxSdf(const Eigen::Matrix<double, N, 1>& local, const Eigen::Matrix<double, N, 1>& half) {
  Eigen::Matrix<double, N, 1> q = local.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Rotates a world-frame offset into the frame of a body yawed by yaw_rad.
Eigen::Vector2d ToLocal(const Eigen::Vector2d& offset, double yaw_rad) {
  double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {c * offset.x() + s * offset.y(), -s * offset.x() + c * offset.y()};
}

double BoxDistance(const BoxObstacle& b, const Eigen::Vector3d& p) {
  Eigen::Vector3d d = p - b.center;
  Eigen::Vector2d xy = ToLocal(d.head<2>(), b.yaw_rad);
  return BoxSdf<3>(Eigen::Vector3d(xy.x(), xy.y(), d.z()), 0.5 * b.size);
}

// A vertical cylinder of radius r spanning z in [z_lo, z_hi] on the axis through (cx, cy).
double CylinderDistance(const Eigen::Vector2d& axis_xy, double radius, double z_lo, double z_hi,
                        const Eigen::Vector3d& p) {
  double rho = (p.head<2>() - axis_xy).norm();
  Eigen::Vector2d q(rho - radius, std::abs(p.z() - 0.5 * (z_lo + z_hi)) - 0.5 * (z_hi - z_lo));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  Eigen::Vector2d ab = b - a;
  double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Solid vertical cone: base disc of radius `radius` at z_base, apex at z_apex > z_base.
double ConeDistance(const Eigen::Vector2d& axis_xy, double radius, double z_base, double z_apex,
                    const Eigen::Vector3d& p) {
  // In the half-plane (rho >= 0, z) the solid is the triangle (0, z_base), (radius, z_base),
  // (0, z_apex); its boundary there is the base segment and the slant segment.
  Eigen::Vector2d q((p.head<2>() - axis_xy).norm(), p.z());
  double d = std::min(SegmentDistance(q, {0, z_base}, {radius, z_base}),
                      SegmentDistance(q, {radius, z_base}, {0, z_apex}));
  bool inside =
      q.y() >= z_base && q.y() <= z_apex && q.x() <= radius * (z_apex - q.y()) / (z_apex - z_base);
  return inside ? -d : d;
}

double CrownBase(const TreeObstacle& t) { return t.base.z() + kTreeCrownBaseFraction * t.height; }

}  // namespace

std::string TypeName(const Obstacle& obstacle) {
  return std::visit(Overloaded{[](const BoxObstacle&) { return std::string("box"); },
                               [](const CylinderObstacle&) { return std::string("cylinder"); },
                               [](const TreeObstacle&) { return std::string("tree"); },
                               [](const SphereObstacle&) { return std::string("sphere"); }},
                    obstacle);
}

double SignedDistance(const Obstacle& obstacle, const Eigen::Vector3d& p) {
  return std::visit(
      Overloaded{[&](const BoxObstacle& b) { return BoxDistance(b, p); },
                 [&](const CylinderObstacle& c) {
                   return CylinderDistance(c.center.head<2>(), c.radius,
                                           c.center.z() - 0.5 * c.height,
                                           c.center.z() + 0.5 * c.height, p);
                 },
                 [&](const TreeObstacle& t) {
                   double trunk = CylinderDistance(t.base.head<2>(), t.trunk_radius, t.base.z(),
                                                   t.base.z() + t.height, p);
                   double crown = ConeDistance(t.base.head<2>(), t.crown_radius, CrownBase(t),
                                               t.base.z() + t.height, p);
                   return std::min(trunk, crown);
                 },
                 [&](const SphereObstacle& s) { return (p - s.center).norm() - s.radius; }},
      obstacle);
}

bool ContainsPoint(const Obstacle& obstacle, const Eigen::Vector3d& p) {
  return SignedDistance(obstacle, p) <= 0;
}

double SignedDistanceAtAltitude(const Obstacle& obstacle, const Eigen::Vector2d& xy, double z) {
  return std::visit(
      Overloaded{
          [&](const BoxObstacle& b) {
            if (std::abs(z - b.center.z()) > 0.5 * b.size.z()) return kInf;
            return BoxSdf<2>(ToLocal(xy - b.center.head<2>(), b.yaw_rad), 0.5 * b.size.head<2>());
          },
          [&](const CylinderObstacle& c) {
            if (std::abs(z - c.center.z()) > 0.5 * c.height) return kInf;
            return (xy - c.center.head<2>()).norm() - c.radius;
          },
          [&](const TreeObstacle& t) {
            double top = t.base.z() + t.height;
            if (z < t.base.z() || z > top) return kInf;
            double rho = (xy - t.base.head<2>()).norm();
            double radius = t.trunk_radius;
            double z_crown = CrownBase(t);
            if (z >= z_crown) {
              radius = std::max(radius, t.crown_radius * (top - z) / (top - z_crown));
            }
            return rho - radius;
          },
          [&](const SphereObstacle& s) {
            double dz = z - s.center.z();
            if (std::abs(dz) > s.radius) return kInf;
            return (xy - s.center.head<2>()).norm() - std::sqrt(s.radius * s.radius - dz * dz);
          }},
      obstacle);
}

AlignedBox BoundingBox(const Obstacle& obstacle) {
  return std::visit(
      Overloaded{[](const BoxObstacle& b) {
                   double c = std::abs(std::cos(b.yaw_rad)), s = std::abs(std::sin(b.yaw_rad));
                   Eigen::Vector3d half(0.5 * (c * b.size.x() + s * b.size.y()),
                                        0.5 * (s * b.size.x() + c * b.size.y()), 0.5 * b.size.z());
                   return AlignedBox{b.center - half, b.center + half};
                 },
                 [](const CylinderObstacle& c) {
                   Eigen::Vector3d half(c.radius, c.radius, 0.5 * c.height);
                   return AlignedBox{c.center - half, c.center + half};
                 },
                 [](const TreeObstacle& t) {
                   double r = std::max(t.trunk_radius, t.crown_radius);
                   return AlignedBox{t.base - Eigen::Vector3d(r, r, 0),
                                     t.base + Eigen::Vector3d(r, r, t.height)};
                 },
                 [](const SphereObstacle& s) {
                   return AlignedBox{s.center.array() - s.radius, s.center.array() + s.radius};
                 }},
      obstacle);
}

Footprint FootprintOf(const Obstacle& obstacle) {
  Footprint f;
  std::visit(Overloaded{[&](const BoxObstacle& b) {
                          f.is_disc = false;
                          f.center = b.center.head<2>();
                          f.half_size = 0.5 * b.size.head<2>();
                          f.yaw_rad = b.yaw_rad;
                        },
                        [&](const CylinderObstacle& c) {
                          f.center = c.center.head<2>();
                          f.radius_m = c.radius;
                        },
                        [&](const TreeObstacle& t) {
                          f.center = t.base.head<2>();
                          f.radius_m = std::max(t.trunk_radius, t.crown_radius);
                        },
                        [&](const SphereObstacle& s) {
                          f.center = s.center.head<2>();
                          f.radius_m = s.radius;
                        }},
             obstacle);
  return f;
}

double SignedDistance(const Footprint& footprint, const Eigen::Vector2d& xy) {
  if (footprint.is_disc) return (xy - footprint.center).norm() - footprint.radius_m;
  return BoxSdf<2>(ToLocal(xy - footprint.center, footprint.yaw_rad), footprint.half_size);
}

namespace {

std::array<Eigen::Vector2d, 4> Corners(const Footprint& f) {
  double c = std::cos(f.yaw_rad), s = std::sin(f.yaw_rad);
  Eigen::Vector2d ax(c, s), ay(-s, c);
  return {f.center + f.half_size.x() * ax + f.half_size.y() * ay,
          f.center - f.half_size.x() * ax + f.half_size.y() * ay,
          f.center - f.half_size.x() * ax - f.half_size.y() * ay,
          f.center + f.half_size.x() * ax - f.half_size.y() * ay};
}

bool RectanglesOverlap(const Footprint& a, const Footprint& b) {
  auto ca = Corners(a), cb = Corners(b);
  for (double yaw : {a.yaw_rad, b.yaw_rad}) {
    for (const Eigen::Vector2d& axis : {Eigen::Vector2d(std::cos(yaw), std::sin(yaw)),
                                        Eigen::Vector2d(-std::sin(yaw), std::cos(yaw))}) {
      double a_lo = kInf, a_hi = -kInf, b_lo = kInf, b_hi = -kInf;
      for (const auto& v : ca) {
        a_lo = std::min(a_lo, v.dot(axis));
        a_hi = std::max(a_hi, v.dot(axis));
      }
      for (const auto& v : cb) {
        b_lo = std::min(b_lo, v.dot(axis));
        b_hi = std::max(b_hi, v.dot(axis));
      }
      if (a_hi < b_lo || b_hi < a_lo) return false;  // separating axis
    }
  }
  return true;
}

}  // namespace

double Gap(const Footprint& a, const Footprint& b) {
  if (a.is_disc && b.is_disc) {
    return std::max(0.0, (a.center - b.center).norm() - a.radius_m - b.radius_m);
  }
  if (a.is_disc) return std::max(0.0, SignedDistance(b, a.center) - a.radius_m);
  if (b.is_disc) return std::max(0.0, SignedDistance(a, b.center) - b.radius_m);
  if (RectanglesOverlap(a, b)) return 0.0;
  // Disjoint convex polygons: the closest pair of points includes a vertex of one of them.
  double gap = kInf;
  for (const auto& v : Corners(a)) gap = std::min(gap, SignedDistance(b, v));
  for (const auto& v : Corners(b)) gap = std::min(gap, SignedDistance(a, v));
  return std::max(0.0, gap);
}

namespace {

double BoxLowerBound(const AlignedBox& box, const Eigen::Vector3d& p) {
  return (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0).norm();
}

}  // namespace

double SignedDistance(const World& world, const Eigen::Vector3d& p) {
  double best = kInf;
  for (const auto& obstacle : world.obstacles) {
    if (BoxLowerBound(BoundingBox(obstacle), p) >= best) continue;
    best = std::min(best, SignedDistance(obstacle, p));
  }
  return best;
}

bool Occupied(const World& world, const Eigen::Vector3d& p) {
  for (const auto& obstacle : world.obstacles) {
    if (BoundingBox(obstacle).Contains(p) && ContainsPoint(obstacle, p)) return true;
  }
  return false;
}

double SignedDistanceAtAltitude(const World& world, const Eigen::Vector2d& xy, double z) {
  double best = kInf;
  for (const auto& obstacle : world.obstacles) {
    best = std::min(best, SignedDistanceAtAltitude(obstacle, xy, z));
  }
  return best;
}

}  // namespace warmstart::worlds
