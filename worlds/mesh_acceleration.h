#pragma once

// The acceleration structures behind MeshSolid (worlds/triangle_mesh.h): the exact crossing test
// of an axis-aligned line with a triangle and the bins of triangles per ray axis that the inside
// test and the voxeliser scan (RayBins, mesh_ray_bins.cc), and the bounding-volume hierarchy
// distances are queried from (TriangleTree, mesh_distance_tree.cc).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "common/state.h"

namespace warmstart::worlds {

struct Triangle {
  Eigen::Vector3d a, b, c;
};

// Crossings of axis-aligned lines with triangles.
//
// The line {p + s e_axis} is projected onto the plane of the two other axes (u, v) and tested
// against the projected triangle with 2D edge functions. Ties (the line through an edge or a
// vertex) are broken by simulation of simplicity: the query point is displaced by (eps, eps^2)
// in (u, v), which no edge line contains unless the edge projects to a point. Each edge function
// is evaluated with its endpoints in lexicographic order, so the two triangles sharing an edge
// see exactly opposite values: the displaced point is on one side of the edge for both, and a
// line through a shared edge or vertex crosses a closed surface once (or grazes it: 0 or 2).

struct EdgeTest {
  int side;      // +1: left of a->b, -1: right, 0: the edge projects to a point
  double value;  // the edge function (twice the signed area of a, b, p)
};

inline EdgeTest TestEdge(double au, double av, double bu, double bv, double pu, double pv) {
  const bool swapped = bu < au || (bu == au && bv < av);
  if (swapped) {
    std::swap(au, bu);
    std::swap(av, bv);
  }
  const double value = (bu - au) * (pv - av) - (bv - av) * (pu - au);
  int side;
  if (value != 0) {
    side = value > 0 ? 1 : -1;
  } else if (bv != av) {
    side = bv > av ? -1 : 1;  // the eps term: -(bv - av) eps
  } else {
    side = bu > au ? 1 : 0;  // the eps^2 term: (bu - au) eps^2
  }
  return swapped ? EdgeTest{-side, -value} : EdgeTest{side, value};
}

// Whether the line through (pu, pv) along `axis` crosses the triangle; if so, *t_m is the
// coordinate along `axis` where it does.
inline bool LineCrossing(const Triangle& tri, int axis, double pu, double pv, double* t_m) {
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  const EdgeTest ab = TestEdge(tri.a[u], tri.a[v], tri.b[u], tri.b[v], pu, pv);
  if (ab.side == 0) return false;
  const EdgeTest bc = TestEdge(tri.b[u], tri.b[v], tri.c[u], tri.c[v], pu, pv);
  if (bc.side != ab.side) return false;
  const EdgeTest ca = TestEdge(tri.c[u], tri.c[v], tri.a[u], tri.a[v], pu, pv);
  if (ca.side != ab.side) return false;
  // Barycentric weights: the edge function opposite each vertex.
  const double sum = bc.value + ca.value + ab.value;
  const double t =
      sum == 0 ? (tri.a[axis] + tri.b[axis] + tri.c[axis]) / 3
               : (bc.value * tri.a[axis] + ca.value * tri.b[axis] + ab.value * tri.c[axis]) / sum;
  // Within the triangle's extent despite rounding, which RayBins' early exit relies on.
  *t_m = std::clamp(t, std::min({tri.a[axis], tri.b[axis], tri.c[axis]}),
                    std::max({tri.a[axis], tri.b[axis], tri.c[axis]}));
  return true;
}

// A uniform 2D grid of bins over the triangles' projections along one axis; each bin lists the
// triangles whose projected bounding box overlaps it, highest (along the axis) first.
class RayBins {
 public:
  struct Entry {
    double top_m;  // the triangle's largest coordinate along the axis
    uint32_t triangle;
  };

  RayBins() = default;
  RayBins(const std::vector<Triangle>& triangles, const AlignedBox& bounds, int axis);

  int axis() const { return axis_; }
  // The triangles a line along the axis through (pu, pv) can cross.
  std::pair<const Entry*, const Entry*> Candidates(double pu, double pv) const {
    const int64_t bin = BinU(pu) + int64_t{count_u_} * BinV(pv);
    return {entries_.data() + offsets_[bin], entries_.data() + offsets_[bin + 1]};
  }

 private:
  static constexpr double kTrianglesPerBin = 16;
  static constexpr int64_t kMaxBins = int64_t{1} << 22;

  int BinU(double pu) const { return Clamp(std::floor((pu - origin_u_) / bin_m_), count_u_); }
  int BinV(double pv) const { return Clamp(std::floor((pv - origin_v_) / bin_m_), count_v_); }
  static int Clamp(double bin, int count) {
    if (!(bin >= 0)) return 0;  // also NaN
    return bin >= count ? count - 1 : static_cast<int>(bin);
  }
  void SetBinSize(double bin_m, double extent_u, double extent_v);
  int64_t CountEntries(const std::vector<Triangle>& triangles) const;

  int axis_ = 0;
  double origin_u_ = 0, origin_v_ = 0, bin_m_ = 1;
  int count_u_ = 1, count_v_ = 1;
  std::vector<uint32_t> offsets_ = {0, 0};  // count_u_ * count_v_ + 1, into entries_
  std::vector<Entry> entries_;
};

// A bounding-volume hierarchy of axis-aligned boxes over the triangles (median splits along the
// longest axis of the centroids, so its depth is at most log2 of the triangle count).
class TriangleTree {
 public:
  TriangleTree() = default;
  explicit TriangleTree(const std::vector<Triangle>& triangles);
  // Squared distance from p to the nearest triangle, +inf without triangles.
  double NearestSquared(const Eigen::Vector3d& p) const;

 private:
  static constexpr int kLeafSize = 4;
  struct Node {
    Eigen::Vector3d min, max;
    int first = 0;  // leaf: first in leaf_triangles_; inner: the second child (the first is next)
    int count = 0;  // triangles of a leaf, 0 for inner nodes
  };
  int Build(const std::vector<Triangle>& triangles, const std::vector<Eigen::Vector3d>& centroids,
            int begin, int end);

  std::vector<Node> nodes_;
  std::vector<int> order_;                // triangle indices, each leaf's contiguous
  std::vector<Triangle> leaf_triangles_;  // the triangles in that order, for locality
};

}  // namespace warmstart::worlds
