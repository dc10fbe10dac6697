#include "worlds/world.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/math_constants.h"
#include "worlds/triangle_mesh.h"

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
  if (!b.upright()) return BoxSdf<3>(Eigen::Vector3d(b.rotation().transpose() * d), 0.5 * b.size);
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

double TiltedCylinderDistance(const CylinderObstacle& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = c.rotation().transpose() * (p - c.center);
  return CylinderDistance(Eigen::Vector2d::Zero(), c.radius, -0.5 * c.height, 0.5 * c.height,
                          local);
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (k >= 2 && Cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && Cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

// Signed distance to a convex polygon given counter-clockwise; a segment or a point when it has
// fewer than three vertices (then never inside); +inf when empty.
double ConvexPolygonDistance(const std::vector<Eigen::Vector2d>& polygon,
                             const Eigen::Vector2d& q) {
  if (polygon.empty()) return kInf;
  if (polygon.size() == 1) return (q - polygon[0]).norm();
  double d = kInf;
  bool inside = polygon.size() >= 3;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    d = std::min(d, SegmentDistance(q, a, b));
    if (Cross(b - a, q - a) < 0) inside = false;
  }
  return inside ? -d : d;
}

std::array<Eigen::Vector3d, 8> BoxCorners(const BoxObstacle& b) {
  const Eigen::Matrix3d R = b.rotation();
  std::array<Eigen::Vector3d, 8> corners;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d sign((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
    corners[k] = b.center + R * (0.5 * b.size.cwiseProduct(sign));
  }
  return corners;
}

// The section of a box by the plane at altitude z: where its 12 edges cross the plane.
std::vector<Eigen::Vector2d> BoxSection(const BoxObstacle& b, double z) {
  const auto corners = BoxCorners(b);
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < 8; ++k) {
    for (int bit : {1, 2, 4}) {
      if (k & bit) continue;  // each edge once, from its corner with the bit clear
      const Eigen::Vector3d& a = corners[k];
      const Eigen::Vector3d& e = corners[k | bit];
      if ((a.z() - z) * (e.z() - z) > 0) continue;
      if (a.z() == e.z()) {
        points.push_back(a.head<2>());
        points.push_back(e.head<2>());
      } else {
        points.push_back((a + (z - a.z()) / (e.z() - a.z()) * (e - a)).head<2>());
      }
    }
  }
  return ConvexHull(std::move(points));
}

// Half extents of a cylinder's axis-aligned bounds about its centre.
Eigen::Vector3d CylinderHalfExtent(const CylinderObstacle& c) {
  const Eigen::Vector3d axis = c.rotation().col(2);
  Eigen::Vector3d half;
  for (int i = 0; i < 3; ++i) {
    half(i) = std::abs(axis(i)) * 0.5 * c.height +
              c.radius * std::sqrt(std::max(0.0, 1.0 - axis(i) * axis(i)));
  }
  return half;
}

// The section of a tilted cylinder by the plane at altitude z: the ends of both caps' chords
// and 256 points on the lateral surface, as a convex polygon (inscribed in the true section).
std::vector<Eigen::Vector2d> TiltedCylinderSection(const CylinderObstacle& c, double z) {
  constexpr int kLateralPoints = 256;
  const Eigen::Matrix3d R = c.rotation();
  const double half_height = 0.5 * c.height;
  // A surface point at angle phi and axial offset s has altitude
  // center.z + a cos(phi) + b sin(phi) + R(2, 2) s.
  const double a = c.radius * R(2, 0), b = c.radius * R(2, 1);
  std::vector<Eigen::Vector2d> points;
  auto add = [&](double phi, double s) {
    const Eigen::Vector3d local(c.radius * std::cos(phi), c.radius * std::sin(phi), s);
    points.push_back((c.center + R * local).head<2>());
  };
  const double amplitude = std::hypot(a, b);
  for (double s : {-half_height, half_height}) {
    const double k = z - c.center.z() - R(2, 2) * s;
    if (amplitude > 0 && std::abs(k) <= amplitude) {
      const double phase = std::atan2(b, a), offset = std::acos(k / amplitude);
      add(phase + offset, s);
      add(phase - offset, s);
    }
  }
  if (std::abs(R(2, 2)) > 1e-12) {
    for (int i = 0; i < kLateralPoints; ++i) {
      const double phi = 2 * kPi * i / kLateralPoints;
      const double s = (z - c.center.z() - a * std::cos(phi) - b * std::sin(phi)) / R(2, 2);
      if (std::abs(s) <= half_height) add(phi, s);
    }
  }
  return ConvexHull(std::move(points));
}

}  // namespace

std::string TypeName(const Obstacle& obstacle) {
  return std::visit(Overloaded{[](const BoxObstacle&) { return std::string("box"); },
                               [](const CylinderObstacle&) { return std::string("cylinder"); },
                               [](const TreeObstacle&) { return std::string("tree"); },
                               [](const SphereObstacle&) { return std::string("sphere"); },
                               [](const MeshObstacle&) { return std::string("mesh"); }},
                    obstacle);
}

