#pragma once
// A square banded matrix and its solve: LU with partial pivoting by LAPACK's dgbsv, in
// O(n kl (kl + ku)) time and O(n (2 kl + ku + 1)) memory for n unknowns, kl sub- and ku
// super-diagonals (the minimum-snap system is banded with kl = ku = 10).

#include <Eigen/Core>
#include <vector>

namespace flatflight {

class BandedMatrix {
 public:
  /// An n x n zero matrix with kl sub-diagonals and ku super-diagonals (each at most n - 1:
  /// larger values are cut). Precondition: n >= 1, kl >= 0, ku >= 0.
  BandedMatrix(int n, int kl, int ku);
  int size() const { return n_; }
  /// Element (i, j), 0-based. Precondition: -kl <= j - i <= ku.
  double& operator()(int i, int j);
  /// Solves A X = B, B being n x nrhs; returns X in B. Afterwards the matrix holds its LU
  /// factors. False when A is singular (a zero pivot).
  bool solve(Eigen::MatrixXd& B);

 private:
  int n_, kl_, ku_, ldab_;
  std::vector<double> ab_;  ///< LAPACK band storage, column major, with kl rows for fill-in
  std::vector<int> ipiv_;
};

}  // namespace flatflight
