#include "worlds/triangle_mesh.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "common/error.h"

namespace warmstart::worlds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Loading

bool HasPolygon(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      if (mesh.mFaces[f].mNumIndices >= 3) return true;
    }
  }
  return false;
}

void AppendNodeMeshes(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                      TriangleMesh* out) {
  const aiMatrix4x4 node_to_world = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int first = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D w = node_to_world * mesh.mVertices[v];
      out->vertices.emplace_back(w.x, w.y, w.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      out->triangles.emplace_back(first + static_cast<int>(face.mIndices[0]),
                                  first + static_cast<int>(face.mIndices[1]),
                                  first + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AppendNodeMeshes(scene, *node.mChildren[c], node_to_world, out);
  }
}

// ---------------------------------------------------------------------------------------------
// Shared helpers

void CheckIndices(const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.vertices.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if ((tri.array() < 0).any() || (tri.array() >= n).any()) {
      throw InputError("triangle mesh: triangles[" + std::to_string(t) +
                       "]: expected vertex indices in [0, " + std::to_string(n) + ")");
    }
  }
}

bool IsZeroArea(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (b - a).cross(c - a).squaredNorm() == 0;
}

// For every vertex, the smallest index of a vertex with identical coordinates.
std::vector<int> WeldedIds(const std::vector<Eigen::Vector3d>& vertices) {
  std::vector<int> order(vertices.size());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int i, int j) {
    const Eigen::Vector3d& a = vertices[i];
    const Eigen::Vector3d& b = vertices[j];
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    if (a.z() != b.z()) return a.z() < b.z();
    return i < j;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> id(vertices.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const bool same_as_previous = k > 0 && vertices[order[k]] == vertices[order[k - 1]];
    id[order[k]] = same_as_previous ? id[order[k - 1]] : order[k];
  }
  return id;
}

AlignedBox VertexBounds(const std::vector<Eigen::Vector3d>& vertices) {
  AlignedBox box;
  if (vertices.empty()) return box;
  box.min = box.max = vertices.front();
  for (const Eigen::Vector3d& v : vertices) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}

struct Triangle {
  Eigen::Vector3d a, b, c;
};

// ---------------------------------------------------------------------------------------------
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

EdgeTest TestEdge(double au, double av, double bu, double bv, double pu, double pv) {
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
bool LineCrossing(const Triangle& tri, int axis, double pu, double pv, double* t_m) {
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

// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
// Cross-sections

double SegmentDistanceSquared(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).squaredNorm();
}

// The points where the plane at height z meets the triangle's edges (its vertices on the plane
// and the crossings of edges with ends strictly on either side), at most 3.
int PlaneCut(const Triangle& tri, double z, std::array<Eigen::Vector2d, 3>* points) {
  const std::array<const Eigen::Vector3d*, 3> v = {&tri.a, &tri.b, &tri.c};
  int count = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& a = *v[i];
    const Eigen::Vector3d& b = *v[(i + 1) % 3];
    if (a.z() == z) {
      (*points)[count++] = a.head<2>();
    } else if ((a.z() < z && b.z() > z) || (a.z() > z && b.z() < z)) {
      const double s = (z - a.z()) / (b.z() - a.z());
      (*points)[count++] = a.head<2>() + s * (b.head<2>() - a.head<2>());
    }
  }
  return count;
}

}  // namespace

// -----------------------------------------------------------------------------------------------

TriangleMesh LoadTriangleMesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (!((scale.array() > 0).all() && scale.allFinite())) {
    throw InputError(path + ": scale: expected 3 numbers > 0");
  }
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Keep COLLADA vertices in the file's own axes, as every other format (no Y-up conversion).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  auto cannot_read = [&] {
    return InputError(path + ": cannot read mesh (Assimp: " + importer.GetErrorString() + ")");
  };
  // Read first, post-process after: a file without polygons is told apart from a broken one
  // (post-processing fails on meshes it leaves empty).
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr || scene->mRootNode == nullptr) throw cannot_read();
  if (!HasPolygon(*scene)) throw InputError(path + ": expected at least one triangle");
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) throw cannot_read();
  TriangleMesh mesh;
  AppendNodeMeshes(*scene, *scene->mRootNode, aiMatrix4x4(), &mesh);
  if (mesh.triangles.empty()) throw InputError(path + ": expected at least one triangle");
  for (Eigen::Vector3d& v : mesh.vertices) v = v.cwiseProduct(scale);
  return mesh;
}

TriangleMesh Transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& T) {
  TriangleMesh out = mesh;
  for (Eigen::Vector3d& v : out.vertices) v = T * v;
  return out;
}

