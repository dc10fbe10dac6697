#include "optimizer/banded_system.h"

#include <algorithm>

namespace warmstart::optimizer {

// Storage: column-major band, entry (i, j) at band_[j * width + upper + i - j], so that the
// entries of one column are contiguous in i. Column(j)[i] addresses entry (i, j).

void BandedSystem::Reset(int size, int lower, int upper) {
  size_ = size;
  lower_ = lower;
  upper_ = upper;
  band_.assign(static_cast<size_t>(size) * (lower + upper + 1), 0.0);
}

void BandedSystem::Factorize() {
  const int width = lower_ + upper_ + 1;
  double* band = band_.data();
  for (int k = 0; k < size_; ++k) {
    const int row_end = std::min(k + lower_, size_ - 1);
    const int col_end = std::min(k + upper_, size_ - 1);
    double* __restrict col_k = band + k * width + upper_ - k;
    const double inverse_pivot = 1.0 / col_k[k];
    for (int i = k + 1; i <= row_end; ++i) col_k[i] *= inverse_pivot;
    for (int j = k + 1; j <= col_end; ++j) {
      double* __restrict col_j = band + j * width + upper_ - j;
      const double akj = col_j[k];
      if (akj == 0.0) continue;
      for (int i = k + 1; i <= row_end; ++i) col_j[i] -= col_k[i] * akj;
    }
  }
}

void BandedSystem::Solve(Eigen::MatrixXd* b) const {
  const int width = lower_ + upper_ + 1;
  const int cols = static_cast<int>(b->cols());
  const int stride = static_cast<int>(b->rows());
  const double* __restrict band = band_.data();
  double* __restrict x = b->data();
  for (int k = 0; k < size_; ++k) {  // L y = b, unit diagonal
    const double* col_k = band + k * width + upper_ - k;
    const int row_end = std::min(k + lower_, size_ - 1);
    for (int c = 0; c < cols; ++c) {
      double* xc = x + c * stride;
      const double xk = xc[k];
      if (xk == 0.0) continue;
      for (int i = k + 1; i <= row_end; ++i) xc[i] -= col_k[i] * xk;
    }
  }
  for (int k = size_ - 1; k >= 0; --k) {  // U x = y
    const double* col_k = band + k * width + upper_ - k;
    const int row_begin = std::max(0, k - upper_);
    for (int c = 0; c < cols; ++c) {
      double* xc = x + c * stride;
      const double xk = xc[k] / col_k[k];
      xc[k] = xk;
      for (int i = row_begin; i < k; ++i) xc[i] -= col_k[i] * xk;
    }
  }
}

void BandedSystem::SolveTransposed(Eigen::MatrixXd* b) const {
  const int width = lower_ + upper_ + 1;
  const int cols = static_cast<int>(b->cols());
  const int stride = static_cast<int>(b->rows());
  const double* __restrict band = band_.data();
  double* __restrict x = b->data();
  for (int k = 0; k < size_; ++k) {  // U^T y = b
    const double* col_k = band + k * width + upper_ - k;
    const int row_begin = std::max(0, k - upper_);
    for (int c = 0; c < cols; ++c) {
      double* xc = x + c * stride;
      double sum = xc[k];
      for (int i = row_begin; i < k; ++i) sum -= col_k[i] * xc[i];
      xc[k] = sum / col_k[k];
    }
  }
  for (int k = size_ - 1; k >= 0; --k) {  // L^T x = y, unit diagonal
    const double* col_k = band + k * width + upper_ - k;
    const int row_end = std::min(k + lower_, size_ - 1);
    for (int c = 0; c < cols; ++c) {
      double* xc = x + c * stride;
      double sum = xc[k];
      for (int i = k + 1; i <= row_end; ++i) sum -= col_k[i] * xc[i];
      xc[k] = sum;
    }
  }
}

}  // namespace warmstart::optimizer
