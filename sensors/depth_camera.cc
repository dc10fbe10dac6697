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
#include "common/math_constants.h"
#include "common/random.h"
#include "common/target_clones.h"
#include "sensors/direct_row_tracer.h"
#include "sensors/ray_primitives.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::sensors {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

double Unit(std::mt19937_64& rng) {  // (0, 1]
  return (static_cast<double>(rng() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

// Sets what every ray of the packet shares; per ray only the direction, tfar and the hit ids
// change.
void InitPacket(const Eigen::Vector3f& origin, float tnear, RTCRayHit16* packet) {
  for (int i = 0; i < kRaysPerPacket; ++i) {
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
  alignas(64) int valid[kRaysPerPacket];
  for (int u0 = 0; u0 < width; u0 += kRaysPerPacket) {
    for (int i = 0; i < kRaysPerPacket; ++i) {
      valid[i] = u0 + i < width ? -1 : 0;
      packet->ray.dir_x[i] = rays.x[u0 + i];
      packet->ray.dir_y[i] = rays.y[u0 + i];
      packet->ray.dir_z[i] = rays.z[u0 + i];
      packet->ray.tfar[i] = rays.tfar[u0 + i];
      packet->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packet->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene, context, packet);
    for (int i = 0; i < kRaysPerPacket && u0 + i < width; ++i) {
      if (packet->hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
        out[static_cast<size_t>(v) * width + u0 + i] = packet->ray.tfar[i];
      }
    }
  }
}

// Depth noise on row v of `out`, from a stream of its own.
void AddRowNoise(uint64_t noise_seed, double stddev_per_m2, int v, int width, float* out) {
  std::mt19937_64 rng(noise_seed ^ SplitMix64(static_cast<uint64_t>(v)));
  for (int u = 0; u < width; ++u) {
    float& z = out[static_cast<size_t>(v) * width + u];
    // Box-Muller; draw for every pixel so the stream does not depend on the scene.
    double g = std::sqrt(-2.0 * std::log(Unit(rng))) * std::cos(2.0 * kPi * Unit(rng));
    if (std::isfinite(z)) z += static_cast<float>(stddev_per_m2 * z * z * g);
  }
}

// The seed of one Render call's noise: f(noise_seed, stamp_s).
uint64_t NoiseSeedOf(uint64_t noise_seed, double stamp_s) {
  uint64_t stamp_bits = 0;
  static_assert(sizeof(stamp_bits) == sizeof(stamp_s));
  std::memcpy(&stamp_bits, &stamp_s, sizeof(stamp_bits));
  return SplitMix64(noise_seed ^ SplitMix64(stamp_bits));
}

// work(0) .. work(threads - 1), work(0) on the calling thread, the others each on a thread of
// its own.
template <class Work>
void RunOnThreads(int threads, const Work& work) {
  if (threads <= 1) {
    work(0);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
}

}  // namespace

void CameraConfig::Validate() const {
  auto fail = [](const std::string& key, const std::string& expected, double got) {
    throw InputError("camera config: " + key + ": expected " + expected + ", got " +
                     std::to_string(got));
  };
  if (width_px <= 0) fail("width_px", "an integer > 0", width_px);
  if (height_px <= 0) fail("height_px", "an integer > 0", height_px);
  if (!(horizontal_fov_deg > 0 && horizontal_fov_deg < 180)) {
    fail("horizontal_fov_deg", "a number in (0, 180)", horizontal_fov_deg);
  }
  if (!(vertical_fov_deg > 0 && vertical_fov_deg < 180)) {
    fail("vertical_fov_deg", "a number in (0, 180)", vertical_fov_deg);
  }
  if (!(min_range_m >= 0)) fail("min_range_m", "a number >= 0", min_range_m);
  if (!(max_range_m > min_range_m) || !std::isfinite(max_range_m)) {
    fail("max_range_m", "a finite number > min_range_m", max_range_m);
  }
  if (!(noise_stddev_per_m2 >= 0)) {
    fail("noise_stddev_per_m2", "a number >= 0", noise_stddev_per_m2);
  }
  if (num_threads < 1) fail("num_threads", "an integer >= 1", num_threads);
}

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
  config_.Validate();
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
  const uint64_t noise_seed = NoiseSeedOf(config_.noise_seed, stamp_s);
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
    RowRays rays((width + kRaysPerPacket - 1) / kRaysPerPacket * kRaysPerPacket);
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

  RunOnThreads(threads, trace_rows);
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
