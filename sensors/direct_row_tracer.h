#pragma once

// The depth camera's Embree-free row tracer: one image row of rays against the analytic
// primitives of a world without meshes, giving exactly what Embree's traversal gives (see
// TraceRowDirect). Also the row of rays that both tracers take.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sensors/ray_primitives.h"

namespace warmstart::sensors {

constexpr int kRaysPerPacket = 16;  // rays per Embree packet (and per culling packet here)

// One row's ray directions and far limits, padded to whole packets (the padding rays are
// invalid).
struct RowRays {
  explicit RowRays(int padded_width)
      : x(padded_width), y(padded_width), z(padded_width), tfar(padded_width) {}
  std::vector<float> x, y, z, tfar;
};

// A primitive's box in float, widened by 1 mm: a ray that hits the primitive passes through it
// whatever float rounding does to the box test.
struct FloatBox {
  float lo[3], hi[3];
};

// The boxes of `primitives`, in their order.
std::vector<FloatBox> FloatBoxes(const std::vector<Primitive>& primitives);

// Per-thread buffers of TraceRowDirect.
struct DirectScratch {
  std::vector<int> candidates;
  std::vector<float> packet_t_max;  // per packet of kRaysPerPacket rays: the largest tfar
  std::vector<float> nearest;       // per pixel: the ray's tfar, lowered by each hit
  std::vector<uint8_t> passes;      // per pixel: the ray passes through the candidate's box
};

// Row v without Embree, for worlds of primitives only: what TraceRow gives, bit for bit. Faster
// than Embree for the short rays of a TraceRegion (the map camera's: 1.8x), slower for full-range
// images (0.6x), so Render uses it only with a region. The primitives whose boxes meet the box
// around the row's rays (from the centre to their tfar) are the row's candidates; per packet of
// rays, those whose boxes meet the packet's box; per ray, those whose boxes it passes through.
// Each ray keeps the nearest FirstHit, as Embree's traversal with IntersectCallback does. Writes
// the hits of row v into `out` (a width-wide row-major image) and leaves its other pixels.
void TraceRowDirect(const std::vector<Primitive>& primitives, const std::vector<FloatBox>& boxes,
                    const Eigen::Vector3f& origin, const RowRays& rays, int v, int width,
                    float tnear, DirectScratch* s, float* out);

}  // namespace warmstart::sensors
