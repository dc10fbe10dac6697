#include "sensors/depth_camera.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/target_clones.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::sensors {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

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

std::vector<Primitive> Primitives(const worlds::World& world) {
  std::vector<Primitive> out;
  for (const auto& obstacle : world.obstacles) {
    if (const auto* b = std::get_if<worlds::BoxObstacle>(&obstacle)) {
      Primitive p;
      p.kind = Primitive::kBox;
      p.center = b->center;
      p.cos_yaw = std::cos(b->yaw_rad);
      p.sin_yaw = std::sin(b->yaw_rad);
      if (!b->upright()) {
        p.tilted = true;
        p.frame_origin = b->center;
        p.world_to_local = b->rotation().transpose();
        p.center.setZero();
        p.cos_yaw = 1;
        p.sin_yaw = 0;
      }
      p.half = 0.5 * b->size;
      p.bounds = worlds::BoundingBox(obstacle);
      out.push_back(p);
    } else if (const auto* c = std::get_if<worlds::CylinderObstacle>(&obstacle)) {
      Primitive p;
      p.kind = Primitive::kCylinder;
      p.center = c->center;
      p.radius = c->radius;
      p.z_lo = c->center.z() - 0.5 * c->height;
      p.z_hi = c->center.z() + 0.5 * c->height;
      if (!c->upright()) {
        p.tilted = true;
        p.frame_origin = c->center;
        p.world_to_local = c->rotation().transpose();
        p.center.setZero();
        p.z_lo = -0.5 * c->height;
        p.z_hi = 0.5 * c->height;
      }
      p.bounds = worlds::BoundingBox(obstacle);
      out.push_back(p);
    } else if (const auto* t = std::get_if<worlds::TreeObstacle>(&obstacle)) {
      Primitive trunk;
      trunk.kind = Primitive::kCylinder;
      trunk.center = t->base;
      trunk.radius = t->trunk_radius;
      trunk.z_lo = t->base.z();
      trunk.z_hi = t->base.z() + t->height;
      Primitive crown = trunk;
      crown.kind = Primitive::kCone;
      crown.radius = t->crown_radius;
      crown.z_lo = t->base.z() + worlds::kTreeCrownBaseFraction * t->height;
      for (Primitive* p : {&trunk, &crown}) {
        Eigen::Vector3d r(p->radius, p->radius, 0);
        p->bounds.min = Eigen::Vector3d(p->center.x(), p->center.y(), p->z_lo) - r;
        p->bounds.max = Eigen::Vector3d(p->center.x(), p->center.y(), p->z_hi) + r;
        out.push_back(*p);
      }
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

// An interval of the ray parameter.
struct Span {
  double lo = -kInf, hi = kInf;
  bool empty() const { return !(lo <= hi); }
  void Clip(double a, double b) {
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
};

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

// Interval of t where the ray is inside the primitive (all primitives are convex).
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

// First surface crossing in [tnear, tfar), or +inf.
double FirstHit(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double tnear, double tfar) {
  Span s = Inside(p, o, d);
  if (s.empty()) return kInf;
  double t = s.lo >= tnear ? s.lo : s.hi;
  return (t >= tnear && t < tfar) ? t : kInf;
}

void BoundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto* prims = static_cast<const std::vector<Primitive>*>(args->geometryUserPtr);
  const AlignedBox& b = (*prims)[args->primID].bounds;
  constexpr double kPadM = 1e-4;  // float rounding must never cull a hit
  args->bounds_o->lower_x = static_cast<float>(b.min.x() - kPadM);
  args->bounds_o->lower_y = static_cast<float>(b.min.y() - kPadM);
  args->bounds_o->lower_z = static_cast<float>(b.min.z() - kPadM);
  args->bounds_o->upper_x = static_cast<float>(b.max.x() + kPadM);
  args->bounds_o->upper_y = static_cast<float>(b.max.y() + kPadM);
  args->bounds_o->upper_z = static_cast<float>(b.max.z() + kPadM);
}

void IntersectCallback(const RTCIntersectFunctionNArguments* args) {
  const auto* prims = static_cast<const std::vector<Primitive>*>(args->geometryUserPtr);
  const Primitive& prim = (*prims)[args->primID];
  const unsigned n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    Eigen::Vector3d o(RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i));
    Eigen::Vector3d d(RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i));
    double t = FirstHit(prim, o, d, RTCRayN_tnear(ray, n, i), RTCRayN_tfar(ray, n, i));
    if (!(t < kInf)) continue;
    RTCRayN_tfar(ray, n, i) = static_cast<float>(t);
    RTCHitN_Ng_x(hit, n, i) = 0;
    RTCHitN_Ng_y(hit, n, i) = 0;
    RTCHitN_Ng_z(hit, n, i) = 1;
    RTCHitN_u(hit, n, i) = 0;
    RTCHitN_v(hit, n, i) = 0;
    RTCHitN_primID(hit, n, i) = args->primID;
    RTCHitN_geomID(hit, n, i) = args->geomID;
    RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
  }
}

