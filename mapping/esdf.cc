#include "mapping/esdf.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <utility>

#include "common/error.h"

namespace warmstart::mapping {
namespace {

constexpr int32_t kNoSite = std::numeric_limits<int32_t>::max();
constexpr double kInfD = std::numeric_limits<double>::infinity();

// Squared distance along one contiguous line to the nearest site (a cell whose obstacle flag
// equals kSiteValue), by a forward and a backward scan; kNoSite when the line has no site.
template <bool kSiteValue>
void LineScan(const uint8_t* obstacle, int n, int32_t* out) {
  int last = -1;
  for (int q = 0; q < n; ++q) {
    if ((obstacle[q] != 0) == kSiteValue) last = q;
    out[q] = last < 0 ? kNoSite : q - last;
  }
  last = -1;
  for (int q = n - 1; q >= 0; --q) {
    if ((obstacle[q] != 0) == kSiteValue) last = q;
    int32_t d = out[q];
    if (last >= 0) d = std::min(d, last - q);
    out[q] = d == kNoSite ? kNoSite : d * d;
  }
}

// Lower envelope of the parabolas (x - q)^2 + f[q] over the sites f[q] != kNoSite
// (Felzenszwalb and Huttenlocher 2012), sampled at x = 0..n-1 into d. Exact integer arithmetic:
// the intersection abscissae are kept as fractions num / den (den > 0) and compared by
// cross-multiplication. v, num and den are scratch of n entries.
void EnvelopeTransform(const int32_t* f, int n, int32_t* d, int* v, int64_t* num, int64_t* den) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kNoSite) continue;
    const int64_t fq = f[q] + int64_t{q} * q;
    if (k < 0) {
      k = 0;
      v[0] = q;
      continue;  // z[0] = -inf, never compared
    }
    int64_t s_num, s_den;
    while (true) {
      const int vk = v[k];
      s_num = fq - (f[vk] + int64_t{vk} * vk);
      s_den = 2 * int64_t{q - vk};
      // Keep parabola k when the new intersection lies right of z[k] (always for k == 0).
      if (k == 0 || s_num * den[k] > num[k] * s_den) break;
      --k;
    }
    ++k;
    v[k] = q;
    num[k] = s_num;
    den[k] = s_den;
  }
  if (k < 0) {
    std::fill(d, d + n, kNoSite);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && num[j + 1] < q * den[j + 1]) ++j;  // z[j + 1] < q
    const int32_t dq = q - v[j];
    d[q] = dq * dq + f[v[j]];
  }
}

// SquaredEdt's pass over a line with few non-sites: per non-site of f (the line's values, n
// entries), a direct search outward (the answer is 0 at sites, and the search stops once the
// offset alone exceeds the best value found), written to line[q * stride].
void SearchOutward(const int32_t* f, int n, int32_t* line, int64_t stride) {
  for (int q = 0; q < n; ++q) {
    if (f[q] == 0) continue;
    int64_t best = f[q];  // kNoSite is larger than any reachable value
    for (int o = 1; int64_t{o} * o < best; ++o) {
      const int64_t o2 = int64_t{o} * o;
      if (q - o >= 0 && f[q - o] != kNoSite) best = std::min(best, o2 + f[q - o]);
      if (q + o < n && f[q + o] != kNoSite) best = std::min(best, o2 + f[q + o]);
      if (q - o < 0 && q + o >= n) break;
    }
    line[q * stride] = static_cast<int32_t>(best);
  }
}

