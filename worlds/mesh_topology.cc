// Topology checks of triangle meshes (AnalyzeTopology, declared in worlds/triangle_mesh.h):
// index validity, degenerate triangles, boundary and non-manifold edges after welding.
#include <algorithm>
#include <numeric>
#include <utility>

#include "common/error.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::worlds {
namespace {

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

}  // namespace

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

}  // namespace warmstart::worlds