// A mesh as Embree's own triangle geometry (world-frame vertices, stored in float by Embree).
void AttachTriangles(RTCDevice device, RTCScene scene, const worlds::TriangleMesh& mesh) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
      mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
      mesh.triangles.size()));
  if (vertices && indices) {
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      for (int a = 0; a < 3; ++a) vertices[3 * i + a] = static_cast<float>(mesh.vertices[i](a));
    }
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int a = 0; a < 3; ++a) indices[3 * i + a] = static_cast<unsigned>(mesh.triangles[i](a));
    }
  }
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
}

void ErrorCallback(void* user, RTCError code, const char* message) {
  auto* text = static_cast<std::string*>(user);
  *text =
      "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
}

uint64_t SplitMix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double Unit(std::mt19937_64& rng) {  // (0, 1]
  return (static_cast<double>(rng() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

constexpr int kPacket = 16;  // rays per Embree packet

// One row's ray directions and far limits, padded to whole packets (the padding rays are
// invalid).
struct RowRays {
  explicit RowRays(int padded_width)
      : x(padded_width), y(padded_width), z(padded_width), tfar(padded_width) {}
  std::vector<float> x, y, z, tfar;
};

// Sets what every ray of the packet shares; per ray only the direction, tfar and the hit ids
// change.
void InitPacket(const Eigen::Vector3f& origin, float tnear, RTCRayHit16* packet) {
  for (int i = 0; i < kPacket; ++i) {
    packet->ray.org_x[i] = origin.x();
    packet->ray.org_y[i] = origin.y();
    packet->ray.org_z[i] = origin.z();
    packet->ray.tnear[i] = tnear;
    packet->ray.time[i] = 0;
    packet->ray.mask[i] = 0xFFFFFFFFu;
    packet->ray.id[i] = static_cast<unsigned>(i);
    packet->ray.flags[i] = 0;
  }
}

// The directions through the pixel centres of a row: row_dir at the principal point, plus du
// per pixel. Every ray's tfar is `tfar`.
void SetRowDirections(const Eigen::Vector3d& row_dir, const Eigen::Vector3d& du, double cx_px,
                      float tfar, RowRays* rays) {
  const int padded_width = static_cast<int>(rays->x.size());
  // Locals and restrict pointers, so that the loop vectorises (the arithmetic is the same).
  float* __restrict x = rays->x.data();
  float* __restrict y = rays->y.data();
  float* __restrict z = rays->z.data();
  float* __restrict far = rays->tfar.data();
  const double r0 = row_dir.x(), r1 = row_dir.y(), r2 = row_dir.z();
  const double d0 = du.x(), d1 = du.y(), d2 = du.z();
  for (int u = 0; u < padded_width; ++u) {
    const double s = u + 0.5 - cx_px;
    x[u] = static_cast<float>(r0 + d0 * s);
    y[u] = static_cast<float>(r1 + d1 * s);
    z[u] = static_cast<float>(r2 + d2 * s);
    far[u] = tfar;
  }
}

// What one Render call needs of a TraceRegion, relative to the camera centre, in float. The box
// is widened by kRegionSlackM on every side, which keeps the cut beyond the consumer's own
// clipping (in double, along its own direction) by more than float rounding can move it.
struct RegionCut {
  float lo[3], hi[3];  // box corners minus the camera centre: lo < 0 < hi
  float max_length_m, min_length_m, tnear, relative_margin, absolute_margin_m;
  // The centre is within max_length_m of an x or y face: only then can a ray leave the box
  // through one before max_length_m.
  bool near_xy_face;
};
constexpr double kRegionSlackM = 0.01;

// Null when the camera centre is not inside the box (then every ray is traced in full).
bool MakeRegionCut(const Eigen::Vector3d& origin, const TraceRegion& region, float tnear,
                   RegionCut* cut) {
  for (int a = 0; a < 3; ++a) {
    if (!(origin[a] > region.box.min[a] && origin[a] < region.box.max[a])) return false;
    cut->lo[a] = static_cast<float>(region.box.min[a] - kRegionSlackM - origin[a]);
    cut->hi[a] = static_cast<float>(region.box.max[a] + kRegionSlackM - origin[a]);
  }
  cut->max_length_m = static_cast<float>(std::min(region.max_length_m, 1e30));
  cut->min_length_m = static_cast<float>(region.min_length_m);
  cut->tnear = tnear;
  cut->relative_margin = 1e-3f;
  cut->absolute_margin_m = 1e-3f;
  cut->near_xy_face = false;
  for (int a = 0; a < 2; ++a) {
    cut->near_xy_face =
        cut->near_xy_face || -cut->lo[a] <= cut->max_length_m || cut->hi[a] <= cut->max_length_m;
  }
  return true;
}

// Lowers each ray's tfar to where it leaves the widened box or reaches max_length_m (never
// below min_length_m, nor tnear), plus TraceRegion's margin. Branch-free, so it vectorises:
// a zero direction component gives +-inf slab bounds (lo < 0 < hi, so never NaN).
// kNearXYFace false leaves out the x and y faces, which no ray reaches within max_length_m.
template <bool kNearXYFace>
WARMSTART_TARGET_CLONES void LimitToRegionLoop(const RegionCut& cut, RowRays* rays) {
  const int padded_width = static_cast<int>(rays->x.size());
  const float* __restrict dx = rays->x.data();
  const float* __restrict dy = rays->y.data();
  const float* __restrict dz = rays->z.data();
  float* __restrict tfar = rays->tfar.data();
  const float lo_x = cut.lo[0], lo_y = cut.lo[1], lo_z = cut.lo[2];
  const float hi_x = cut.hi[0], hi_y = cut.hi[1], hi_z = cut.hi[2];
  const float max_length = cut.max_length_m, min_length = cut.min_length_m, tnear = cut.tnear;
  const float scale = 1.0f + cut.relative_margin, margin = cut.absolute_margin_m;
  auto exit = [](float lo, float hi, float d) {
    const float inv = 1.0f / d, ta = lo * inv, tb = hi * inv;
    return ta > tb ? ta : tb;
  };
  for (int u = 0; u < padded_width; ++u) {
    const float inv_norm = 1.0f / std::sqrt(dx[u] * dx[u] + dy[u] * dy[u] + dz[u] * dz[u]);
    float t = max_length * inv_norm;
    if constexpr (kNearXYFace) {
      const float ex = exit(lo_x, hi_x, dx[u]);
      const float ey = exit(lo_y, hi_y, dy[u]);
      t = ex < t ? ex : t;
      t = ey < t ? ey : t;
    }
    const float ez = exit(lo_z, hi_z, dz[u]);
    t = ez < t ? ez : t;
    const float t_min = min_length * inv_norm;
    t = t > t_min ? t : t_min;
    t = t * scale + margin;
    t = t > tnear ? t : tnear;
    tfar[u] = t < tfar[u] ? t : tfar[u];
  }
}

void LimitToRegion(const RegionCut& cut, RowRays* rays) {
  if (cut.near_xy_face) {
    LimitToRegionLoop<true>(cut, rays);
  } else {
    LimitToRegionLoop<false>(cut, rays);
  }
}

// Traces row v, a packet at a time, and writes the distance of every hit into `out`.
void TraceRow(RTCScene scene, const RowRays& rays, int v, int width, RTCIntersectContext* context,
              RTCRayHit16* packet, float* out) {
  alignas(64) int valid[kPacket];
  for (int u0 = 0; u0 < width; u0 += kPacket) {
    for (int i = 0; i < kPacket; ++i) {
      valid[i] = u0 + i < width ? -1 : 0;
      packet->ray.dir_x[i] = rays.x[u0 + i];
      packet->ray.dir_y[i] = rays.y[u0 + i];
      packet->ray.dir_z[i] = rays.z[u0 + i];
      packet->ray.tfar[i] = rays.tfar[u0 + i];
      packet->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packet->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene, context, packet);
    for (int i = 0; i < kPacket && u0 + i < width; ++i) {
      if (packet->hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
        out[static_cast<size_t>(v) * width + u0 + i] = packet->ray.tfar[i];
      }
    }
  }
}

// A primitive's box in float, widened by kPrimitiveBoxPadM: a ray that hits the primitive passes
// through it whatever float rounding does to the box test.
struct FloatBox {
  float lo[3], hi[3];
};
constexpr double kPrimitiveBoxPadM = 1e-3;

std::vector<FloatBox> FloatBoxes(const std::vector<Primitive>& primitives) {
  std::vector<FloatBox> boxes;
  for (const Primitive& p : primitives) {
    FloatBox b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = static_cast<float>(p.bounds.min[a] - kPrimitiveBoxPadM);
      b.hi[a] = static_cast<float>(p.bounds.max[a] + kPrimitiveBoxPadM);
    }
    boxes.push_back(b);
  }
  return boxes;
}

// Per-thread buffers of TraceRowDirect.
struct DirectScratch {
  std::vector<int> candidates;
  std::vector<float> packet_t_max;  // per packet of kPacket rays: the largest tfar
  std::vector<float> nearest;       // per pixel: the ray's tfar, lowered by each hit
  std::vector<uint8_t> passes;      // per pixel: the ray passes through the candidate's box
};

// Which of the rays [u0, u0 + n) pass through `box` between tnear and their nearest hit so far
// (loosely: the test only has to keep every ray that can hit the primitive, so float rounding
// and the instruction set do not matter).
void PassesThrough(const FloatBox& box, const Eigen::Vector3f& origin, const RowRays& rays, int u0,
                   int n, float tnear, const float* __restrict nearest,
                   uint8_t* __restrict passes) {
  const float lo_x = box.lo[0] - origin.x(), hi_x = box.hi[0] - origin.x();
  const float lo_y = box.lo[1] - origin.y(), hi_y = box.hi[1] - origin.y();
  const float lo_z = box.lo[2] - origin.z(), hi_z = box.hi[2] - origin.z();
  const float* __restrict dx = rays.x.data() + u0;
  const float* __restrict dy = rays.y.data() + u0;
  const float* __restrict dz = rays.z.data() + u0;
  nearest += u0;
  passes += u0;
  constexpr float kSlack = 1e-5f;
  const float enter0 = tnear * (1 - kSlack) - kSlack;
  auto slab = [](float lo, float hi, float d, float* enter, float* exit) {
    const float inv = 1.0f / (std::fabs(d) < 1e-20f ? 1e-20f : d);
    const float t0 = lo * inv, t1 = hi * inv;
    const float near = t0 < t1 ? t0 : t1, far = t0 < t1 ? t1 : t0;
    *enter = near > *enter ? near : *enter;
    *exit = far < *exit ? far : *exit;
  };
  for (int i = 0; i < n; ++i) {
    float enter = enter0, exit = nearest[i] * (1 + kSlack) + kSlack;
    slab(lo_x, hi_x, dx[i], &enter, &exit);
    slab(lo_y, hi_y, dy[i], &enter, &exit);
    slab(lo_z, hi_z, dz[i], &enter, &exit);
    passes[i] = enter <= exit * (1 + kSlack) + kSlack;
  }
}

// A box around the rays [u0, u1], each from the centre to its tfar (at most t_max). A row's
// directions are linear in u, so the rays lie in the triangle of the centre and the rays u0 and
// u1 at t_max.
void RayBox(const Eigen::Vector3f& origin, const RowRays& rays, int u0, int u1, float t_max,
            float lo[3], float hi[3]) {
  const float first[3] = {rays.x[u0], rays.y[u0], rays.z[u0]};
  const float last[3] = {rays.x[u1], rays.y[u1], rays.z[u1]};
  for (int a = 0; a < 3; ++a) {
    const float e0 = origin[a] + t_max * first[a], e1 = origin[a] + t_max * last[a];
    lo[a] = std::min(origin[a], std::min(e0, e1));
    hi[a] = std::max(origin[a], std::max(e0, e1));
  }
}

bool Overlaps(const FloatBox& box, const float lo[3], const float hi[3]) {
  constexpr float kPadM = 0.01f;  // far above the rounding of the ray ends
  for (int a = 0; a < 3; ++a) {
    if (box.lo[a] > hi[a] + kPadM || box.hi[a] < lo[a] - kPadM) return false;
  }
  return true;
}

// Row v without Embree, for worlds of primitives only: what TraceRow gives, bit for bit. Faster
// than Embree for the short rays of a TraceRegion (the map camera's: 1.8x), slower for full-range
// images (0.6x), so Render uses it only with a region. The
// primitives whose boxes meet the box around the row's rays (from the centre to their tfar) are
// the row's candidates; per packet of rays, those whose boxes meet the packet's box; per ray,
// those whose boxes it passes through. Each ray keeps the nearest FirstHit, as Embree's
// traversal with IntersectCallback does.
void TraceRowDirect(const std::vector<Primitive>& primitives, const std::vector<FloatBox>& boxes,
                    const Eigen::Vector3f& origin, const RowRays& rays, int v, int width,
                    float tnear, DirectScratch* s, float* out) {
  const int packets = (width + kPacket - 1) / kPacket;
  s->packet_t_max.resize(packets);
  for (int k = 0; k < packets; ++k) {  // the padding rays' tfar is like the others'
    const float* tfar = rays.tfar.data() + k * kPacket;
    float t_max = tfar[0];
    for (int i = 1; i < kPacket; ++i) t_max = tfar[i] > t_max ? tfar[i] : t_max;
    s->packet_t_max[k] = t_max;
  }
  float lo[3], hi[3];
  RayBox(origin, rays, 0, width - 1,
         *std::max_element(s->packet_t_max.begin(), s->packet_t_max.end()), lo, hi);
  s->candidates.clear();
  for (size_t p = 0; p < boxes.size(); ++p) {
    if (Overlaps(boxes[p], lo, hi)) s->candidates.push_back(static_cast<int>(p));
  }
  if (s->candidates.empty()) return;
  s->nearest.assign(rays.tfar.begin(), rays.tfar.begin() + width);
  s->passes.resize(width);
  const Eigen::Vector3d o = origin.cast<double>();
  float* out_row = out + static_cast<size_t>(v) * width;
  for (int u0 = 0; u0 < width; u0 += kPacket) {
    const int n = std::min(kPacket, width - u0);
    RayBox(origin, rays, u0, u0 + n - 1, s->packet_t_max[u0 / kPacket], lo, hi);
    for (const int p : s->candidates) {
      if (!Overlaps(boxes[p], lo, hi)) continue;
      PassesThrough(boxes[p], origin, rays, u0, n, tnear, s->nearest.data(), s->passes.data());
      for (int u = u0; u < u0 + n; ++u) {
        if (!s->passes[u]) continue;
        const Eigen::Vector3d d(rays.x[u], rays.y[u], rays.z[u]);
        const double t = FirstHit(primitives[p], o, d, tnear, s->nearest[u]);
        if (!(t < kInf)) continue;
        s->nearest[u] = static_cast<float>(t);
        out_row[u] = s->nearest[u];
      }
    }
  }
}

// Depth noise on row v of `out`, from a stream of its own.
void AddRowNoise(uint64_t noise_seed, double stddev_per_m2, int v, int width, float* out) {
  std::mt19937_64 rng(noise_seed ^ SplitMix(static_cast<uint64_t>(v)));
  for (int u = 0; u < width; ++u) {
    float& z = out[static_cast<size_t>(v) * width + u];
    // Box-Muller; draw for every pixel so the stream does not depend on the scene.
    double g = std::sqrt(-2.0 * std::log(Unit(rng))) * std::cos(2.0 * kPi * Unit(rng));
    if (std::isfinite(z)) z += static_cast<float>(stddev_per_m2 * z * z * g);
  }
}

void Validate(const CameraConfig& c) {
  auto fail = [](const std::string& key, const std::string& expected, double got) {
    throw InputError("camera config: " + key + ": expected " + expected + ", got " +
                     std::to_string(got));
  };
  if (c.width_px <= 0) fail("width_px", "an integer > 0", c.width_px);
  if (c.height_px <= 0) fail("height_px", "an integer > 0", c.height_px);
  if (!(c.horizontal_fov_deg > 0 && c.horizontal_fov_deg < 180)) {
    fail("horizontal_fov_deg", "a number in (0, 180)", c.horizontal_fov_deg);
  }
  if (!(c.vertical_fov_deg > 0 && c.vertical_fov_deg < 180)) {
    fail("vertical_fov_deg", "a number in (0, 180)", c.vertical_fov_deg);
  }
  if (!(c.min_range_m >= 0)) fail("min_range_m", "a number >= 0", c.min_range_m);
  if (!(c.max_range_m > c.min_range_m) || !std::isfinite(c.max_range_m)) {
    fail("max_range_m", "a finite number > min_range_m", c.max_range_m);
  }
  if (!(c.noise_stddev_per_m2 >= 0)) {
    fail("noise_stddev_per_m2", "a number >= 0", c.noise_stddev_per_m2);
  }
  if (c.num_threads < 1) fail("num_threads", "an integer >= 1", c.num_threads);
}

}  // namespace

struct DepthCamera::Impl {
  std::vector<Primitive> primitives;
  std::vector<FloatBox> boxes;  // of the primitives, for TraceRowDirect
  bool direct = false;          // no meshes: trace without Embree
  std::string error;  // last message from the device's error callback
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

Eigen::Isometry3d DefaultCameraMount() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  // Columns: the camera axes x, y, z expressed in the body frame.
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  T.linear() = R;
  return T;
}

CameraIntrinsics IntrinsicsOf(const CameraConfig& config) {
  CameraIntrinsics k;
  k.width_px = config.width_px;
  k.height_px = config.height_px;
  k.fx_px = 0.5 * config.width_px / std::tan(0.5 * config.horizontal_fov_deg * kPi / 180.0);
  k.fy_px = 0.5 * config.height_px / std::tan(0.5 * config.vertical_fov_deg * kPi / 180.0);
  k.cx_px = 0.5 * config.width_px;
  k.cy_px = 0.5 * config.height_px;
  return k;
}

DepthCamera::DepthCamera(const worlds::World& world, CameraConfig config)
    : config_(std::move(config)), impl_(new Impl) {
  Validate(config_);
  intrinsics_ = IntrinsicsOf(config_);
  impl_->primitives = Primitives(world);
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) {
    throw std::runtime_error("Embree: cannot create device (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(impl_->device, ErrorCallback, &impl_->error);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  if (!impl_->primitives.empty()) {
    RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(impl_->primitives.size()));
    rtcSetGeometryUserData(geometry, &impl_->primitives);
    rtcSetGeometryBoundsFunction(geometry, BoundsCallback, &impl_->primitives);
    rtcSetGeometryIntersectFunction(geometry, IntersectCallback);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(impl_->scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  bool has_mesh = false;
  for (const auto& obstacle : world.obstacles) {
    if (const auto* mesh = std::get_if<worlds::MeshObstacle>(&obstacle)) {
      AttachTriangles(impl_->device, impl_->scene, mesh->solid->mesh());
      has_mesh = true;
    }
  }
  impl_->boxes = FloatBoxes(impl_->primitives);
  impl_->direct = !has_mesh && !config_.embree_always;
  rtcCommitScene(impl_->scene);
  if (!impl_->error.empty()) throw std::runtime_error(impl_->error);
}

DepthCamera::~DepthCamera() = default;
DepthCamera::DepthCamera(DepthCamera&&) noexcept = default;
DepthCamera& DepthCamera::operator=(DepthCamera&&) noexcept = default;

DepthImage DepthCamera::Render(const Eigen::Isometry3d& T_world_body, double stamp_s,
                               const TraceRegion* region) const {
  DepthImage image;
  image.intrinsics = intrinsics_;
  image.stamp_s = stamp_s;
  const int width = intrinsics_.width_px, height = intrinsics_.height_px;
  image.depth_m.assign(static_cast<size_t>(width) * height, DepthImage::kNoReturn);

  const Eigen::Isometry3d T_world_camera = T_world_body * config_.T_body_camera;
  const Eigen::Matrix3d R = T_world_camera.linear();
  const Eigen::Vector3f origin = T_world_camera.translation().cast<float>();
  const float tnear = static_cast<float>(config_.min_range_m);
  const float tfar = static_cast<float>(config_.max_range_m);
  const double inv_fx = 1.0 / intrinsics_.fx_px, inv_fy = 1.0 / intrinsics_.fy_px;
  const bool noisy = config_.noise_stddev_per_m2 > 0;
  if (noisy) region = nullptr;  // noise could bring a return cut beyond the region back in
  uint64_t stamp_bits = 0;
  static_assert(sizeof(stamp_bits) == sizeof(stamp_s));
  std::memcpy(&stamp_bits, &stamp_s, sizeof(stamp_bits));
  const uint64_t noise_seed = SplitMix(config_.noise_seed ^ SplitMix(stamp_bits));
  RTCScene scene = impl_->scene;
  float* out = image.depth_m.data();

  constexpr int kRowsPerBlock = 8;
  const int blocks = (height + kRowsPerBlock - 1) / kRowsPerBlock;
  const int threads = std::min(config_.num_threads, blocks);

  RegionCut cut;
  const bool have_cut = region && MakeRegionCut(T_world_camera.translation(), *region, tnear, &cut);

  auto trace_rows = [&](int first_block) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit16 packet;
    InitPacket(origin, tnear, &packet);
    RowRays rays((width + kPacket - 1) / kPacket * kPacket);
    DirectScratch scratch;
    const Eigen::Vector3d du = R.col(0) * inv_fx;
    for (int block = first_block; block < blocks; block += threads) {
      for (int v = block * kRowsPerBlock; v < std::min(height, (block + 1) * kRowsPerBlock); ++v) {
        const Eigen::Vector3d row_dir =
            R * Eigen::Vector3d(0, (v + 0.5 - intrinsics_.cy_px) * inv_fy, 1.0);
        SetRowDirections(row_dir, du, intrinsics_.cx_px, tfar, &rays);
        if (have_cut) LimitToRegion(cut, &rays);
        if (impl_->direct && have_cut) {
          TraceRowDirect(impl_->primitives, impl_->boxes, origin, rays, v, width, tnear, &scratch,
                         out);
        } else {
          TraceRow(scene, rays, v, width, &context, &packet, out);
        }
        if (noisy) AddRowNoise(noise_seed, config_.noise_stddev_per_m2, v, width, out);
      }
    }
  };

  if (threads <= 1) {
    trace_rows(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(trace_rows, t);
    trace_rows(0);
    for (auto& th : pool) th.join();
  }
  return image;
}

double HitFraction(const DepthImage& image) {
  if (image.depth_m.empty()) return 0;
  size_t hits = 0;
  for (float z : image.depth_m) hits += std::isfinite(z) ? 1 : 0;
  return static_cast<double>(hits) / image.depth_m.size();
}

Eigen::Isometry3d PoseFromYaw(const Eigen::Vector3d& position_m, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = position_m;
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace warmstart::sensors
