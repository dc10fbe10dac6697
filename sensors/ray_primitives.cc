#include "sensors/ray_primitives.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <variant>

namespace warmstart::sensors {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Primitive BoxPrimitive(const worlds::BoxObstacle& b, const worlds::Obstacle& obstacle) {
  Primitive p;
  p.kind = Primitive::kBox;
  p.center = b.center;
  p.cos_yaw = std::cos(b.yaw_rad);
  p.sin_yaw = std::sin(b.yaw_rad);
  if (!b.upright()) {
    p.tilted = true;
    p.frame_origin = b.center;
    p.world_to_local = b.rotation().transpose();
    p.center.setZero();
    p.cos_yaw = 1;
    p.sin_yaw = 0;
  }
  p.half = 0.5 * b.size;
  p.bounds = worlds::BoundingBox(obstacle);
  return p;
}

Primitive CylinderPrimitive(const worlds::CylinderObstacle& c, const worlds::Obstacle& obstacle) {
  Primitive p;
  p.kind = Primitive::kCylinder;
  p.center = c.center;
  p.radius = c.radius;
  p.z_lo = c.center.z() - 0.5 * c.height;
  p.z_hi = c.center.z() + 0.5 * c.height;
  if (!c.upright()) {
    p.tilted = true;
    p.frame_origin = c.center;
    p.world_to_local = c.rotation().transpose();
    p.center.setZero();
    p.z_lo = -0.5 * c.height;
    p.z_hi = 0.5 * c.height;
  }
  p.bounds = worlds::BoundingBox(obstacle);
  return p;
}

// The trunk (a cylinder) and the crown (a cone) of a tree, appended to `out`.
void AddTreePrimitives(const worlds::TreeObstacle& t, std::vector<Primitive>* out) {
  Primitive trunk;
  trunk.kind = Primitive::kCylinder;
  trunk.center = t.base;
  trunk.radius = t.trunk_radius;
  trunk.z_lo = t.base.z();
  trunk.z_hi = t.base.z() + t.height;
  Primitive crown = trunk;
  crown.kind = Primitive::kCone;
  crown.radius = t.crown_radius;
  crown.z_lo = t.base.z() + worlds::kTreeCrownBaseFraction * t.height;
  for (Primitive* p : {&trunk, &crown}) {
    Eigen::Vector3d r(p->radius, p->radius, 0);
    p->bounds.min = Eigen::Vector3d(p->center.x(), p->center.y(), p->z_lo) - r;
    p->bounds.max = Eigen::Vector3d(p->center.x(), p->center.y(), p->z_hi) + r;
    out->push_back(*p);
  }
}

// Clips `span` to the slab lo <= o + d t <= hi.
void ClipSlab(double o, double d, double lo, double hi, Span* span) {
  if (d == 0) {
    if (o < lo || o > hi) span->lo = kInf, span->hi = -kInf;
    return;
  }
  double t0 = (lo - o) / d, t1 = (hi - o) / d;
  if (t0 > t1) std::swap(t0, t1);
  span->Clip(t0, t1);
}

Span InsideBox(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Span span;
  Eigen::Vector3d r = o - p.center;
  double lox = p.cos_yaw * r.x() + p.sin_yaw * r.y();
  double loy = -p.sin_yaw * r.x() + p.cos_yaw * r.y();
  double ldx = p.cos_yaw * d.x() + p.sin_yaw * d.y();
  double ldy = -p.sin_yaw * d.x() + p.cos_yaw * d.y();
  ClipSlab(lox, ldx, -p.half.x(), p.half.x(), &span);
  ClipSlab(loy, ldy, -p.half.y(), p.half.y(), &span);
  ClipSlab(r.z(), d.z(), -p.half.z(), p.half.z(), &span);
  return span;
}

Span InsideSphere(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Eigen::Vector3d r = o - p.center;
  double a = d.squaredNorm(), b = r.dot(d), c = r.squaredNorm() - p.radius * p.radius;
  double disc = b * b - a * c;
  if (disc < 0) return Span{kInf, -kInf};
  double s = std::sqrt(disc);
  return Span{(-b - s) / a, (-b + s) / a};
}

Span InsideCylinder(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Span span;
  ClipSlab(o.z(), d.z(), p.z_lo, p.z_hi, &span);
  if (span.empty()) return span;
  double rx = o.x() - p.center.x(), ry = o.y() - p.center.y();
  double a = d.x() * d.x() + d.y() * d.y();
  double b = rx * d.x() + ry * d.y();
  double c = rx * rx + ry * ry - p.radius * p.radius;
  if (a == 0) {
    if (c > 0) return Span{kInf, -kInf};
    return span;
  }
  double disc = b * b - a * c;
  if (disc < 0) return Span{kInf, -kInf};
  double s = std::sqrt(disc);
  span.Clip((-b - s) / a, (-b + s) / a);
  return span;
}

Span InsideCone(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Span span;
  ClipSlab(o.z(), d.z(), p.z_lo, p.z_hi, &span);
  if (span.empty()) return span;
  // Inside: rho <= k w with w = z_hi - z >= 0 (guaranteed by the slab), k = R / height.
  // f(t) = rho^2 - k^2 w^2 = A t^2 + 2 B t + C <= 0 describes the double cone.
  double k = p.radius / (p.z_hi - p.z_lo), k2 = k * k;
  double rx = o.x() - p.center.x(), ry = o.y() - p.center.y(), w0 = p.z_hi - o.z();
  double A = d.x() * d.x() + d.y() * d.y() - k2 * d.z() * d.z();
  double B = rx * d.x() + ry * d.y() + k2 * w0 * d.z();
  double C = rx * rx + ry * ry - k2 * w0 * w0;
  if (A == 0) {
    if (B == 0) return C <= 0 ? span : Span{kInf, -kInf};
    double t = -C / (2 * B);
    if (B > 0)
      span.Clip(-kInf, t);
    else
      span.Clip(t, kInf);
    return span;
  }
  double disc = B * B - A * C;
  if (A > 0) {
    if (disc < 0) return Span{kInf, -kInf};
    double s = std::sqrt(disc);
    span.Clip((-B - s) / A, (-B + s) / A);
    return span;
  }
  // A < 0: f <= 0 outside the roots; the slab keeps only the lower nappe's part.
  if (disc <= 0) return span;
  double s = std::sqrt(disc);
  double r1 = (-B + s) / A, r2 = (-B - s) / A;  // r1 < r2 since A < 0
  Span below = span, above = span;
  below.Clip(-kInf, r1);
  above.Clip(r2, kInf);
  if (below.empty()) return above;
  if (above.empty()) return below;
  // Both non-empty: keep the one lying in the lower nappe (w >= 0 at its middle).
  double tm = 0.5 * (below.lo + below.hi);
  return (p.z_hi - (o.z() + d.z() * tm) >= 0) ? below : above;
}

}  // namespace

