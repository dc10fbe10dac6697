#include "optimizer/reference_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace warmstart::optimizer {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One axis of the transform: out[q] = min_p (q - p)^2 + f[p] over the n values of f.
void LowerEnvelope(const double* f, int n, int stride, double* out, std::vector<int>* v,
                   std::vector<double>* z) {
  v->assign(n, 0);
  z->assign(n + 1, 0);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const double fq = f[q * stride];
    if (fq == kInf) continue;
    while (k >= 0) {
      const int p = (*v)[k];
      const double s = ((fq + q * q) - (f[p * stride] + p * p)) / (2.0 * (q - p));
      if (s <= (*z)[k]) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    (*v)[k] = q;
    (*z)[k] = k == 0 ? -kInf : ((fq + q * q) - (f[(*v)[k - 1] * stride] + (*v)[k - 1] * (*v)[k - 1])) /
                                   (2.0 * (q - (*v)[k - 1]));
    (*z)[k + 1] = kInf;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) out[q * stride] = kInf;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while ((*z)[j + 1] < q) ++j;
    const int p = (*v)[j];
    out[q * stride] = (q - p) * static_cast<double>(q - p) + f[p * stride];
  }
}

// np.gradient along one axis: central differences halved inside, one-sided at the ends.
double Difference(const std::vector<double>& d, int index, int position, int count, int stride) {
  if (count < 2) return 0;
  if (position == 0) return d[index + stride] - d[index];
  if (position == count - 1) return d[index] - d[index - stride];
  return 0.5 * (d[index + stride] - d[index - stride]);
}

}  // namespace

std::vector<double> SquaredDistanceTransform(const std::vector<unsigned char>& occupied, int rows,
                                             int cols) {
  std::vector<double> f(occupied.size()), g(occupied.size());
  for (size_t i = 0; i < occupied.size(); ++i) f[i] = occupied[i] ? 0.0 : kInf;
  std::vector<int> v;
  std::vector<double> z;
  for (int r = 0; r < rows; ++r) LowerEnvelope(&f[r * cols], cols, 1, &g[r * cols], &v, &z);
  for (int c = 0; c < cols; ++c) LowerEnvelope(&g[c], rows, cols, &f[c], &v, &z);
  return f;
}

ReferenceDistanceGrid::ReferenceDistanceGrid(const MapView& source, double resolution_m,
                                             double altitude_m, const AlignedBox& window)
    : map_bounds_(source.bounds()), resolution_m_(resolution_m) {
  const Eigen::Vector3d origin = map_bounds_.min;
  map_cols_ = std::max(0, static_cast<int>(std::ceil((map_bounds_.max.x() - origin.x()) / resolution_m - 1e-9)));
  map_rows_ = std::max(0, static_cast<int>(std::ceil((map_bounds_.max.y() - origin.y()) / resolution_m - 1e-9)));
  if (map_cols_ == 0 || map_rows_ == 0) return;
  auto cell_floor = [&](double value, double from, int count) {
    return std::clamp(static_cast<int>(std::floor((value - from) / resolution_m)), 0, count);
  };
  first_col_ = cell_floor(window.min.x(), origin.x(), map_cols_);
  first_row_ = cell_floor(window.min.y(), origin.y(), map_rows_);
  cols_ = cell_floor(window.max.x(), origin.x(), map_cols_ - 1) + 1 - first_col_;
  rows_ = cell_floor(window.max.y(), origin.y(), map_rows_ - 1) + 1 - first_row_;
  if (cols_ <= 0 || rows_ <= 0) {
    rows_ = cols_ = 0;
    return;
  }
  occupied_.assign(static_cast<size_t>(rows_) * cols_, 0);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const Eigen::Vector3d centre(origin.x() + (first_col_ + c + 0.5) * resolution_m,
                                   origin.y() + (first_row_ + r + 0.5) * resolution_m, altitude_m);
      occupied_[Index(r, c)] = source.At(centre) == Occupancy::kOccupied;
    }
  }
  distance_m_ = SquaredDistanceTransform(occupied_, rows_, cols_);
  for (double& d : distance_m_) {
    // No occupied cell in the window: read as far away. (SciPy's transform of a grid with no
    // occupied cell measures to a phantom cell beyond its first row; not reproduced.)
    d = d == kInf ? kOutsideDistanceM : std::sqrt(d) * resolution_m;
  }
  gradient_x_.resize(distance_m_.size());
  gradient_y_.resize(distance_m_.size());
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const int i = Index(r, c);
      gradient_x_[i] = Difference(distance_m_, i, c, cols_, 1);
      gradient_y_[i] = Difference(distance_m_, i, r, rows_, cols_);
    }
  }
}

bool ReferenceDistanceGrid::CellOf(const Eigen::Vector3d& p, int* row, int* col) const {
  const double x = (p.x() - map_bounds_.min.x()) / resolution_m_;
  const double y = (p.y() - map_bounds_.min.y()) / resolution_m_;
  // int() truncates toward zero, so (-1, 0) is cell 0, as in the reference.
  if (!(x > -1.0) || !(y > -1.0) || x >= map_cols_ || y >= map_rows_) return false;
  const int c = static_cast<int>(x) - first_col_;
  const int r = static_cast<int>(y) - first_row_;
  if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return false;
  *row = r;
  *col = c;
  return true;
}

double ReferenceDistanceGrid::Distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  int r = 0, c = 0;
  if (!CellOf(p, &r, &c)) {
    if (gradient) gradient->setZero();
    return kOutsideDistanceM;
  }
  const int i = Index(r, c);
  if (gradient) *gradient = Eigen::Vector3d(gradient_x_[i], gradient_y_[i], 0.0);
  return distance_m_[i];
}

Occupancy ReferenceDistanceGrid::At(const Eigen::Vector3d& p) const {
  int r = 0, c = 0;
  if (!CellOf(p, &r, &c)) return Occupancy::kFree;
  return occupied_[Index(r, c)] ? Occupancy::kOccupied : Occupancy::kFree;
}

}  // namespace warmstart::optimizer
