#pragma once
// The minimum-snap problem through fixed knots, solved exactly in O(m) for m segments.
//
// Each segment i (duration T_i) and column (an axis, or the heading) is a degree-7 polynomial,
// determined by its position, velocity, acceleration and jerk at both ends. The knots' positions
// are given; each knot's derivatives 1-3 are either fixed or free. The cost
//   J = sum_i integral_0^T_i |p''''(t)|^2 dt = sum_i T_i^-7 s_i^T M s_i,
// with s_i the segment's 8 end values in normalised time tau = t / T_i (T^k p^(k), k = 0..3 at
// both ends) and M = H^-T Q H^-1 (H: the Hermite matrix of those end values, Q: the squared
// snap integral of tau^j tau^l), is a strictly convex quadratic in the free derivatives. Its
// stationarity, the Euler-Lagrange conditions (continuity of derivatives 4-6 at a knot whose
// derivatives are free), is a symmetric positive-definite block-tridiagonal system with 3 x 3
// blocks per knot: block Cholesky (Thomas) solves it in O(m) time and memory.
//
// Unknowns are scaled per knot, u_k = tau_n^k p^(k) with tau_n the shorter neighbouring segment,
// and the rows and columns of knot n by tau_n^3.5, so that the blocks are O(1) whatever the
// segment times (0.01 s beside 1000 s is solved to 1e-9).
//
// The gradient of the optimal cost with respect to T_i is exact and free: for the optimal
// control problem min integral |u|^2 with p'''' = u, the quantity
//   H_i = -|p''''|^2 + 2 (p^(7).v - p^(6).a + p^(5).j)
// is constant on each segment (its time derivative vanishes for a septic) and dJ*/dT_i = H_i,
// the free-end-time sensitivity of segment i with its end values held (the knots' optimised
// derivatives change J* only to second order: envelope theorem). One segment at rest at both
// ends: H = -(840 d / T^4)^2 = dJ/dT for J = 100800 d^2 / T^7.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace flatflight {

/// At most 4 columns: three axes and the heading.
using KnotValues = Eigen::Matrix<double, 4, Eigen::Dynamic, Eigen::ColMajor, 4, 4>;
using SegmentCoeffs = Eigen::Matrix<double, 8, Eigen::Dynamic, Eigen::ColMajor, 8, 4>;

/// What one knot fixes: row 0 of value is the position (always fixed), row k = 1..3 the k-th
/// derivative [unit / s^k], used where fixed[k - 1] is true.
struct MinSnapKnot {
  std::array<bool, 3> fixed{};
  KnotValues value;
};

struct MinSnapSolution {
  /// Per segment: 8 x columns coefficients of tau^0..tau^7, tau = (t - t_i) / T_i in [0, 1].
  std::vector<SegmentCoeffs> coeffs;
  double cost = 0.0;                  ///< J, summed over the columns [unit^2 / s^7]
  std::vector<double> cost_gradient;  ///< dJ / dT_i, one per segment
  bool ok = false;                    ///< false: the system was not positive definite
};

/// The longest path whose scratch (the solver's, the trajectory's knots) a thread keeps between
/// solves [segments]; a longer one gets scratch of its own, so that a thread does not hold a
/// long path's memory for good.
constexpr std::size_t kKeptScratchSegments = 20000;

/// Precondition: knots.size() == segment_s.size() + 1 >= 2, every T_i > 0 and finite, every
/// knot's value has the same number of columns (1 to 4), the first and last knots fix
/// derivatives 1-3 (otherwise the cost has no unique minimiser).
MinSnapSolution solve_min_snap(const std::vector<MinSnapKnot>& knots,
                               const std::vector<double>& segment_s);

/// Row k: d^k/dtau^k (k = 0..7) of the polynomials at tau = 0, or at tau = 1 when at_end.
SegmentCoeffs septic_end_values(const SegmentCoeffs& c, bool at_end);

/// d^k/dtau^k of the polynomial with coefficients c (one column) at tau.
double septic_derivative(const SegmentCoeffs& c, int column, int k, double tau);

}  // namespace flatflight
