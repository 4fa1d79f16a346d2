#include "flatflight/core/lqr.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>
#include <vector>

#include "flatflight/core/errors.h"

namespace flatflight {
namespace {

using Eigen::MatrixXd;

constexpr double kSymmetryTol = 1e-10;  // relative asymmetry allowed in Q and R
constexpr double kDefiniteTol = 1e-12;  // relative eigenvalue margin for (semi)definiteness
constexpr double kStabilizableTol = 1e-9;
constexpr double kSignTol = 1e-13;
constexpr int kMaxSignIterations = 100;
constexpr double kPolishResidual = 1e-12;
constexpr int kMaxRefinements = 4;

void check_symmetric(const MatrixXd& M, const char* name) {
  const double scale = std::max(1.0, M.norm());
  if ((M - M.transpose()).norm() > kSymmetryTol * scale) {
    std::ostringstream s;
    s << name << " must be symmetric; ||" << name << " - " << name
      << "'|| = " << (M - M.transpose()).norm();
    throw LqrError(s.str());
  }
}

double min_eigenvalue(const MatrixXd& M) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

void check_stabilizable(const MatrixXd& A, const MatrixXd& B) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::EigenSolver<MatrixXd> es(A, false);
  const double scale = std::max(1.0, A.norm() + B.norm());
  std::vector<std::complex<double>> tested;
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> lambda = es.eigenvalues()(i);
    if (lambda.real() < -kStabilizableTol * scale) continue;
    // A repeated eigenvalue (the integrators of the paper's model: eleven zeros) needs one test.
    bool seen = false;
    for (const auto& l : tested) seen |= std::abs(l - lambda) <= 1e-9 * scale;
    if (seen) continue;
    tested.push_back(lambda);
    // PBH test: rank [A - lambda I, B] = n for every eigenvalue with Re >= 0.
    double smallest = 0.0;
    if (std::abs(lambda.imag()) <= 1e-12 * scale) {
      MatrixXd M(n, n + m);
      M << A - lambda.real() * MatrixXd::Identity(n, n), B;
      smallest = Eigen::JacobiSVD<MatrixXd>(M).singularValues()(n - 1);
    } else {
      // [A - lambda I, B] = X + iY in its real form [X -Y; Y X], 2n x 2(n + m), whose singular
      // values are those of X + iY, each twice: the smallest is the last. (A complex SVD, its
      // own instantiation of Eigen's templates, had been a fifth of this file's compile time.)
      MatrixXd X(n, n + m), Y = MatrixXd::Zero(n, n + m);
      X << A - lambda.real() * MatrixXd::Identity(n, n), B;
      Y.leftCols(n).diagonal().setConstant(-lambda.imag());
      MatrixXd M(2 * n, 2 * (n + m));
      M << X, -Y, Y, X;
      smallest = Eigen::JacobiSVD<MatrixXd>(M).singularValues()(2 * n - 1);
    }
    if (smallest < kStabilizableTol * scale) {
      std::ostringstream s;
      s << "(A, B) is not stabilizable: the mode with eigenvalue " << lambda.real()
        << (lambda.imag() >= 0 ? "+" : "") << lambda.imag()
        << "i (real part >= 0) cannot be moved by the input B";
      throw LqrError(s.str());
    }
  }
}

// Solves A_c' X + X A_c = -C by the Kronecker form (used only for polishing).
MatrixXd solve_lyapunov(const MatrixXd& Ac, const MatrixXd& C) {
  const Eigen::Index n = Ac.rows();
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd L = MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      L.block(i * n, j * n, n, n) += Ac(j, i) * I;                // (A' (x) I) term from X A_c
      if (i == j) L.block(i * n, j * n, n, n) += Ac.transpose();  // (I (x) A') term
    }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(C.data(), n * n);
  const Eigen::VectorXd x = L.partialPivLu().solve(rhs);
  MatrixXd X = Eigen::Map<const MatrixXd>(x.data(), n, n);
  return 0.5 * (X + X.transpose());
}

}  // namespace

MatrixXd care_residual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                       const MatrixXd& S) {
  const MatrixXd BS = B.transpose() * S;
  return A.transpose() * S + S * A - BS.transpose() * R.ldlt().solve(BS) + Q;
}