double SignedDistance(const Obstacle& obstacle, const Eigen::Vector3d& p) {
  return std::visit(
      Overloaded{[&](const BoxObstacle& b) { return BoxDistance(b, p); },
                 [&](const CylinderObstacle& c) {
                   if (!c.upright()) return TiltedCylinderDistance(c, p);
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
                 [&](const SphereObstacle& s) { return (p - s.center).norm() - s.radius; },
                 [&](const MeshObstacle& m) { return m.solid->SignedDistance(p); }},
      obstacle);
}

bool ContainsPoint(const Obstacle& obstacle, const Eigen::Vector3d& p) {
  if (const auto* m = std::get_if<MeshObstacle>(&obstacle)) return m->solid->Contains(p);
  return SignedDistance(obstacle, p) <= 0;
}

double SignedDistanceAtAltitude(const Obstacle& obstacle, const Eigen::Vector2d& xy, double z) {
  return std::visit(
      Overloaded{
          [&](const BoxObstacle& b) {
            if (!b.upright()) return ConvexPolygonDistance(BoxSection(b, z), xy);
            if (std::abs(z - b.center.z()) > 0.5 * b.size.z()) return kInf;
            return BoxSdf<2>(ToLocal(xy - b.center.head<2>(), b.yaw_rad), 0.5 * b.size.head<2>());
          },
          [&](const CylinderObstacle& c) {
            if (!c.upright()) {
              if (std::abs(z - c.center.z()) > CylinderHalfExtent(c).z()) return kInf;
              return ConvexPolygonDistance(TiltedCylinderSection(c, z), xy);
            }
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
          },
          [&](const MeshObstacle& m) { return m.solid->SignedDistanceAtAltitude(xy, z); }},
      obstacle);
}

AlignedBox BoundingBox(const Obstacle& obstacle) {
  return std::visit(
      Overloaded{[](const BoxObstacle& b) {
                   if (!b.upright()) {
                     const Eigen::Vector3d half = b.rotation().cwiseAbs() * (0.5 * b.size);
                     return AlignedBox{b.center - half, b.center + half};
                   }
                   double c = std::abs(std::cos(b.yaw_rad)), s = std::abs(std::sin(b.yaw_rad));
                   Eigen::Vector3d half(0.5 * (c * b.size.x() + s * b.size.y()),
                                        0.5 * (s * b.size.x() + c * b.size.y()), 0.5 * b.size.z());
                   return AlignedBox{b.center - half, b.center + half};
                 },
                 [](const CylinderObstacle& c) {
                   if (!c.upright()) {
                     const Eigen::Vector3d half = CylinderHalfExtent(c);
                     return AlignedBox{c.center - half, c.center + half};
                   }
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
                 },
                 [](const MeshObstacle& m) { return m.solid->bounds(); }},
      obstacle);
}

Footprint FootprintOf(const Obstacle& obstacle) {
  Footprint f;
  const bool tilted = std::visit(Overloaded{[](const BoxObstacle& b) { return !b.upright(); },
                                            [](const CylinderObstacle& c) { return !c.upright(); },
                                            [](const auto&) { return false; }},
                                 obstacle);
  if (tilted) {
    const AlignedBox box = BoundingBox(obstacle);
    f.is_disc = false;
    f.center = 0.5 * (box.min + box.max).head<2>();
    f.half_size = 0.5 * (box.max - box.min).head<2>();
    return f;
  }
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
                        },
                        [&](const MeshObstacle&) {}},  // handled above
             obstacle);
  return f;
}

std::vector<Eigen::Vector2d> TopOutline(const Obstacle& obstacle) {
  std::vector<Eigen::Vector2d> points;
  if (const auto* b = std::get_if<BoxObstacle>(&obstacle)) {
    for (const auto& corner : BoxCorners(*b)) points.push_back(corner.head<2>());
  } else if (const auto* c = std::get_if<CylinderObstacle>(&obstacle); c && !c->upright()) {
    constexpr int kPointsPerCap = 64;
    const Eigen::Matrix3d R = c->rotation();
    for (double s : {-0.5 * c->height, 0.5 * c->height}) {
      for (int i = 0; i < kPointsPerCap; ++i) {
        const double phi = 2 * kPi * i / kPointsPerCap;
        const Eigen::Vector3d local(c->radius * std::cos(phi), c->radius * std::sin(phi), s);
        points.push_back((c->center + R * local).head<2>());
      }
    }
  } else if (const auto* m = std::get_if<MeshObstacle>(&obstacle)) {
    for (const auto& v : m->solid->mesh().vertices) points.push_back(v.head<2>());
  }
  return ConvexHull(std::move(points));
}

Eigen::Matrix3d RotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad) {
  // Yaw alone: the very expression the upright paths have always used (bit-identical results).
  if (roll_rad == 0 && pitch_rad == 0) {
    return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2, 0) = -sin(pitch).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) < 1.0 - 1e-12) {
    return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
  }
  return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};  // gimbal lock: roll folded into yaw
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
