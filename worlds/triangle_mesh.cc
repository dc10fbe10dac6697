#include "worlds/triangle_mesh.h"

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
