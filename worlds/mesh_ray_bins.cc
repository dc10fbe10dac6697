// RayBins: the triangles binned by their projections along one axis (worlds/mesh_acceleration.h).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "worlds/mesh_acceleration.h"

namespace warmstart::worlds {

void RayBins::SetBinSize(double bin_m, double extent_u, double extent_v) {
  bin_m_ = bin_m;
  count_u_ = std::max(1, static_cast<int>(std::ceil(extent_u / bin_m)));
  count_v_ = std::max(1, static_cast<int>(std::ceil(extent_v / bin_m)));
}

int64_t RayBins::CountEntries(const std::vector<Triangle>& triangles) const {
  const int u = (axis_ + 1) % 3;
  const int v = (axis_ + 2) % 3;
  int64_t entries = 0;
  for (const Triangle& t : triangles) {
    const int u0 = BinU(std::min({t.a[u], t.b[u], t.c[u]}));
    const int u1 = BinU(std::max({t.a[u], t.b[u], t.c[u]}));
    const int v0 = BinV(std::min({t.a[v], t.b[v], t.c[v]}));
    const int v1 = BinV(std::max({t.a[v], t.b[v], t.c[v]}));
    entries += int64_t{u1 - u0 + 1} * (v1 - v0 + 1);
  }
  return entries;
}

RayBins::RayBins(const std::vector<Triangle>& triangles, const AlignedBox& bounds, int axis)
    : axis_(axis) {
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  origin_u_ = bounds.min[u];
  origin_v_ = bounds.min[v];
  const double extent_u = bounds.max[u] - bounds.min[u];
  const double extent_v = bounds.max[v] - bounds.min[v];
  const double n = static_cast<double>(triangles.size());
  const double target_bins = std::clamp(n / kTrianglesPerBin, 1.0, double(kMaxBins));
  // A flat extent counts as a thousandth of the other so that the bin size stays finite.
  const double area =
      std::max(extent_u, 1e-3 * extent_v + 1e-12) * std::max(extent_v, 1e-3 * extent_u + 1e-12);
  SetBinSize(std::sqrt(area / target_bins), extent_u, extent_v);
  // Triangles larger than a bin are listed in every bin they overlap: grow the bins until the
  // lists stay within a few times the triangle count.
  while (int64_t{count_u_} * count_v_ > kMaxBins ||
         CountEntries(triangles) > 8 * int64_t(triangles.size()) + 1024) {
    SetBinSize(bin_m_ * 1.5, extent_u, extent_v);
  }

  const int64_t bins = int64_t{count_u_} * count_v_;
  offsets_.assign(bins + 1, 0);
  auto for_each_bin = [&](const Triangle& t, auto&& visit) {
    const int u0 = BinU(std::min({t.a[u], t.b[u], t.c[u]}));
    const int u1 = BinU(std::max({t.a[u], t.b[u], t.c[u]}));
    const int v0 = BinV(std::min({t.a[v], t.b[v], t.c[v]}));
    const int v1 = BinV(std::max({t.a[v], t.b[v], t.c[v]}));
    for (int bv = v0; bv <= v1; ++bv) {
      for (int bu = u0; bu <= u1; ++bu) visit(bu + int64_t{count_u_} * bv);
    }
  };
  for (const Triangle& t : triangles) for_each_bin(t, [&](int64_t bin) { ++offsets_[bin + 1]; });
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  entries_.resize(offsets_.back());
  std::vector<uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (uint32_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    const double top_m = std::max({t.a[axis], t.b[axis], t.c[axis]});
    for_each_bin(t, [&](int64_t bin) { entries_[fill[bin]++] = {top_m, i}; });
  }
  for (int64_t bin = 0; bin < bins; ++bin) {
    std::sort(entries_.begin() + offsets_[bin], entries_.begin() + offsets_[bin + 1],
              [](const Entry& a, const Entry& b) { return a.top_m > b.top_m; });
  }
}

}  // namespace warmstart::worlds