MeshTopology AnalyzeTopology(const TriangleMesh& mesh) {
  CheckIndices(mesh);
  MeshTopology topology;
  topology.triangles = mesh.triangles.size();
  const std::vector<int> id = WeldedIds(mesh.vertices);
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const bool repeated = t[0] == t[1] || t[1] == t[2] || t[2] == t[0];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    if (repeated || IsZeroArea(a, b, c)) ++topology.degenerate_triangles;
    const int w[3] = {id[t[0]], id[t[1]], id[t[2]]};
    // A triangle collapsed by welding has no proper edges; zero-area slivers keep theirs.
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
    for (int i = 0; i < 3; ++i) {
      edges.emplace_back(std::min(w[i], w[(i + 1) % 3]), std::max(w[i], w[(i + 1) % 3]));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t begin = 0; begin < edges.size();) {
    size_t end = begin + 1;
    while (end < edges.size() && edges[end] == edges[begin]) ++end;
    if (end - begin == 1) ++topology.boundary_edges;
    if (end - begin >= 3) ++topology.nonmanifold_edges;
    begin = end;
  }
  return topology;
}

// -----------------------------------------------------------------------------------------------

struct MeshSolid::Impl {
  TriangleMesh mesh;
  MeshTopology topology;
  AlignedBox bounds;
  std::vector<Triangle> triangles;  // the vertices of each triangle, copied for locality
  std::array<RayBins, 3> bins;      // per ray axis
  TriangleTree tree;
  std::vector<uint32_t> by_z_min;  // triangle indices sorted by their lowest z
  std::vector<double> z_min;       // ascending, in the order of by_z_min

  // Parity of the crossings of the ray from p along +axis.
  bool RayVote(const Eigen::Vector3d& p, int axis) const;
  // The coordinates above `above_m` where the line along `axis` through (pu, pv) crosses the
  // surface, unsorted (some at or below `above_m` may be included).
  void LineCrossings(int axis, double pu, double pv, double above_m,
                     std::vector<double>* t_m) const;
};

bool MeshSolid::Impl::RayVote(const Eigen::Vector3d& p, int axis) const {
  const double pu = p[(axis + 1) % 3];
  const double pv = p[(axis + 2) % 3];
  const auto [begin, end] = bins[axis].Candidates(pu, pv);
  bool inside = false;
  for (const RayBins::Entry* e = begin; e != end && e->top_m > p[axis]; ++e) {
    double t_m;
    if (LineCrossing(triangles[e->triangle], axis, pu, pv, &t_m) && t_m > p[axis]) {
      inside = !inside;
    }
  }
  return inside;
}

void MeshSolid::Impl::LineCrossings(int axis, double pu, double pv, double above_m,
                                    std::vector<double>* t_m) const {
  t_m->clear();
  const auto [begin, end] = bins[axis].Candidates(pu, pv);
  for (const RayBins::Entry* e = begin; e != end && e->top_m > above_m; ++e) {
    double t;
    if (LineCrossing(triangles[e->triangle], axis, pu, pv, &t)) t_m->push_back(t);
  }
}

MeshSolid::MeshSolid(TriangleMesh world_mesh) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.mesh = std::move(world_mesh);
  m.topology = AnalyzeTopology(m.mesh);  // also checks the indices
  m.bounds = VertexBounds(m.mesh.vertices);
  m.triangles.reserve(m.mesh.triangles.size());
  for (const Eigen::Vector3i& t : m.mesh.triangles) {
    m.triangles.push_back({m.mesh.vertices[t[0]], m.mesh.vertices[t[1]], m.mesh.vertices[t[2]]});
  }
  for (int axis = 0; axis < 3; ++axis) m.bins[axis] = RayBins(m.triangles, m.bounds, axis);
  m.tree = TriangleTree(m.triangles);

  m.by_z_min.resize(m.triangles.size());
  std::iota(m.by_z_min.begin(), m.by_z_min.end(), 0);
  auto low = [&](uint32_t i) {
    return std::min({m.triangles[i].a.z(), m.triangles[i].b.z(), m.triangles[i].c.z()});
  };
  std::sort(m.by_z_min.begin(), m.by_z_min.end(),
            [&](uint32_t i, uint32_t j) { return low(i) < low(j); });
  for (uint32_t i : m.by_z_min) m.z_min.push_back(low(i));
}

MeshSolid::~MeshSolid() = default;
MeshSolid::MeshSolid(MeshSolid&&) noexcept = default;
MeshSolid& MeshSolid::operator=(MeshSolid&&) noexcept = default;

const TriangleMesh& MeshSolid::mesh() const { return impl_->mesh; }
const MeshTopology& MeshSolid::topology() const { return impl_->topology; }
const AlignedBox& MeshSolid::bounds() const { return impl_->bounds; }

bool MeshSolid::Contains(const Eigen::Vector3d& p) const {
  if (!impl_->bounds.Contains(p)) return false;
  // The z and y rays have the shorter candidate lists in typical scenes; when they agree the
  // x vote cannot change the majority.
  const bool z_vote = impl_->RayVote(p, 2);
  const bool y_vote = impl_->RayVote(p, 1);
  return z_vote == y_vote ? z_vote : impl_->RayVote(p, 0);
}