// Squared distances (in cells) to the nearest site of `window`, valid for the cells of `write`
// (the passes after the first skip the lines the later passes and `write` do not need);
// `out` is indexed in window-local order.
template <bool kSiteValue>
void SquaredEdt(const GridGeometry& g, const std::vector<uint8_t>& obstacle, const CellBox& window,
                const CellBox& write, std::vector<int32_t>* out) {
  const Eigen::Vector3i w = window.max - window.min;
  const Eigen::Vector3i r0 = write.min - window.min, r1 = write.max - window.min;
  const int64_t wxy = int64_t{w.x()} * w.y();
  out->resize(wxy * w.z());
  int32_t* sq = out->data();
  // Pass 1: x, linear scans straight from the obstacle grid, over the whole window.
  for (int k = 0; k < w.z(); ++k) {
    for (int j = 0; j < w.y(); ++j) {
      const uint8_t* row =
          obstacle.data() + g.Index(window.min.x(), window.min.y() + j, window.min.z() + k);
      LineScan<kSiteValue>(row, w.x(), sq + j * int64_t{w.x()} + k * wxy);
    }
  }
  const int max_len = std::max(w.y(), w.z());
  std::vector<int32_t> f(max_len), d(max_len);
  std::vector<int> v(max_len);
  std::vector<int64_t> num(max_len), den(max_len);
  // One pass over the line starting at `line` (n cells, `stride` apart). Lines made only of
  // sites (all 0) or without any site are left as they are. Lines with few non-sites take a
  // direct search outward from each non-site (the answer is 0 at sites, and the search stops
  // once the offset alone exceeds the best value found); the others the lower envelope.
  auto envelope = [&](int32_t* line, int n, int64_t stride) {
    int non_sites = 0;
    bool no_site = true;
    for (int q = 0; q < n; ++q) {
      const int32_t x = line[q * stride];
      f[q] = x;
      non_sites += x != 0;
      no_site &= x == kNoSite;
    }
    if (non_sites == 0 || no_site) return;
    if (non_sites * 8 <= n) {
      SearchOutward(f.data(), n, line, stride);
      return;
    }
    EnvelopeTransform(f.data(), n, d.data(), v.data(), num.data(), den.data());
    for (int q = 0; q < n; ++q) line[q * stride] = d[q];
  };
  // Pass 2: y, for the x range of `write` over the window's z range.
  if (w.y() > 1) {
    for (int k = 0; k < w.z(); ++k) {
      for (int i = r0.x(); i < r1.x(); ++i) envelope(sq + k * wxy + i, w.y(), w.x());
    }
  }
  // Pass 3: z, for the x-y footprint of `write`.
  if (w.z() > 1) {
    for (int j = r0.y(); j < r1.y(); ++j) {
      for (int i = r0.x(); i < r1.x(); ++i) envelope(sq + j * int64_t{w.x()} + i, w.z(), wxy);
    }
  }
}

struct AxisSample {
  int64_t offset;  // cell index offset of the lower corner
  int64_t step;    // index step to the upper corner (0 on a 1-cell axis)
  double t;        // interpolation weight of the upper corner
  double active;   // 1 inside the centre box, 0 where clamped
};

inline AxisSample Sample(double u, int n, int64_t stride) {
  AxisSample s{0, n > 1 ? stride : 0, 0.0, 1.0};
  if (!(u > 0.0)) {  // also catches NaN
    u = 0.0;
    s.active = 0.0;
  } else if (u >= n - 1) {
    u = n - 1;
    s.active = 0.0;
  }
  int i = static_cast<int>(u);
  i = std::max(0, std::min(i, n - 2));
  s.offset = i * stride;
  s.t = u - i;
  return s;
}

}  // namespace

Eigen::Vector3i GridGeometry::CellOfIndex(int64_t index) const {
  const int64_t nxy = int64_t{size_cells.x()} * size_cells.y();
  const int k = static_cast<int>(index / nxy);
  const int64_t rest = index - k * nxy;
  return {static_cast<int>(rest % size_cells.x()), static_cast<int>(rest / size_cells.x()), k};
}

AlignedBox GridGeometry::Bounds() const {
  AlignedBox b;
  b.min = origin_m;
  b.max = origin_m + size_cells.cast<double>() * resolution_m;
  if (is_2d()) {
    b.min.z() = -kInfD;
    b.max.z() = kInfD;
  }
  return b;
}

void GridGeometry::Validate() const {
  if (!(resolution_m > 0) || !std::isfinite(resolution_m)) {
    std::ostringstream s;
    s << "GridGeometry: resolution_m: expected a number > 0, got " << resolution_m;
    throw InputError(s.str());
  }
  if ((size_cells.array() < 1).any()) {
    std::ostringstream s;
    s << "GridGeometry: size_cells: expected every size >= 1, got [" << size_cells.transpose()
      << "]";
    throw InputError(s.str());
  }
  if (!origin_m.allFinite()) throw InputError("GridGeometry: origin_m: expected finite numbers");
}

int64_t CellBox::num_cells() const {
  if (empty()) return 0;
  const Eigen::Vector3i s = max - min;
  return int64_t{s.x()} * s.y() * s.z();
}

void CellBox::Extend(const Eigen::Vector3i& c) {
  if (empty()) {
    min = c;
    max = c.array() + 1;
    return;
  }
  min = min.cwiseMin(c);
  max = max.cwiseMax(Eigen::Vector3i(c.array() + 1));
}

void CellBox::Extend(const CellBox& other) {
  if (other.empty()) return;
  if (empty()) {
    *this = other;
    return;
  }
  min = min.cwiseMin(other.min);
  max = max.cwiseMax(other.max);
}

CellBox CellBox::Clipped(const GridGeometry& g) const {
  CellBox b{min.cwiseMax(Eigen::Vector3i::Zero()), max.cwiseMin(g.size_cells)};
  return b.empty() ? Empty() : b;
}