std::vector<Primitive> Primitives(const worlds::World& world) {
  std::vector<Primitive> out;
  for (const auto& obstacle : world.obstacles) {
    if (const auto* b = std::get_if<worlds::BoxObstacle>(&obstacle)) {
      out.push_back(BoxPrimitive(*b, obstacle));
    } else if (const auto* c = std::get_if<worlds::CylinderObstacle>(&obstacle)) {
      out.push_back(CylinderPrimitive(*c, obstacle));
    } else if (const auto* t = std::get_if<worlds::TreeObstacle>(&obstacle)) {
      AddTreePrimitives(*t, &out);
    } else if (const auto* s = std::get_if<worlds::SphereObstacle>(&obstacle)) {
      Primitive p;
      p.kind = Primitive::kSphere;
      p.center = s->center;
      p.radius = s->radius;
      p.bounds = worlds::BoundingBox(obstacle);
      out.push_back(p);
    }
  }
  return out;
}

Span Inside(const Primitive& p, const Eigen::Vector3d& world_o, const Eigen::Vector3d& world_d) {
  Eigen::Vector3d o = world_o, d = world_d;
  if (p.tilted) {
    o = p.world_to_local * (world_o - p.frame_origin);
    d = p.world_to_local * world_d;
  }
  switch (p.kind) {
    case Primitive::kBox:
      return InsideBox(p, o, d);
    case Primitive::kSphere:
      return InsideSphere(p, o, d);
    case Primitive::kCylinder:
      return InsideCylinder(p, o, d);
    case Primitive::kCone:
      return InsideCone(p, o, d);
  }
  return Span{};
}

double FirstHit(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double tnear, double tfar) {
  Span s = Inside(p, o, d);
  if (s.empty()) return kInf;
  double t = s.lo >= tnear ? s.lo : s.hi;
  return (t >= tnear && t < tfar) ? t : kInf;
}

}  // namespace warmstart::sensors
