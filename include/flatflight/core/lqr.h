#pragma once
// Continuous-time algebraic Riccati equation and LQR gain (the paper's eqs. 31, 35).
//
//   A' S + S A - S B R^-1 B' S + Q = 0,   K = R^-1 B' S,   u = -K x.
//
// Solved by the matrix sign function of the Hamiltonian H = [[A, -B R^-1 B'], [-Q, -A']]
// (Newton iteration with determinant scaling; Byers 1987), whose stable invariant subspace
// [I; S] gives S, then polished by Newton (Kleinman) steps on the Riccati residual when the
// residual is not yet at round-off. Sizes: A n x n, B n x m, Q n x n, R m x m.

#include <Eigen/Core>

namespace flatflight {

struct LqrResult {
  Eigen::MatrixXd K;                         ///< optimal gain, m x n
  Eigen::MatrixXd S;                         ///< stabilizing Riccati solution, n x n, symmetric
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< eigenvalues of A - B K
  double relative_residual = 0.0;            ///< ||A'S + SA - SBR^-1B'S + Q||_F / ||S||_F
  int sign_iterations = 0;                   ///< Newton iterations of the sign function
  int newton_refinements = 0;                ///< Kleinman polishing steps taken
};

/// Solves the CARE and returns the LQR gain. Throws LqrError naming the broken condition when:
/// sizes disagree; Q is not symmetric positive semidefinite; R is not symmetric positive
/// definite; (A, B) is not stabilizable (names the uncontrollable unstable eigenvalue); the
/// Hamiltonian has eigenvalues on the imaginary axis (a mode on the axis unobservable through Q).
LqrResult linear_quadratic_regulator(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// Riccati residual A'S + SA - SBR^-1B'S + Q (for checks and tests).
Eigen::MatrixXd care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                              const Eigen::MatrixXd& S);

}  // namespace flatflight
