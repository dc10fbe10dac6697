#include "initializers/astar_initializer.h"

#include <cmath>
#include <limits>
#include <queue>

#include "planning/guess_shapes.h"
#include "planning/initializer_info.h"

namespace warmstart {

namespace {

// The search grid: cells of size resolution over a box; index = x + nx (y + ny z).
struct Grid {
  Eigen::Vector3d origin;
  double resolution;
  Eigen::Vector3i size;
  double altitude;  // z of every cell centre for 2D
  int dim;

  int Count() const { return size.x() * size.y() * size.z(); }
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) {
      c(a) = std::clamp(static_cast<int>(std::floor((p(a) - origin(a)) / resolution)), 0,
                        size(a) - 1);
    }
    return c;
  }
  int Index(const Eigen::Vector3i& c) const { return c.x() + size.x() * (c.y() + size.y() * c.z()); }
  Eigen::Vector3i Cell(int index) const {
    return Eigen::Vector3i(index % size.x(), (index / size.x()) % size.y(),
                           index / (size.x() * size.y()));
  }
  Eigen::Vector3d Centre(int index) const {
    Eigen::Vector3d p = origin + (Cell(index).cast<double>().array() + 0.5).matrix() * resolution;
    if (dim == 2) p.z() = altitude;
    return p;
  }
};

// The grid over the start-target box grown by margin_m, cut to the map's bounds but always
// holding start and target; a single layer at the start's altitude in 2D.
Grid SearchGrid(const MapView& map, const Eigen::Vector3d& start, const Eigen::Vector3d& target,
                const AstarConfig& config, int dim) {
  Grid grid;
  grid.dim = dim;
  grid.resolution = config.resolution_m;
  grid.altitude = start.z();
  const AlignedBox bounds = map.bounds();
  Eigen::Vector3d lo = start.cwiseMin(target).array() - config.margin_m;
  Eigen::Vector3d hi = start.cwiseMax(target).array() + config.margin_m;
  lo = lo.cwiseMax(bounds.min).cwiseMin(start.cwiseMin(target));  // keep start/target inside
  hi = hi.cwiseMin(bounds.max).cwiseMax(start.cwiseMax(target));
  grid.origin = lo;
  for (int a = 0; a < 3; ++a) {
    grid.size(a) = std::max(1, static_cast<int>(std::ceil((hi(a) - lo(a)) / grid.resolution)));
  }
  if (dim == 2) grid.size.z() = 1;
  return grid;
}

// Neighbour offsets: 8 in 2D, 26 in 3D.
std::vector<Eigen::Vector3i> NeighbourOffsets(int dim) {
  std::vector<Eigen::Vector3i> offsets;
  for (int dz = (dim == 3 ? -1 : 0); dz <= (dim == 3 ? 1 : 0); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) offsets.emplace_back(dx, dy, dz);
  return offsets;
}

// The A* bookkeeping per cell of `grid`. Cells nearer than `clearance` to an obstacle are
// blocked; the map is asked when a cell is first reached.
struct GridSearch {
  GridSearch(const Grid& grid, const MapView& map, double clearance)
      : grid(grid),
        map(map),
        clearance(clearance),
        blocked(grid.Count(), -1),
        cost(grid.Count(), std::numeric_limits<double>::infinity()),
        parent(grid.Count(), -1),
        closed(grid.Count(), 0) {}

  bool IsBlocked(int index) {
    if (blocked[index] < 0) blocked[index] = map.Distance(grid.Centre(index), nullptr) < clearance;
    return blocked[index] == 1;
  }

  const Grid& grid;
  const MapView& map;
  const double clearance;
  std::vector<int8_t> blocked;  // -1 not yet asked, 0 free, 1 blocked
  std::vector<double> cost;
  std::vector<int> parent;
  std::vector<char> closed;
};

