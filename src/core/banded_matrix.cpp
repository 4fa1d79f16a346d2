#include "flatflight/core/banded_matrix.h"

#include <algorithm>

#include "flatflight/core/assert.h"

extern "C" void dgbsv_(const int* n, const int* kl, const int* ku, const int* nrhs, double* ab,
                       const int* ldab, int* ipiv, double* b, const int* ldb, int* info);

namespace flatflight {

BandedMatrix::BandedMatrix(int n, int kl, int ku)
    : n_(n), kl_(std::min(kl, n - 1)), ku_(std::min(ku, n - 1)), ldab_(2 * kl_ + ku_ + 1) {
  FF_DEMAND(n >= 1 && kl >= 0 && ku >= 0);
  ab_.assign(static_cast<std::size_t>(ldab_) * static_cast<std::size_t>(n_), 0.0);
  ipiv_.assign(static_cast<std::size_t>(n_), 0);
}

double& BandedMatrix::operator()(int i, int j) {
  FF_DEMAND(i >= 0 && i < n_ && j >= 0 && j < n_ && j - i <= ku_ && i - j <= kl_);
  // LAPACK: AB(kl + ku + 1 + i - j, j) = A(i, j), 1-based rows.
  return ab_[static_cast<std::size_t>(kl_ + ku_ + i - j) +
             static_cast<std::size_t>(j) * static_cast<std::size_t>(ldab_)];
}

bool BandedMatrix::solve(Eigen::MatrixXd& B) {
  FF_DEMAND(B.rows() == n_);
  const int nrhs = static_cast<int>(B.cols());
  int info = 0;
  dgbsv_(&n_, &kl_, &ku_, &nrhs, ab_.data(), &ldab_, ipiv_.data(), B.data(), &n_, &info);
  FF_DEMAND(info >= 0);  // a negative info is an argument this code got wrong
  return info == 0;
}

}  // namespace flatflight