CellBox CellBox::Dilated(int cells, const GridGeometry& g) const {
  if (empty()) return Empty();
  const Eigen::Vector3i grow(cells, cells, g.is_2d() ? 0 : cells);
  return CellBox{min - grow, max + grow}.Clipped(g);
}

void ComputeSignedDistances(const GridGeometry& geometry, const std::vector<uint8_t>& obstacle,
                            const CellBox& window, const CellBox& write, const EsdfOptions& options,
                            std::vector<float>* distance_m) {
  if (write.empty()) return;
  assert((write.min.array() >= window.min.array()).all() &&
         (write.max.array() <= window.max.array()).all());
  assert(static_cast<int64_t>(obstacle.size()) == geometry.num_cells());
  assert(static_cast<int64_t>(distance_m->size()) == geometry.num_cells());
  // thread_local scratch: the transforms run often on the same sizes.
  thread_local std::vector<int32_t> to_obstacle, to_free;
  SquaredEdt<true>(geometry, obstacle, window, write, &to_obstacle);
  SquaredEdt<false>(geometry, obstacle, window, write, &to_free);

  const double res = geometry.resolution_m;
  const double shift = options.half_cell_shift ? 0.5 * res : 0.0;
  const double diagonal_m = geometry.size_cells.cast<double>().norm() * res;
  const double cap = std::min(options.max_distance_m, diagonal_m);
  const Eigen::Vector3i w = window.max - window.min;
  float* out = distance_m->data();
  for (int k = write.min.z(); k < write.max.z(); ++k) {
    for (int j = write.min.y(); j < write.max.y(); ++j) {
      const int64_t local0 =
          (write.min.x() - window.min.x()) +
          int64_t{w.x()} * ((j - window.min.y()) + int64_t{w.y()} * (k - window.min.z()));
      const int64_t global0 = geometry.Index(write.min.x(), j, k);
      for (int i = 0; i < write.max.x() - write.min.x(); ++i) {
        const int64_t g = global0 + i;
        const bool is_obstacle = obstacle[g] != 0;
        const int32_t sq = is_obstacle ? to_free[local0 + i] : to_obstacle[local0 + i];
        double magnitude = cap;
        if (sq != kNoSite) {
          magnitude = std::min(
              static_cast<double>(static_cast<float>(std::sqrt(static_cast<double>(sq)) * res)) -
                  shift,
              cap);
        }
        out[g] = static_cast<float>(is_obstacle ? -magnitude : magnitude);
      }
    }
  }
}

EsdfMap::EsdfMap(GridGeometry geometry, std::vector<uint8_t> occupied, EsdfOptions options)
    : geometry_(std::move(geometry)), options_(options), obstacle_(std::move(occupied)) {
  geometry_.Validate();
  if (static_cast<int64_t>(obstacle_.size()) != geometry_.num_cells()) {
    std::ostringstream s;
    s << "EsdfMap: occupied: expected " << geometry_.num_cells() << " cells, got "
      << obstacle_.size();
    throw InputError(s.str());
  }
  states_.resize(obstacle_.size());
  for (size_t i = 0; i < obstacle_.size(); ++i) {
    obstacle_[i] = obstacle_[i] != 0 ? 1 : 0;
    states_[i] = static_cast<uint8_t>(obstacle_[i] ? Occupancy::kOccupied : Occupancy::kFree);
  }
  Init();
}

EsdfMap::EsdfMap(GridGeometry geometry, std::vector<uint8_t> states, std::vector<uint8_t> obstacle,
                 EsdfOptions options)
    : geometry_(std::move(geometry)),
      options_(options),
      states_(std::move(states)),
      obstacle_(std::move(obstacle)) {
  geometry_.Validate();
  if (static_cast<int64_t>(obstacle_.size()) != geometry_.num_cells() ||
      static_cast<int64_t>(states_.size()) != geometry_.num_cells()) {
    std::ostringstream s;
    s << "EsdfMap: expected " << geometry_.num_cells() << " states and obstacle cells, got "
      << states_.size() << " and " << obstacle_.size();
    throw InputError(s.str());
  }
  Init();
}

void EsdfMap::Init() {
  if (!(options_.max_distance_m > 0)) {
    std::ostringstream s;
    s << "EsdfOptions: max_distance_m: expected a number > 0, got " << options_.max_distance_m;
    throw InputError(s.str());
  }
  bounds_ = geometry_.Bounds();
  inv_resolution_ = 1.0 / geometry_.resolution_m;
  inv_origin_ = (geometry_.origin_m * inv_resolution_).array() + 0.5;
  stride_y_ = geometry_.size_cells.x();
  stride_z_ = int64_t{geometry_.size_cells.x()} * geometry_.size_cells.y();
  distance_m_.assign(geometry_.num_cells(), 0.0f);
  const CellBox all = CellBox::All(geometry_);
  ComputeSignedDistances(geometry_, obstacle_, all, all, options_, &distance_m_);
}

