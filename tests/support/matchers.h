#pragma once
// Shared tolerances and matchers for the flatflight tests.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>

namespace flatflight::testing {

/// Round-off level for double arithmetic on O(1) quantities.
constexpr double kRoundOff = 1e-12;
/// The round-trip tolerance of the acceptance criteria.
constexpr double kRoundTripTol = 1e-9;

/// ||a - b||_inf <= tol, with both matrices printed on failure.
template <class A, class B>
::testing::AssertionResult AllNear(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                                   double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "sizes differ";
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  Eigen::IOFormat f(Eigen::FullPrecision, 0, ", ", "; ", "", "", "[", "]");
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << tol
                                       << "\n a = " << a.format(f) << "\n b = " << b.format(f);
}

/// The callable throws E and its message contains `needle`.
template <class E, class F>
::testing::AssertionResult ThrowsWithMessage(F&& f, const std::string& needle) {
  try {
    f();
  } catch (const E& e) {
    const std::string what = e.what();
    if (what.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "message '" << what << "' lacks '" << needle << "'";
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace flatflight::testing
