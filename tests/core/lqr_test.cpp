#include "flatflight/core/lqr.h"

#include <Eigen/Eigenvalues>
#include <random>

#include "flatflight/core/control_model.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/tracking_controller.h"
#include "support/matchers.h"

namespace flatflight {
namespace {
using Eigen::MatrixXd;
using testing::AllNear;
using testing::ThrowsWithMessage;

constexpr double kResidualTol = 1e-9;

void expect_valid(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                  const LqrResult& r) {
  EXPECT_LE(care_residual(A, B, Q, R, r.S).norm() / r.S.norm(), kResidualTol);
  EXPECT_LE(r.relative_residual, kResidualTol);
  EXPECT_TRUE(AllNear(r.S, r.S.transpose(), 1e-9 * r.S.norm()));
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(r.S).eigenvalues().minCoeff(), -1e-9);
  EXPECT_TRUE(AllNear(r.K, R.ldlt().solve(B.transpose() * r.S), 1e-9 * (1 + r.K.norm())));
  EXPECT_LT(r.closed_loop_eigenvalues.real().maxCoeff(), 0.0);
  // The reported eigenvalues are those of A - B K.
  Eigen::EigenSolver<MatrixXd> es(A - B * r.K);
  EXPECT_NEAR(es.eigenvalues().real().maxCoeff(), r.closed_loop_eigenvalues.real().maxCoeff(),
              1e-9);
}

TEST(Lqr, DoubleIntegratorAnalyticGain) {
  // x'' = u, Q = diag(q, 0... ): with Q = I, R = 1 the gain is K = [1, sqrt(3)].
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  const LqrResult r = linear_quadratic_regulator(A, B, Q, R);
  EXPECT_NEAR(r.K(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(r.K(0, 1), std::sqrt(3.0), 1e-12);
  // General weights: K = [sqrt(q1/r), sqrt((q2 + 2 sqrt(q1 r))/r)].
  MatrixXd Q2(2, 2), R2(1, 1);
  Q2 << 9, 0, 0, 4;
  R2 << 0.25;
  const LqrResult r2 = linear_quadratic_regulator(A, B, Q2, R2);
  EXPECT_NEAR(r2.K(0, 0), std::sqrt(9 / 0.25), 1e-10);
  EXPECT_NEAR(r2.K(0, 1), std::sqrt((4 + 2 * std::sqrt(9 * 0.25)) / 0.25), 1e-10);
  expect_valid(A, B, Q2, R2, r2);
}

TEST(Lqr, PaperModelWithIntegrator) {
  const ControllerParams p;
  const AugmentedModel m =
      augment_with_integrator(paper_control_model(), integrated_states_selector());
  ASSERT_EQ(m.A_bar.rows(), 11);
  ASSERT_EQ(m.B_bar.cols(), 4);
  const LqrResult r = design_tracking_lqr(p);
  expect_valid(m.A_bar, m.B_bar, lqr_state_weight(p), lqr_input_weight(p), r);
  EXPECT_EQ(r.K.rows(), 4);
  EXPECT_EQ(r.K.cols(), 11);
}

TEST(Lqr, RandomStabilizableSystems) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_int_distribution<int> size(1, 9);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = size(rng), m = std::max(1, size(rng) % (n + 1));
    MatrixXd A(n, n), B(n, m), Cq(n, n), Cr(m, m);
    for (int i = 0; i < A.size(); ++i) A.data()[i] = nd(rng);
    for (int i = 0; i < B.size(); ++i) B.data()[i] = nd(rng);
    for (int i = 0; i < Cq.size(); ++i) Cq.data()[i] = nd(rng);
    for (int i = 0; i < Cr.size(); ++i) Cr.data()[i] = nd(rng);
    const MatrixXd Q = Cq * Cq.transpose() + 0.1 * MatrixXd::Identity(n, n);
    const MatrixXd R = Cr * Cr.transpose() + 0.1 * MatrixXd::Identity(m, m);
    SCOPED_TRACE("trial " + std::to_string(trial) + " n=" + std::to_string(n));
    expect_valid(A, B, Q, R, linear_quadratic_regulator(A, B, Q, R));
  }
}

TEST(Lqr, RejectsBadProblemsWithTheirReason) {
  MatrixXd A(2, 2), B(2, 1), Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  A << 1, 0, 0, 2;  // two unstable modes
  B << 1, 0;        // the second cannot be reached
  EXPECT_TRUE(ThrowsWithMessage<LqrError>([&] { linear_quadratic_regulator(A, B, Q, R); },
                                          "not stabilizable"));
  A << 0, 1, 0, 0;
  B << 0, 1;
  MatrixXd Qbad(2, 2);
  Qbad << 1, 0, 0, -1;
  EXPECT_TRUE(ThrowsWithMessage<LqrError>([&] { linear_quadratic_regulator(A, B, Qbad, R); },
                                          "positive semidefinite"));
  EXPECT_TRUE(ThrowsWithMessage<LqrError>(
      [&] { linear_quadratic_regulator(A, B, Q, MatrixXd::Zero(1, 1)); }, "positive definite"));
  MatrixXd Qasym(2, 2);
  Qasym << 1, 0.5, 0, 1;
  EXPECT_TRUE(ThrowsWithMessage<LqrError>([&] { linear_quadratic_regulator(A, B, Qasym, R); },
                                          "symmetric"));
  EXPECT_TRUE(ThrowsWithMessage<LqrError>(
      [&] { linear_quadratic_regulator(A, B, MatrixXd::Identity(3, 3), R); }, "sizes"));
  // An unstable oscillator (eigenvalues 0.1 +- i) that B cannot reach: the complex branch of the
  // PBH test refuses it, and accepts it once B reaches it.
  MatrixXd Aspin(3, 3), Bspin(3, 1);
  Aspin << 0.1, 1, 0, -1, 0.1, 0, 0, 0, 1;
  Bspin << 0, 0, 1;
  const MatrixXd Q3 = MatrixXd::Identity(3, 3);
  EXPECT_TRUE(ThrowsWithMessage<LqrError>([&] { linear_quadratic_regulator(Aspin, Bspin, Q3, R); },
                                          "eigenvalue 0.1+1i"));
  Bspin << 0, 1, 1;
  expect_valid(Aspin, Bspin, Q3, R, linear_quadratic_regulator(Aspin, Bspin, Q3, R));
  // An undamped oscillator that Q does not see: no stabilizing solution exists.
  MatrixXd Aosc(2, 2);
  Aosc << 0, 1, -1, 0;
  EXPECT_TRUE(ThrowsWithMessage<LqrError>(
      [&] { linear_quadratic_regulator(Aosc, B, MatrixXd::Zero(2, 2), R); }, "imaginary axis"));
  MatrixXd Anan = A;
  Anan(0, 0) = std::nan("");
  EXPECT_TRUE(
      ThrowsWithMessage<LqrError>([&] { linear_quadratic_regulator(Anan, B, Q, R); }, "finite"));
}

}  // namespace
}  // namespace flatflight
