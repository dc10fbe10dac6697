#pragma once

// Euclidean signed distance fields over regular 2D and 3D grids.
//
// Grid convention: cell (i, j, k) has its centre at origin_m + (i + 0.5, j + 0.5, k + 0.5) *
// resolution_m and covers [origin + (i, j, k) * res, origin + (i + 1, j + 1, k + 1) * res).
// Cells are stored x fastest: index = i + nx * (j + ny * k). A grid with size_cells.z() == 1 is
// a 2D grid: the z coordinate of every query is ignored.
//
// Signed-distance convention (exact at cell centres, checked against brute force in the tests):
//   obstacle cell c:  d(c) = -(min over non-obstacle cells f of |centre(c) - centre(f)|) + shift
//   other cell c:     d(c) =  (min over obstacle cells o of |centre(c) - centre(o)|) - shift
// where shift = 0.5 * resolution_m when EsdfOptions::half_cell_shift is set (the zero level then
// lies on the boundary between an obstacle cell and its free neighbour), else 0 (the default:
// the free neighbour of an obstacle is at +resolution_m, the obstacle cell at -resolution_m).
// Magnitudes are capped at min(EsdfOptions::max_distance_m, grid diagonal length); a grid
// without any obstacle cell therefore reads +cap everywhere, one without free cells -cap.
// Each value is computed as float(sqrt(double(squared cell distance)) * resolution_m) (then
// shifted and capped in double and converted to float once), so callers can reproduce it.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/map_view.h"
#include "common/state.h"

namespace warmstart::mapping {

struct GridGeometry {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();     // min corner of cell (0, 0, 0), world
  double resolution_m = 0.1;                              // edge length of one cell
  Eigen::Vector3i size_cells = Eigen::Vector3i(0, 0, 1);  // cells per axis; z == 1: 2D grid

  bool is_2d() const { return size_cells.z() == 1; }
  int64_t num_cells() const { return int64_t{size_cells.x()} * size_cells.y() * size_cells.z(); }
  int64_t Index(int i, int j, int k) const {
    return i + int64_t{size_cells.x()} * (j + int64_t{size_cells.y()} * k);
  }
  int64_t Index(const Eigen::Vector3i& c) const { return Index(c.x(), c.y(), c.z()); }
  Eigen::Vector3i CellOfIndex(int64_t index) const;
  Eigen::Vector3d CellCenter(int i, int j, int k) const {
    return origin_m + (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * resolution_m;
  }
  // The cell containing p (not clamped; may lie outside the grid). For 2D grids z is 0.
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d u = (p - origin_m) / resolution_m;
    return {static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
            is_2d() ? 0 : static_cast<int>(std::floor(u.z()))};
  }
  bool ContainsCell(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < size_cells.array()).all();
  }
  // The union of all cells. For a 2D grid z spans (-inf, +inf), as queries ignore z.
  AlignedBox Bounds() const;
  // Throws InputError unless resolution_m > 0 and every size is >= 1.
  void Validate() const;
};

// A box of cells, min inclusive, max exclusive. Empty when any max <= min.
struct CellBox {
  Eigen::Vector3i min = Eigen::Vector3i::Zero();
  Eigen::Vector3i max = Eigen::Vector3i::Zero();

  static CellBox All(const GridGeometry& g) { return {Eigen::Vector3i::Zero(), g.size_cells}; }
  static CellBox Empty() { return {Eigen::Vector3i::Zero(), Eigen::Vector3i::Zero()}; }
  bool empty() const { return (max.array() <= min.array()).any(); }
  int64_t num_cells() const;
  void Extend(const Eigen::Vector3i& c);                    // grow to contain cell c
  void Extend(const CellBox& other);                        // grow to contain `other`
  CellBox Dilated(int cells, const GridGeometry& g) const;  // grown in x, y (and z if 3D), clipped
  CellBox Clipped(const GridGeometry& g) const;
};

struct EsdfOptions {
  // Magnitudes are capped here (a truncated ESDF); +inf: only the grid diagonal caps them.
  double max_distance_m = std::numeric_limits<double>::infinity();
  // Shift every distance half a cell toward the obstacle surface (see the file comment).
  bool half_cell_shift = false;
};

