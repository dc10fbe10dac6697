#include "worlds/world_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <variant>

#include "common/math_constants.h"

namespace warmstart::worlds {
namespace {

constexpr double kSizeTolerance = 1e-9;  // m

// Cells of at most `step` over [lo, hi]: at least one.
int CellCount(double lo, double hi, double step) {
  return std::max(1, static_cast<int>(std::ceil((hi - lo) / step - 1e-9)));
}

// An angle in [-pi/2, pi/2).
double WrapHalfTurn(double angle_rad) {
  double r = std::fmod(angle_rad + 0.5 * kPi, kPi);
  if (r < 0) r += kPi;
  return r - 0.5 * kPi;
}

ObstacleMatch MatchOf(const World& a, int index_a, const World& b, int index_b) {
  const Obstacle& oa = a.obstacles[index_a];
  const Obstacle& ob = b.obstacles[index_b];
  ObstacleMatch m;
  m.index_a = index_a;
  m.index_b = index_b;
  m.displacement_m = (ReferencePoint(oa) - ReferencePoint(ob)).norm();
  const std::vector<double> da = Dimensions(oa), db = Dimensions(ob);
  for (size_t k = 0; k < da.size(); ++k) {
    if (std::abs(da[k] - db[k]) > kSizeTolerance) m.size_changed = true;
  }
  const auto* ba = std::get_if<BoxObstacle>(&oa);
  const auto* bb = std::get_if<BoxObstacle>(&ob);
  if (ba && bb) m.yaw_change_rad = WrapHalfTurn(bb->yaw_rad - ba->yaw_rad);
  return m;
}

}  // namespace

WorldStats ComputeWorldStats(const World& world, double grid_step_m) {
  if (!(grid_step_m > 0)) throw std::invalid_argument("ComputeWorldStats: grid_step_m <= 0");
  WorldStats s;
  s.obstacle_count = static_cast<int>(world.obstacles.size());
  s.bounds = world.bounds;
  for (const auto& o : world.obstacles) {
    ++s.obstacles_by_type[TypeName(o)];
    const AlignedBox b = BoundingBox(o);
    if (!s.obstacle_extent) {
      s.obstacle_extent = b;
    } else {
      s.obstacle_extent->min = s.obstacle_extent->min.cwiseMin(b.min);
      s.obstacle_extent->max = s.obstacle_extent->max.cwiseMax(b.max);
    }
  }
  s.altitude_m = world.start.z();
  s.grid_step_m = grid_step_m;
  const Eigen::Vector3d& lo = world.bounds.min;
  const Eigen::Vector3d& hi = world.bounds.max;
  s.grid_cells_x = CellCount(lo.x(), hi.x(), grid_step_m);
  s.grid_cells_y = CellCount(lo.y(), hi.y(), grid_step_m);
  const double dx = (hi.x() - lo.x()) / s.grid_cells_x;
  const double dy = (hi.y() - lo.y()) / s.grid_cells_y;

  // Only obstacles that reach the plane can cover a sample, and only inside their bounding box.
  std::vector<const Obstacle*> cutting;
  std::vector<AlignedBox> boxes;
  for (const auto& o : world.obstacles) {
    const AlignedBox b = BoundingBox(o);
    if (b.min.z() <= s.altitude_m && s.altitude_m <= b.max.z()) {
      cutting.push_back(&o);
      boxes.push_back(b);
    }
  }
  for (int i = 0; i < s.grid_cells_x; ++i) {
    for (int j = 0; j < s.grid_cells_y; ++j) {
      const Eigen::Vector2d xy(lo.x() + (i + 0.5) * dx, lo.y() + (j + 0.5) * dy);
      bool free = true;
      for (size_t k = 0; k < cutting.size() && free; ++k) {
        const AlignedBox& b = boxes[k];
        if (xy.x() < b.min.x() || xy.x() > b.max.x() || xy.y() < b.min.y() || xy.y() > b.max.y()) {
          continue;
        }
        free = !ContainsPoint(*cutting[k], Eigen::Vector3d(xy.x(), xy.y(), s.altitude_m));
      }
      ++s.samples;
      if (free) ++s.free_samples;
    }
  }
  s.free_fraction = static_cast<double>(s.free_samples) / static_cast<double>(s.samples);
  return s;
}

Eigen::Vector3d ReferencePoint(const Obstacle& obstacle) {
  if (const auto* t = std::get_if<TreeObstacle>(&obstacle)) return t->base;
  if (const auto* b = std::get_if<BoxObstacle>(&obstacle)) return b->center;
  if (const auto* c = std::get_if<CylinderObstacle>(&obstacle)) return c->center;
  if (const auto* m = std::get_if<MeshObstacle>(&obstacle)) return m->position;
  return std::get<SphereObstacle>(obstacle).center;
}

std::vector<double> Dimensions(const Obstacle& obstacle) {
  if (const auto* b = std::get_if<BoxObstacle>(&obstacle)) {
    return {b->size.x(), b->size.y(), b->size.z()};
  }
  if (const auto* c = std::get_if<CylinderObstacle>(&obstacle)) return {c->radius, c->height};
  if (const auto* t = std::get_if<TreeObstacle>(&obstacle)) {
    return {t->trunk_radius, t->height, t->crown_radius};
  }
  if (const auto* m = std::get_if<MeshObstacle>(&obstacle)) {
    return {m->scale.x(), m->scale.y(), m->scale.z()};
  }
  return {std::get<SphereObstacle>(obstacle).radius};
}

WorldDiff DiffWorlds(const World& a, const World& b) {
  WorldDiff diff;
  const int na = static_cast<int>(a.obstacles.size());
  const int nb = static_cast<int>(b.obstacles.size());
  diff.matched_by_order = na == nb;
  for (int i = 0; i < na && diff.matched_by_order; ++i) {
    diff.matched_by_order = a.obstacles[i].index() == b.obstacles[i].index();
  }
  if (diff.matched_by_order) {
    for (int i = 0; i < na; ++i) diff.matches.push_back(MatchOf(a, i, b, i));
  } else {
    // Every same-type pair, closest first (ties by index); a pair is taken when both are free.
    std::vector<std::tuple<double, int, int>> pairs;
    for (int i = 0; i < na; ++i) {
      for (int j = 0; j < nb; ++j) {
        if (a.obstacles[i].index() != b.obstacles[j].index()) continue;
        pairs.emplace_back((ReferencePoint(a.obstacles[i]) - ReferencePoint(b.obstacles[j])).norm(),
                           i, j);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<bool> used_a(na, false), used_b(nb, false);
    for (const auto& [distance, i, j] : pairs) {
      if (used_a[i] || used_b[j]) continue;
      used_a[i] = used_b[j] = true;
      diff.matches.push_back(MatchOf(a, i, b, j));
    }
    std::sort(diff.matches.begin(), diff.matches.end(),
              [](const ObstacleMatch& x, const ObstacleMatch& y) { return x.index_a < y.index_a; });
    for (int i = 0; i < na; ++i) {
      if (!used_a[i]) diff.unmatched_a.push_back(i);
    }
    for (int j = 0; j < nb; ++j) {
      if (!used_b[j]) diff.unmatched_b.push_back(j);
    }
  }
  for (size_t k = 0; k < diff.matches.size(); ++k) {
    if (diff.largest_displacement < 0 ||
        diff.matches[k].displacement_m > diff.matches[diff.largest_displacement].displacement_m) {
      diff.largest_displacement = static_cast<int>(k);
    }
  }
  return diff;
}

}  // namespace warmstart::worlds
