#include "learning/network_input.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "common/error.h"
#include "common/target_clones.h"

namespace warmstart::learning {
namespace {

// rows[x] = min(rows[x], row[x]) where row[x] is a number (a NaN pixel leaves rows[x] as it is):
// the exact minimum, so the instruction set that runs it changes nothing but the speed.
WARMSTART_TARGET_CLONES
void MinIntoRow(const float* row, int n, float* rows) {
  for (int x = 0; x < n; ++x) rows[x] = row[x] < rows[x] ? row[x] : rows[x];
}

int BlockStart(int i, int src, int dst) {
  return static_cast<int>(static_cast<int64_t>(i) * src / dst);
}

}  // namespace

std::vector<float> DownsampleDepth(const DepthImage* image, const DepthInputConfig& config) {
  const int w = config.width_px, h = config.height_px;
  const float max_range = static_cast<float>(config.max_range_m);
  std::vector<float> out(static_cast<size_t>(w) * h, max_range);
  if (image == nullptr || image->width() <= 0 || image->height() <= 0) return out;
  const int src_w = image->width(), src_h = image->height();
  const bool use_min = config.reduction == "min";
  // Branch-free: NaN and +inf fail `d < max` and become max; negatives (and -inf) become 0.
  auto clean = [max_range](float d) {
    d = d < max_range ? d : max_range;
    return d > 0.0f ? d : 0.0f;
  };
  std::vector<int> u0(w), u1(w);
  for (int u = 0; u < w; ++u) {
    u0[u] = BlockStart(u, src_w, w);
    u1[u] = std::max(u0[u] + 1, BlockStart(u + 1, src_w, w));
  }
  // Per output row: first reduce the block's source rows element-wise into one source-width
  // row, then each block of columns of that row. The minimum is taken over the raw depths,
  // starting from max range, and clamped at 0 at the end: the same as the minimum of the
  // cleaned depths, since clamping commutes with the minimum and NaN never wins it.
  std::vector<float> rows(src_w);
  for (int v = 0; v < h; ++v) {
    const int v0 = BlockStart(v, src_h, h);
    const int v1 = std::max(v0 + 1, BlockStart(v + 1, src_h, h));
    const float* block = image->depth_m.data() + static_cast<size_t>(v0) * src_w;
    float* dst = out.data() + static_cast<size_t>(v) * w;
    if (use_min) {
      std::fill(rows.begin(), rows.end(), max_range);
      for (int y = v0; y < v1; ++y) {
        MinIntoRow(block + static_cast<size_t>(y - v0) * src_w, src_w, rows.data());
      }
      for (int u = 0; u < w; ++u) {
        float a = rows[u0[u]];
        for (int x = u0[u] + 1; x < u1[u]; ++x) a = rows[x] < a ? rows[x] : a;
        dst[u] = a > 0.0f ? a : 0.0f;
      }
      continue;
    }
    for (int x = 0; x < src_w; ++x) rows[x] = clean(block[x]);
    for (int y = v0 + 1; y < v1; ++y) {
      const float* row = block + static_cast<size_t>(y - v0) * src_w;
      for (int x = 0; x < src_w; ++x) rows[x] += clean(row[x]);
    }
    for (int u = 0; u < w; ++u) {
      float a = rows[u0[u]];
      for (int x = u0[u] + 1; x < u1[u]; ++x) a += rows[x];
      dst[u] = a / static_cast<float>((v1 - v0) * (u1[u] - u0[u]));
    }
  }
  return out;
}

Eigen::Isometry3d BodyFrameOfPlanningStart(const Observation& obs) {
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = obs.T_world_body.linear();
  frame.translation() = obs.start.position;
  return frame;
}

InertialVector24 InertialVector(const Observation& obs) {
  const Eigen::Matrix3d rotation = obs.T_world_body.linear();
  const Eigen::Matrix3d to_body = rotation.transpose();
  const Eigen::Vector3d p0 = obs.start.position;
  InertialVector24 x;
  x.segment<3>(0) = obs.body_velocity;
  for (int r = 0; r < 3; ++r) x.segment<3>(3 + 3 * r) = rotation.row(r).transpose();
  x.segment<3>(12) = to_body * (obs.start.position - p0);
  x.segment<3>(15) = to_body * obs.start.velocity;
  x.segment<3>(18) = to_body * (obs.target.position - p0);
  x.segment<3>(21) = to_body * obs.target.velocity;
  return x;
}

Eigen::MatrixXd WaypointsToBody(const Observation& obs, const Eigen::MatrixXd& world) {
  const int d = static_cast<int>(world.rows());
  if (d != 2 && d != 3) throw InputError("WaypointsToBody: 2 or 3 rows expected");
  const Eigen::Isometry3d frame = BodyFrameOfPlanningStart(obs);
  Eigen::MatrixXd body(d, world.cols());
  for (int i = 0; i < world.cols(); ++i) {
    Eigen::Vector3d p = obs.start.position;
    p.head(d) = world.col(i);
    body.col(i) = (frame.inverse() * p).head(d);
  }
  return body;
}

Eigen::MatrixXd WaypointsToWorld(const Observation& obs, const Eigen::MatrixXd& body) {
  const int d = static_cast<int>(body.rows());
  if (d != 2 && d != 3) throw InputError("WaypointsToWorld: 2 or 3 rows expected");
  const Eigen::Isometry3d frame = BodyFrameOfPlanningStart(obs);
  const Eigen::Matrix3d& r = frame.linear();
  Eigen::MatrixXd world(d, body.cols());
  for (int i = 0; i < body.cols(); ++i) {
    Eigen::Vector3d q;
    q.head(d) = body.col(i);
    if (d == 2) {
      // The z_B that puts the world point on the plane z = start altitude.
      q.z() = std::abs(r(2, 2)) > 1e-6 ? -(r(2, 0) * q.x() + r(2, 1) * q.y()) / r(2, 2) : 0.0;
    }
    world.col(i) = (frame * q).head(d);
  }
  return world;
}

}  // namespace warmstart::learning
