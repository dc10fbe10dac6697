#include "sensors/direct_row_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace warmstart::sensors {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPrimitiveBoxPadM = 1e-3;  // FloatBox's widening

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

}  // namespace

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

void TraceRowDirect(const std::vector<Primitive>& primitives, const std::vector<FloatBox>& boxes,
                    const Eigen::Vector3f& origin, const RowRays& rays, int v, int width,
                    float tnear, DirectScratch* s, float* out) {
  const int packets = (width + kRaysPerPacket - 1) / kRaysPerPacket;
  s->packet_t_max.resize(packets);
  for (int k = 0; k < packets; ++k) {  // the padding rays' tfar is like the others'
    const float* tfar = rays.tfar.data() + k * kRaysPerPacket;
    float t_max = tfar[0];
    for (int i = 1; i < kRaysPerPacket; ++i) t_max = tfar[i] > t_max ? tfar[i] : t_max;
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
  for (int u0 = 0; u0 < width; u0 += kRaysPerPacket) {
    const int n = std::min(kRaysPerPacket, width - u0);
    RayBox(origin, rays, u0, u0 + n - 1, s->packet_t_max[u0 / kRaysPerPacket], lo, hi);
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

}  // namespace warmstart::sensors