// A* from start_index to goal_index with the Euclidean heuristic; fills the search's costs and
// parents. kOk when it reaches the goal, kTimeout past the deadline (asked every 256
// expansions), else kNoPath (no open cell left, or max_expansions reached).
InitStatus Search(int start_index, int goal_index, int max_expansions, const Deadline& deadline,
                  GridSearch* search, int* expanded_nodes) {
  const Grid& grid = search->grid;
  const std::vector<Eigen::Vector3i> offsets = NeighbourOffsets(grid.dim);
  const Eigen::Vector3d goal_centre = grid.Centre(goal_index);
  std::vector<double>& cost = search->cost;
  std::vector<int>& parent = search->parent;
  std::vector<char>& closed = search->closed;
  using Entry = std::pair<double, int>;  // (f, index)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[start_index] = 0;
  open.emplace((grid.Centre(start_index) - goal_centre).norm(), start_index);
  search->blocked[start_index] = 0;
  search->blocked[goal_index] = 0;

  while (!open.empty()) {
    const int current = open.top().second;
    open.pop();
    if (closed[current]) continue;
    closed[current] = 1;
    ++*expanded_nodes;
    if (current == goal_index) return InitStatus::kOk;
    if ((*expanded_nodes & 255) == 0 && deadline.expired()) return InitStatus::kTimeout;
    if (*expanded_nodes >= max_expansions) break;
    const Eigen::Vector3i cell = grid.Cell(current);
    for (const auto& offset : offsets) {
      const Eigen::Vector3i next = cell + offset;
      if ((next.array() < 0).any() || (next.array() >= grid.size.array()).any()) continue;
      const int index = grid.Index(next);
      if (closed[index] || search->IsBlocked(index)) continue;
      const double step = offset.cast<double>().norm() * grid.resolution;
      const double g = cost[current] + step;
      if (g < cost[index]) {
        cost[index] = g;
        parent[index] = current;
        open.emplace(g + (grid.Centre(index) - goal_centre).norm(), index);
      }
    }
  }
  return InitStatus::kNoPath;
}

// Start, the cell centres between (back from the goal along `parent`), target; as D x N.
Eigen::MatrixXd GridPathPoints(const Grid& grid, const std::vector<int>& parent, int start_index,
                               int goal_index, const Eigen::Vector3d& start,
                               const Eigen::Vector3d& target) {
  std::vector<Eigen::Vector3d> path;
  for (int index = parent[goal_index]; index >= 0 && index != start_index; index = parent[index]) {
    path.push_back(grid.Centre(index));
  }
  path.push_back(start);
  std::reverse(path.begin(), path.end());
  path.push_back(target);

  Eigen::MatrixXd points(grid.dim, path.size());
  for (size_t k = 0; k < path.size(); ++k) points.col(k) = path[k].head(grid.dim);
  return points;
}

}  // namespace

AstarInitializer::PathResult AstarInitializer::FindPath(const Observation& obs,
                                                        const Deadline& deadline) const {
  PathResult out;
  const MapView& map = *obs.map;
  const int dim = obs.dimension;
  Eigen::Vector3d start = obs.start.position, target = obs.target.position;
  if (dim == 2) target.z() = start.z();
  const Grid grid = SearchGrid(map, start, target, config_, dim);

  const double start_clearance = map.Distance(start, nullptr);
  const double target_clearance = map.Distance(target, nullptr);
  const double clearance =
      std::min({config_.clearance_m, start_clearance - 1e-3, target_clearance - 1e-3});
  out.clearance_used_m = clearance;

  GridSearch search(grid, map, clearance);
  const int start_index = grid.Index(grid.CellOf(start));
  const int goal_index = grid.Index(grid.CellOf(target));
  out.status = Search(start_index, goal_index, config_.max_expansions, deadline, &search,
                      &out.expanded_nodes);
  if (out.status != InitStatus::kOk) return out;
  out.grid_length_m = search.cost[goal_index];

  out.points = GridPathPoints(grid, search.parent, start_index, goal_index, start, target);
  if (config_.shortcut) {
    out.points = ShortcutPolyline(
        out.points,
        [&](const Eigen::VectorXd& p) {
          Eigen::Vector3d q = start;
          q.head(dim) = p;
          return map.Distance(q, nullptr) >= clearance;
        },
        0.5 * grid.resolution);
  }
  return out;
}

InitResult AstarInitializer::Initialize(const Observation& obs, const Deadline& deadline) const {
  const PathResult path = FindPath(obs, deadline);
  InitResult result;
  result.status = path.status;
  result.metrics["expanded_nodes"] = path.expanded_nodes;
  result.metrics["clearance_used_m"] = path.clearance_used_m;
  if (path.status != InitStatus::kOk) {
    result.message = path.status == InitStatus::kTimeout ? "A* ran out of time"
                                                         : "A* found no path to the target";
    return result;
  }
  const double length = PolylineLength(path.points);
  result.metrics["path_length_m"] = length;
  InitialGuess guess;
  guess.waypoints = WaypointsAlongPolyline(path.points, obs.piece_count);
  guess.durations_s =
      ClampDurations(obs, BaselineDurations(obs.piece_count, length / obs.max_speed_mps));
  result.candidates.push_back(std::move(guess));
  return result;
}

InitializerInfo AstarInitializerInfo() {
  return MakeInitializerInfo<AstarConfig, AstarInitializer>(
      "astar", "Paper Geo: A* on the map, line-of-sight shortcut, waypoints by arc length");
}

}  // namespace warmstart