LqrResult linear_quadratic_regulator(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                                     const MatrixXd& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m || n == 0 || m == 0) {
    std::ostringstream s;
    s << "LQR sizes disagree: A is " << A.rows() << "x" << A.cols() << ", B " << B.rows() << "x"
      << B.cols() << ", Q " << Q.rows() << "x" << Q.cols() << ", R " << R.rows() << "x" << R.cols()
      << "; need A n x n, B n x m, Q n x n, R m x m";
    throw LqrError(s.str());
  }
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite())
    throw LqrError("LQR matrices must be finite (found NaN or Inf)");
  check_symmetric(Q, "Q");
  check_symmetric(R, "R");
  const double q_min = min_eigenvalue(Q);
  if (q_min < -kDefiniteTol * std::max(1.0, Q.norm())) {
    std::ostringstream s;
    s << "Q must be positive semidefinite; its smallest eigenvalue is " << q_min;
    throw LqrError(s.str());
  }
  const double r_min = min_eigenvalue(R);
  if (!(r_min > kDefiniteTol * std::max(1.0, R.norm()))) {
    std::ostringstream s;
    s << "R must be positive definite; its smallest eigenvalue is " << r_min;
    throw LqrError(s.str());
  }
  check_stabilizable(A, B);

  const auto R_ldlt = R.ldlt();
  const MatrixXd G = B * R_ldlt.solve(B.transpose());
  MatrixXd Z(2 * n, 2 * n);
  Z << A, -G, -Q, -A.transpose();

  LqrResult result;
  bool converged = false;
  for (int k = 0; k < kMaxSignIterations; ++k) {
    const auto lu = Z.partialPivLu();
    const double det = lu.determinant();
    if (!std::isfinite(det) || det == 0.0) break;
    const double c = std::pow(std::abs(det), -1.0 / static_cast<double>(2 * n));
    const MatrixXd Znext = 0.5 * (c * Z + lu.inverse() / c);
    const double change = (Znext - Z).lpNorm<1>();
    Z = Znext;
    result.sign_iterations = k + 1;
    if (change <= kSignTol * Z.lpNorm<1>() * static_cast<double>(2 * n)) {
      converged = true;
      break;
    }
  }
  if (!converged || !Z.allFinite())
    throw LqrError(
        "the Hamiltonian has eigenvalues on (or too near) the imaginary axis: a mode of A on the "
        "imaginary axis is unobservable through Q, so no stabilizing Riccati solution exists");

  MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + MatrixXd::Identity(n, n);
  rhs << Z.topLeftCorner(n, n) + MatrixXd::Identity(n, n), Z.bottomLeftCorner(n, n);
  MatrixXd S = lhs.colPivHouseholderQr().solve(-rhs);
  S = 0.5 * (S + S.transpose());

  auto relres = [&](const MatrixXd& P) {
    return care_residual(A, B, Q, R, P).norm() / std::max(P.norm(), 1e-300);
  };
  double res = relres(S);
  while (res > kPolishResidual && result.newton_refinements < kMaxRefinements) {
    const MatrixXd Ac = A - G * S;
    const MatrixXd dS = solve_lyapunov(Ac, care_residual(A, B, Q, R, S));
    const MatrixXd S_new = S + dS;
    const double res_new = relres(S_new);
    ++result.newton_refinements;
    if (!(res_new < res)) break;
    S = S_new;
    res = res_new;
  }
  result.S = S;
  result.K = R_ldlt.solve(B.transpose() * S);
  result.relative_residual = res;
  Eigen::EigenSolver<MatrixXd> cl(A - B * result.K, false);
  result.closed_loop_eigenvalues = cl.eigenvalues();
  if (result.closed_loop_eigenvalues.real().maxCoeff() >= 0.0) {
    std::ostringstream s;
    s << "the Riccati solution does not stabilize A - B K (largest real part "
      << result.closed_loop_eigenvalues.real().maxCoeff()
      << "): a mode of A on the imaginary axis is unobservable through Q";
    throw LqrError(s.str());
  }
  return result;
}

}  // namespace flatflight
