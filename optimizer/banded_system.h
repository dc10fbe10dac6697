#pragma once

// The banded linear system (LU without pivoting) that MINCO's coefficients are solved from.

#include <vector>

#include <Eigen/Core>

namespace warmstart::optimizer {

// A square N x N band matrix with `lower` sub- and `upper` super-diagonals, factorised in place
// by LU without pivoting (the MINCO matrix is non-singular with non-zero pivots in the row order
// that Minco uses). Factorise and both solves are O(N * lower * upper).
class BandedSystem {
 public:
  void Reset(int size, int lower, int upper);
  double& operator()(int row, int col) { return band_[Index(row, col)]; }
  double operator()(int row, int col) const { return band_[Index(row, col)]; }
  void Factorize();
  // Solves A X = B (B: N x D), overwriting B with X.
  void Solve(Eigen::MatrixXd* b) const;
  // Solves A^T X = B, overwriting B with X.
  void SolveTransposed(Eigen::MatrixXd* b) const;
  int size() const { return size_; }

 private:
  int Index(int row, int col) const { return (upper_ + row - col) + col * (lower_ + upper_ + 1); }
  int size_ = 0, lower_ = 0, upper_ = 0;
  std::vector<double> band_;
};

}  // namespace warmstart::optimizer