double MeshSolid::SignedDistance(const Eigen::Vector3d& p) const {
  const double distance = std::sqrt(impl_->tree.NearestSquared(p));
  return Contains(p) ? -distance : distance;
}

double MeshSolid::SignedDistanceAtAltitude(const Eigen::Vector2d& xy, double z) const {
  const Impl& m = *impl_;
  if (m.triangles.empty() || !(z >= m.bounds.min.z() && z <= m.bounds.max.z())) return kInf;
  // Triangles with z_min <= z, of which those with z_max >= z meet the plane.
  const size_t end = std::upper_bound(m.z_min.begin(), m.z_min.end(), z) - m.z_min.begin();
  double best2 = kInf;
  std::array<Eigen::Vector2d, 3> points;
  for (size_t k = 0; k < end; ++k) {
    const int count = PlaneCut(m.triangles[m.by_z_min[k]], z, &points);
    if (count == 1) best2 = std::min(best2, (points[0] - xy).squaredNorm());
    if (count >= 2) best2 = std::min(best2, SegmentDistanceSquared(xy, points[0], points[1]));
    if (count == 3) {  // a horizontal triangle in the plane: its other two edges
      best2 = std::min(best2, SegmentDistanceSquared(xy, points[1], points[2]));
      best2 = std::min(best2, SegmentDistanceSquared(xy, points[2], points[0]));
    }
  }
  if (best2 == kInf) return kInf;
  const double distance = std::sqrt(best2);
  return Contains(Eigen::Vector3d(xy.x(), xy.y(), z)) ? -distance : distance;
}

namespace {

// Cell-centre coordinates of one grid axis (as GridGeometry::CellCenter computes them) and the
// range of cells whose centres lie within [min_m, max_m].
struct AxisCentres {
  std::vector<double> centre_m;
  int first_inside = 0, end_inside = 0;
};

AxisCentres CentresOnAxis(double origin_m, double resolution_m, int cells, double min_m,
                          double max_m) {
  AxisCentres axis;
  axis.centre_m.resize(cells);
  for (int i = 0; i < cells; ++i) axis.centre_m[i] = origin_m + (i + 0.5) * resolution_m;
  while (axis.first_inside < cells && !(axis.centre_m[axis.first_inside] >= min_m)) {
    ++axis.first_inside;
  }
  axis.end_inside = axis.first_inside;
  while (axis.end_inside < cells && axis.centre_m[axis.end_inside] <= max_m) ++axis.end_inside;
  return axis;
}

}  // namespace

std::vector<uint8_t> MeshSolid::Voxelise(const mapping::GridGeometry& grid,
                                         double altitude_m) const {
  grid.Validate();
  const Impl& m = *impl_;
  std::vector<uint8_t> votes(grid.num_cells(), 0);
  const bool flat = grid.is_2d();
  std::array<AxisCentres, 3> axes;
  for (int a = 0; a < 3; ++a) {
    axes[a] = CentresOnAxis(grid.origin_m[a], grid.resolution_m, grid.size_cells[a],
                            m.bounds.min[a], m.bounds.max[a]);
  }
  if (flat) {
    axes[2].centre_m = {altitude_m};
    const bool inside = altitude_m >= m.bounds.min.z() && altitude_m <= m.bounds.max.z();
    axes[2].first_inside = 0;
    axes[2].end_inside = inside ? 1 : 0;
  }
  for (const AxisCentres& axis : axes) {
    if (axis.first_inside == axis.end_inside) return votes;  // no centre inside the bounds
  }
  const int64_t stride[3] = {1, int64_t{grid.size_cells.x()},
                             int64_t{grid.size_cells.x()} * grid.size_cells.y()};

  std::vector<double> crossings;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3;
    const int v = (axis + 2) % 3;
    const AxisCentres& along = axes[axis];
    for (int iv = axes[v].first_inside; iv < axes[v].end_inside; ++iv) {
      for (int iu = axes[u].first_inside; iu < axes[u].end_inside; ++iu) {
        m.LineCrossings(axis, axes[u].centre_m[iu], axes[v].centre_m[iv],
                        along.centre_m[along.first_inside], &crossings);
        std::sort(crossings.begin(), crossings.end());
        // Walk the row upwards: the crossings beyond a centre are those after `next`.
        size_t next = 0;
        const int64_t row = iu * stride[u] + iv * stride[v];
        for (int i = along.first_inside; i < along.end_inside; ++i) {
          while (next < crossings.size() && crossings[next] <= along.centre_m[i]) ++next;
          votes[row + i * stride[axis]] += (crossings.size() - next) & 1;
        }
      }
    }
  }
  for (uint8_t& cell : votes) cell = cell >= 2 ? 1 : 0;
  return votes;
}

}  // namespace warmstart::worlds
