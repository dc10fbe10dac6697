#include "optimizer/banded_system.h"

#include <algorithm>

namespace warmstart::optimizer {

void BandedSystem::Reset(int size, int lower, int upper) {
  size_ = size;
  lower_ = lower;
  upper_ = upper;
  band_.assign(static_cast<size_t>(size) * (lower + upper + 1), 0.0);
}

void BandedSystem::Factorize() {
  auto& a = *this;
  for (int k = 0; k < size_; ++k) {
    const int row_end = std::min(k + lower_, size_ - 1);
    const int col_end = std::min(k + upper_, size_ - 1);
    const double pivot = a(k, k);
    for (int i = k + 1; i <= row_end; ++i) a(i, k) /= pivot;
    for (int j = k + 1; j <= col_end; ++j) {
      const double akj = a(k, j);
      if (akj == 0.0) continue;
      for (int i = k + 1; i <= row_end; ++i) a(i, j) -= a(i, k) * akj;
    }
  }
}

void BandedSystem::Solve(Eigen::MatrixXd* b) const {
  const auto& a = *this;
  auto& x = *b;
  for (int k = 0; k < size_; ++k) {  // L y = b, unit diagonal
    const int row_end = std::min(k + lower_, size_ - 1);
    for (int i = k + 1; i <= row_end; ++i) x.row(i) -= a(i, k) * x.row(k);
  }
  for (int k = size_ - 1; k >= 0; --k) {  // U x = y
    x.row(k) /= a(k, k);
    const int row_begin = std::max(0, k - upper_);
    for (int i = row_begin; i < k; ++i) x.row(i) -= a(i, k) * x.row(k);
  }
}

void BandedSystem::SolveTransposed(Eigen::MatrixXd* b) const {
  const auto& a = *this;
  auto& x = *b;
  for (int k = 0; k < size_; ++k) {  // U^T y = b
    const int row_begin = std::max(0, k - upper_);
    for (int i = row_begin; i < k; ++i) x.row(k) -= a(i, k) * x.row(i);
    x.row(k) /= a(k, k);
  }
  for (int k = size_ - 1; k >= 0; --k) {  // L^T x = y, unit diagonal
    const int row_end = std::min(k + lower_, size_ - 1);
    for (int i = k + 1; i <= row_end; ++i) x.row(k) -= a(i, k) * x.row(i);
  }
}

}  // namespace warmstart::optimizer
