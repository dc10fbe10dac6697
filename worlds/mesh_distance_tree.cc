// TriangleTree: point-to-mesh distances through a bounding-volume hierarchy
// (worlds/mesh_acceleration.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "worlds/mesh_acceleration.h"

namespace warmstart::worlds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Point-triangle distance

// The point of triangle abc closest to p (Ericson, Real-Time Collision Detection, 5.1.5): find
// the Voronoi region of p among the vertices, edges and face.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Triangle& tri) {
  const Eigen::Vector3d& a = tri.a;
  const Eigen::Vector3d& b = tri.b;
  const Eigen::Vector3d& c = tri.c;
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;

  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));

  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }

  const double denominator = va + vb + vc;
  if (!(denominator > 0)) {
    // A degenerate (collinear) triangle whose regions above missed p: use its edges.
    auto on_segment = [&p](const Eigen::Vector3d& s, const Eigen::Vector3d& e) {
      const Eigen::Vector3d d = e - s;
      const double len2 = d.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - s).dot(d) / len2, 0.0, 1.0) : 0.0;
      return Eigen::Vector3d(s + t * d);
    };
    Eigen::Vector3d best = on_segment(a, b);
    for (const Eigen::Vector3d& q : {on_segment(b, c), on_segment(c, a)}) {
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    }
    return best;
  }
  const double v = vb / denominator;
  const double w = vc / denominator;
  return a + ab * v + ac * w;
}

double BoxDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& min,
                          const Eigen::Vector3d& max) {
  return (min - p).cwiseMax(p - max).cwiseMax(0.0).squaredNorm();
}

}  // namespace

TriangleTree::TriangleTree(const std::vector<Triangle>& triangles) {
  if (triangles.empty()) return;
  std::vector<Eigen::Vector3d> centroids(triangles.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    centroids[i] = (triangles[i].a + triangles[i].b + triangles[i].c) / 3;
  }
  order_.resize(triangles.size());
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * triangles.size() / kLeafSize + 2);
  Build(triangles, centroids, 0, static_cast<int>(triangles.size()));
  leaf_triangles_.reserve(triangles.size());
  for (int i : order_) leaf_triangles_.push_back(triangles[i]);
}

int TriangleTree::Build(const std::vector<Triangle>& triangles,
                        const std::vector<Eigen::Vector3d>& centroids, int begin, int end) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.min = node.max = triangles[order_[begin]].a;
  Eigen::Vector3d centroid_min = centroids[order_[begin]];
  Eigen::Vector3d centroid_max = centroid_min;
  for (int i = begin; i < end; ++i) {
    const Triangle& t = triangles[order_[i]];
    node.min = node.min.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
    node.max = node.max.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
    centroid_min = centroid_min.cwiseMin(centroids[order_[i]]);
    centroid_max = centroid_max.cwiseMax(centroids[order_[i]]);
  }
  if (end - begin <= kLeafSize) {
    node.first = begin;
    node.count = end - begin;
    nodes_[index] = node;
    return index;
  }
  int axis;
  (centroid_max - centroid_min).maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](int i, int j) { return centroids[i][axis] < centroids[j][axis]; });
  Build(triangles, centroids, begin, middle);
  node.first = Build(triangles, centroids, middle, end);
  nodes_[index] = node;
  return index;
}

double TriangleTree::NearestSquared(const Eigen::Vector3d& p) const {
  double best = kInf;
  if (nodes_.empty()) return best;
  // Nearer child first; the farther one waits on the stack with its box distance. The stack
  // holds at most one entry per level.
  std::array<std::pair<int, double>, 64> stack;
  int size = 0;
  int node = 0;
  while (true) {
    const Node& n = nodes_[node];
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        best = std::min(best, (ClosestPointOnTriangle(p, leaf_triangles_[i]) - p).squaredNorm());
      }
    } else {
      int near = node + 1;
      int far = n.first;
      double near_d2 = BoxDistanceSquared(p, nodes_[near].min, nodes_[near].max);
      double far_d2 = BoxDistanceSquared(p, nodes_[far].min, nodes_[far].max);
      if (far_d2 < near_d2) {
        std::swap(near, far);
        std::swap(near_d2, far_d2);
      }
      if (near_d2 < best) {
        if (far_d2 < best) stack[size++] = {far, far_d2};
        node = near;
        continue;
      }
    }
    // Pop the next box that can still hold a nearer triangle.
    while (size > 0 && stack[size - 1].second >= best) --size;
    if (size == 0) break;
    node = stack[--size].first;
  }
  return best;
}

}  // namespace warmstart::worlds