// Exact separable Euclidean distance transform (a linear scan along x, then along y and z the
// Felzenszwalb-Huttenlocher lower envelope of parabolas in exact integer arithmetic, or a direct
// outward search on lines that are almost all sites; both exact), computed on the
// obstacle cells inside `window` only and written, with the convention above, to `distance_m`
// for the cells of `write` (which must lie inside `window`). `obstacle` and `distance_m` hold
// one entry per cell of the whole grid (1 = obstacle). With a finite max_distance_m, a window
// that contains `write` dilated by ceil(max_distance_m / resolution_m) cells gives the same
// values as the whole grid: this is how sub-regions are recomputed after local changes.
void ComputeSignedDistances(const GridGeometry& geometry, const std::vector<uint8_t>& obstacle,
                            const CellBox& window, const CellBox& write, const EsdfOptions& options,
                            std::vector<float>* distance_m);

// An immutable-by-contract grid of occupancy states and signed distances; implements MapView.
//
// Distance(p, gradient): bilinear (2D) / trilinear (3D) interpolation of the cell-centre values;
// `gradient` receives the exact gradient of that interpolant (z component 0 for 2D grids). A
// query outside the box spanned by the cell centres (this includes the outer half cell) is
// clamped to the nearest point of that box, and the gradient component along each clamped axis
// is 0. At(p): the state of the cell containing p, kUnknown outside the grid. bounds(): the
// union of the cells (z unbounded for 2D).
class EsdfMap : public MapView {
 public:
  // From a binary grid (1 = occupied, 0 = free; num_cells() entries): no unknown cells. This is
  // the known-map constructor (e.g. a world rasterised at the flight altitude). Throws
  // InputError on a bad geometry or a size mismatch.
  EsdfMap(GridGeometry geometry, std::vector<uint8_t> occupied, EsdfOptions options = {});
  // From per-cell Occupancy states and the obstacle mask the distance transform uses (which
  // may differ from `states` for unknown cells, see mapping/occupancy_map.h).
  EsdfMap(GridGeometry geometry, std::vector<uint8_t> states, std::vector<uint8_t> obstacle,
          EsdfOptions options);

  double Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const override;
  void Distances(const Eigen::Vector3d* points, int count, double* distances,
                 Eigen::Vector3d* gradients) const override;
  Occupancy At(const Eigen::Vector3d& p) const override;
  AlignedBox bounds() const override { return bounds_; }
  double resolution() const override { return geometry_.resolution_m; }

  const GridGeometry& geometry() const { return geometry_; }
  const EsdfOptions& options() const { return options_; }
  float DistanceAtCell(int64_t index) const { return distance_m_[index]; }
  Occupancy StateAtCell(int64_t index) const { return static_cast<Occupancy>(states_[index]); }
  bool ObstacleAtCell(int64_t index) const { return obstacle_[index] != 0; }
  const std::vector<float>& distances_m() const { return distance_m_; }
  const std::vector<uint8_t>& states() const { return states_; }  // Occupancy values
  const std::vector<uint8_t>& obstacle() const { return obstacle_; }

  // Writer-side mutation (never call on a map other threads read).
  void SetCell(int64_t index, Occupancy state, bool obstacle) {
    states_[index] = static_cast<uint8_t>(state);
    obstacle_[index] = obstacle ? 1 : 0;
  }
  // Recomputes the distances that can depend on the obstacle cells of `changed` (the whole grid
  // when max_distance_m is infinite, else `changed` dilated by the truncation distance).
  // Returns the box of cells rewritten.
  CellBox RecomputeDistances(const CellBox& changed);

 private:
  // The interpolation behind Distance and Distances.
  double Interpolate(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const;
  void Init();

  GridGeometry geometry_;
  EsdfOptions options_;
  AlignedBox bounds_;
  std::vector<uint8_t> states_;
  std::vector<uint8_t> obstacle_;
  std::vector<float> distance_m_;
  // Cached for queries.
  Eigen::Vector3d inv_origin_;  // origin / resolution + 0.5 (continuous index offset)
  double inv_resolution_ = 0;
  int64_t stride_y_ = 0, stride_z_ = 0;
};

// How many cells of a map are in each occupancy state.
struct CellCounts {
  int64_t free = 0, occupied = 0, unknown = 0;
};
CellCounts CountCells(const EsdfMap& map);

}  // namespace warmstart::mapping