CellBox EsdfMap::RecomputeDistances(const CellBox& changed) {
  const CellBox clipped = changed.Clipped(geometry_);
  if (clipped.empty()) return CellBox::Empty();
  CellBox write = CellBox::All(geometry_);
  CellBox window = write;
  if (std::isfinite(options_.max_distance_m)) {
    const double reach_m = options_.max_distance_m + 0.5 * geometry_.resolution_m;
    const int r = static_cast<int>(std::ceil(reach_m * inv_resolution_)) + 1;
    write = clipped.Dilated(r, geometry_);
    window = write.Dilated(r, geometry_);
  }
  ComputeSignedDistances(geometry_, obstacle_, window, write, options_, &distance_m_);
  return write;
}

inline double EsdfMap::Interpolate(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  const float* d = distance_m_.data();
  const AxisSample sx =
      Sample(p.x() * inv_resolution_ - inv_origin_.x(), geometry_.size_cells.x(), 1);
  const AxisSample sy =
      Sample(p.y() * inv_resolution_ - inv_origin_.y(), geometry_.size_cells.y(), stride_y_);
  if (geometry_.is_2d()) {
    const float* c = d + sx.offset + sy.offset;
    const double v00 = c[0], v10 = c[sx.step], v01 = c[sy.step], v11 = c[sx.step + sy.step];
    const double dx0 = v10 - v00, dx1 = v11 - v01;
    const double a = v00 + sx.t * dx0;
    const double b = v01 + sx.t * dx1;
    if (gradient != nullptr) {
      *gradient << ((1.0 - sy.t) * dx0 + sy.t * dx1) * inv_resolution_ * sx.active,
          (b - a) * inv_resolution_ * sy.active, 0.0;
    }
    return a + sy.t * (b - a);
  }
  const AxisSample sz =
      Sample(p.z() * inv_resolution_ - inv_origin_.z(), geometry_.size_cells.z(), stride_z_);
  const float* c = d + sx.offset + sy.offset + sz.offset;
  const double v000 = c[0], v100 = c[sx.step], v010 = c[sy.step], v110 = c[sx.step + sy.step];
  const float* cz = c + sz.step;
  const double v001 = cz[0], v101 = cz[sx.step], v011 = cz[sy.step], v111 = cz[sx.step + sy.step];
  const double tx = sx.t, ty = sy.t, tz = sz.t;
  // Interpolate along x, then y, then z.
  const double a00 = v000 + tx * (v100 - v000), a10 = v010 + tx * (v110 - v010);
  const double a01 = v001 + tx * (v101 - v001), a11 = v011 + tx * (v111 - v011);
  const double b0 = a00 + ty * (a10 - a00), b1 = a01 + ty * (a11 - a01);
  if (gradient != nullptr) {
    const double dx0 = (1.0 - ty) * (v100 - v000) + ty * (v110 - v010);
    const double dx1 = (1.0 - ty) * (v101 - v001) + ty * (v111 - v011);
    const double gx = (1.0 - tz) * dx0 + tz * dx1;
    const double gy = (1.0 - tz) * (a10 - a00) + tz * (a11 - a01);
    *gradient << gx * inv_resolution_ * sx.active, gy * inv_resolution_ * sy.active,
        (b1 - b0) * inv_resolution_ * sz.active;
  }
  return b0 + tz * (b1 - b0);
}

double EsdfMap::Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  return Interpolate(p, gradient);
}

void EsdfMap::Distances(const Eigen::Vector3d* points, int count, double* distances,
                        Eigen::Vector3d* gradients) const {
  for (int k = 0; k < count; ++k) {
    distances[k] = Interpolate(points[k], gradients != nullptr ? &gradients[k] : nullptr);
  }
}

Occupancy EsdfMap::At(const Eigen::Vector3d& p) const {
  const Eigen::Vector3i c = geometry_.CellOf(p);
  if (!geometry_.ContainsCell(c)) return Occupancy::kUnknown;
  return static_cast<Occupancy>(states_[geometry_.Index(c)]);
}

CellCounts CountCells(const EsdfMap& map) {
  CellCounts counts;
  for (uint8_t s : map.states()) {
    switch (static_cast<Occupancy>(s)) {
      case Occupancy::kFree:
        ++counts.free;
        break;
      case Occupancy::kOccupied:
        ++counts.occupied;
        break;
      default:
        ++counts.unknown;
        break;
    }
  }
  return counts;
}

}  // namespace warmstart::mapping
