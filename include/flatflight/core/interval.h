#pragma once
// Interval arithmetic for bounds that cannot miss a peak: every operation returns an interval
// that holds the result for every choice of its arguments within theirs (Moore 1966). Rounding
// is to nearest, not outward: a bound may sit an ulp inside the exact one, well below the
// relative 1e-4 to which the checks that use it resolve a peak (feasibility.h).
//
// An interval with a singular operation (a division by an interval holding 0) is the whole
// line, [-inf, inf]: a caller subdivides until it is not.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "flatflight/core/assert.h"

namespace flatflight {

struct Interval {
  double lo = 0.0, hi = 0.0;
  constexpr Interval() = default;
  constexpr Interval(double x) : lo(x), hi(x) {}  // NOLINT: a point is an interval
  constexpr Interval(double l, double h) : lo(l), hi(h) {}
  double mid() const { return 0.5 * (lo + hi); }
  double width() const { return hi - lo; }
  bool contains(double x) const { return lo <= x && x <= hi; }
  bool bounded() const { return std::isfinite(lo) && std::isfinite(hi); }
  static Interval entire() {
    const double inf = std::numeric_limits<double>::infinity();
    return {-inf, inf};
  }
};

inline Interval hull(Interval a, Interval b) {
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}
inline Interval operator+(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline Interval operator-(Interval a, Interval b) { return {a.lo - b.hi, a.hi - b.lo}; }
inline Interval operator-(Interval a) { return {-a.hi, -a.lo}; }
inline Interval operator*(Interval a, Interval b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  // Finite products (the sum is a NaN only with one, or with both infinities): the least and
  // greatest, without the per-product test below (the bounds' inner loop multiplies).
  if (!std::isnan(p[0] + p[1] + p[2] + p[3]))
    return {std::min(std::min(p[0], p[1]), std::min(p[2], p[3])),
            std::max(std::max(p[0], p[1]), std::max(p[2], p[3]))};
  // 0 * inf (a point 0 times the whole line) is 0, not NaN.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : p) {
    if (std::isnan(x)) x = 0.0;
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
  return {lo, hi};
}
inline Interval operator/(Interval a, Interval b) {
  if (b.lo <= 0.0 && b.hi >= 0.0) return Interval::entire();
  return a * Interval(1.0 / b.hi, 1.0 / b.lo);
}
/// x^2, tighter than x * x (which forgets that both factors are the same x).
inline Interval sq(Interval a) {
  const double l = a.lo * a.lo, h = a.hi * a.hi;
  if (a.lo <= 0.0 && a.hi >= 0.0) return {0.0, std::max(l, h)};
  return {std::min(l, h), std::max(l, h)};
}
/// sqrt over the interval's non-negative part (precondition: hi >= 0).
inline Interval sqrt(Interval a) { return {std::sqrt(std::max(0.0, a.lo)), std::sqrt(a.hi)}; }
inline Interval abs(Interval a) {
  if (a.lo >= 0.0) return a;
  if (a.hi <= 0.0) return -a;
  return {0.0, std::max(-a.lo, a.hi)};
}

/// sin over the interval: the ends, and +-1 where a crest or trough lies inside.
inline Interval sin(Interval a) {
  if (!(a.width() < 2.0 * M_PI)) return {-1.0, 1.0};
  double lo = std::min(std::sin(a.lo), std::sin(a.hi)),
         hi = std::max(std::sin(a.lo), std::sin(a.hi));
  // Crests at pi/2 + 2 pi k, troughs at -pi/2 + 2 pi k.
  if (std::ceil((a.lo - M_PI / 2) / (2 * M_PI)) <= std::floor((a.hi - M_PI / 2) / (2 * M_PI)))
    hi = 1.0;
  if (std::ceil((a.lo + M_PI / 2) / (2 * M_PI)) <= std::floor((a.hi + M_PI / 2) / (2 * M_PI)))
    lo = -1.0;
  return {lo, hi};
}
inline Interval cos(Interval a) { return sin(a + Interval(M_PI / 2)); }

/// A vector of intervals: a box in R^3.
using IVec3 = std::array<Interval, 3>;
inline IVec3 operator+(const IVec3& a, const IVec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline IVec3 operator-(const IVec3& a, const IVec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline IVec3 operator*(Interval s, const IVec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline IVec3 operator/(const IVec3& a, Interval s) {
  if (s.lo <= 0.0 && s.hi >= 0.0)
    return {Interval::entire(), Interval::entire(), Interval::entire()};
  const Interval inverse(1.0 / s.hi, 1.0 / s.lo);  // once for the three (as a / s does it)
  return {a[0] * inverse, a[1] * inverse, a[2] * inverse};
}
inline Interval dot(const IVec3& a, const IVec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline IVec3 cross(const IVec3& a, const IVec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Interval squared_norm(const IVec3& a) { return sq(a[0]) + sq(a[1]) + sq(a[2]); }
inline Interval norm(const IVec3& a) { return sqrt(squared_norm(a)); }
inline IVec3 hull(const IVec3& a, const IVec3& b) {
  return {hull(a[0], b[0]), hull(a[1], b[1]), hull(a[2], b[2])};
}

namespace detail {
// C(k, i) / C(n, i) for i <= k <= n < N: [n][k][i].
template <std::size_t N>
using BernsteinTable = std::array<std::array<std::array<double, N>, N>, N>;
template <std::size_t N>
constexpr BernsteinTable<N> bernstein_table() {
  BernsteinTable<N> t{};
  for (std::size_t n = 0; n < N; ++n)
    for (std::size_t k = 0; k <= n; ++k) {
      double ck_i = 1.0, cn_i = 1.0;  // C(k, i), C(n, i)
      for (std::size_t i = 0; i <= k; ++i) {
        t[n][k][i] = ck_i / cn_i;
        ck_i = ck_i * static_cast<double>(k - i) / static_cast<double>(i + 1);
        cn_i = cn_i * static_cast<double>(n - i) / static_cast<double>(i + 1);
      }
    }
  return t;
}
template <std::size_t N>
inline constexpr BernsteinTable<N> kBernsteinTable = bernstein_table<N>();

// bernstein_coefficients for n1 coefficients known to the compiler (its loops unrolled).
template <std::size_t N, std::size_t n1>
std::array<double, N> bernstein_fixed(const std::array<double, N>& c, double u0, double u1) {
  static_assert(n1 >= 1 && n1 <= N);
  // q(x) = p(u0 + h x): the Taylor shift to u0 (repeated synthetic division), then scaling.
  // A whole segment (u0 = 0, u1 = 1: the first box of each) needs neither.
  std::array<double, N> q{};
  for (std::size_t i = 0; i < n1; ++i) q[i] = c[i];
  if (u0 != 0.0)
    for (std::size_t k = 0; k + 1 < n1; ++k)
      for (std::size_t i = n1 - 1; i > k; --i) q[i - 1] += u0 * q[i];
  const double h = u1 - u0;
  if (h != 1.0) {
    double hp = 1.0;
    for (std::size_t i = 0; i < n1; ++i, hp *= h) q[i] *= hp;
  }
  // b_k = sum_{i <= k} C(k, i) / C(n, i) q_i.
  constexpr std::size_t n = n1 - 1;
  const auto& ratio = kBernsteinTable<N>[n];
  std::array<double, N> b{};
  b[0] = q[0];
  for (std::size_t k = 1; k <= n; ++k) {
    double sum = 0.0;
    for (std::size_t i = 0; i <= k; ++i) sum += ratio[k][i] * q[i];
    b[k] = sum;
  }
  return b;
}

template <std::size_t N, std::size_t... I>
std::array<double, N> bernstein_dispatch(const std::array<double, N>& c, std::size_t n1, double u0,
                                         double u1, std::index_sequence<I...>) {
  using Fn = std::array<double, N> (*)(const std::array<double, N>&, double, double);
  static constexpr Fn kFns[] = {&bernstein_fixed<N, I + 1>...};
  return kFns[n1 - 1](c, u0, u1);
}
}  // namespace detail

/// The Bernstein coefficients on [u0, u1] of the polynomial sum_i c[i] u^i, i < n_coeffs (degree
/// n = n_coeffs - 1): b[k], k <= n, the coefficients of q(x) = p(u0 + (u1 - u0) x) in the
/// Bernstein basis of degree n on x in [0, 1]. Precondition: 1 <= n_coeffs <= N <= 16.
template <std::size_t N>
std::array<double, N> bernstein_coefficients(const std::array<double, N>& c, std::size_t n_coeffs,
                                             double u0, double u1) {
  static_assert(N <= 16);
  return detail::bernstein_dispatch(c, n_coeffs, u0, u1, std::make_index_sequence<N>());
}

/// The coefficients of the k-th derivative of sum_i c[i] u^i (i < n_coeffs): (m + k)! / m!
/// c[m + k] for m < n_coeffs - k, zero above.
template <std::size_t N>
std::array<double, N> derivative_coefficients(const std::array<double, N>& c, std::size_t n_coeffs,
                                              std::size_t k) {
  std::array<double, N> d{};
  for (std::size_t m = 0; m + k < std::min(n_coeffs, N); ++m) {
    double f = 1.0;  // (m + k)! / m!
    for (std::size_t i = 1; i <= k; ++i) f *= static_cast<double>(m + i);
    d[m] = c[m + k] * f;
  }
  return d;
}

/// The range of the polynomial sum_i c[i] u^i (degree n = size - 1) over u in [u0, u1]: the
/// least and greatest of its Bernstein coefficients on that interval, which hold the curve
/// (convex hull property) and converge to its range quadratically as the interval shrinks.
/// Precondition: n <= 15.
template <std::size_t N>
Interval polynomial_range(const std::array<double, N>& c, std::size_t n_coeffs, double u0,
                          double u1) {
  const std::size_t n1 = std::min(n_coeffs, N);
  if (n1 == 0) return {0.0, 0.0};
  const std::array<double, N> b = bernstein_coefficients(c, n1, u0, u1);
  double lo = b[0], hi = b[0];
  for (std::size_t k = 1; k < n1; ++k) lo = std::min(lo, b[k]), hi = std::max(hi, b[k]);
  return {lo, hi};
}

/// The ranges over u in [u0, u1] of the polynomial sum_i c[i] u^i (i < n_coeffs) and its
/// derivatives: out[k] holds d^k p / du^k for k <= kmax (out has kmax + 1 elements). The
/// same bounds as polynomial_range of each derivative's coefficients (a derivative's Bernstein
/// coefficients are n (n-1) ... (n-k+1) / h^k times the k-th differences of p's, h = u1 - u0),
/// from one Taylor shift and one conversion instead of one per derivative. The differences of
/// nearly equal coefficients lose digits as 2^k / h^k: each bound is widened by that rounding
/// (about 2^k + n ulps of the largest coefficient, times the scale, times 4), and on an interval
/// narrower than kMinDifferenceWidth (where a fourth difference would lose 2^24 ulps) each
/// derivative is converted on its own.
/// bernstein, when given, receives for k < kb <= kmax + 1 the Bernstein coefficients on [u0, u1]
/// of the k-th derivative (bernstein[k][i], i <= n - k; zeros above, and all zeros for
/// n_coeffs = 0), for bounds of products of them (bernstein_sum_of_squares). They are unpadded:
/// a first difference on an interval of at least kMinDifferenceWidth loses at most 2 (n + 2) / h
/// ulps of the largest coefficient, as the ranges' padding allows.
inline constexpr double kMinDifferenceWidth = 1.0 / 8.0;
template <std::size_t N>
void derivative_ranges(const std::array<double, N>& c, std::size_t n_coeffs, double u0, double u1,
                       std::size_t kmax, Interval* out, std::array<double, N>* bernstein = nullptr,
                       std::size_t kb = 0) {
  const std::size_t n1 = std::min(n_coeffs, N);
  const double h = u1 - u0;
  if (n1 == 0 || !(h >= kMinDifferenceWidth)) {
    for (std::size_t k = 0; k < kb; ++k)
      bernstein[k] = n1 > k
                         ? bernstein_coefficients(derivative_coefficients(c, n1, k), n1 - k, u0, u1)
                         : std::array<double, N>{};
    for (std::size_t k = 0; k <= kmax; ++k)
      out[k] = polynomial_range(derivative_coefficients(c, n1, k), n1 > k ? n1 - k : 0, u0, u1);
    return;
  }
  std::array<double, N> b = bernstein_coefficients(c, n1, u0, u1);
  const std::size_t n = n1 - 1;
  double largest = 0.0;
  for (std::size_t i = 0; i <= n; ++i) largest = std::max(largest, std::abs(b[i]));
  double scale = 1.0;                        // n! / (n - k)! / h^k
  double ulps = static_cast<double>(n + 2);  // 2^k + n + 1
  for (std::size_t k = 0; k <= kmax; ++k) {
    if (k > n) {
      out[k] = {0.0, 0.0};
      continue;
    }
    double lo = b[0], hi = b[0];
    for (std::size_t i = 1; i + k <= n; ++i) lo = std::min(lo, b[i]), hi = std::max(hi, b[i]);
    const double pad =
        k == 0 ? 0.0 : 4.0 * ulps * std::numeric_limits<double>::epsilon() * largest * scale;
    out[k] = {lo * scale - pad, hi * scale + pad};
    if (k < kb) {
      bernstein[k] = {};
      for (std::size_t i = 0; i + k <= n; ++i) bernstein[k][i] = b[i] * scale;
    }
    for (std::size_t i = 0; i + k < n; ++i) b[i] = b[i + 1] - b[i];
    scale *= static_cast<double>(n - k) / h;
    ulps += static_cast<double>(std::size_t{1} << k);
  }
}

namespace detail {
// C(n, k) for n < M.
template <std::size_t M>
constexpr std::array<std::array<double, M>, M> binomial_table() {
  std::array<std::array<double, M>, M> t{};
  for (std::size_t n = 0; n < M; ++n) {
    t[n][0] = 1.0;
    for (std::size_t k = 1; k <= n; ++k) t[n][k] = t[n - 1][k - 1] + (k < n ? t[n - 1][k] : 0.0);
  }
  return t;
}
inline constexpr auto kBinomial = binomial_table<31>();
}  // namespace detail

/// The range over x in [0, 1] of sum_a p_a(x)^2 for the `count` polynomials p_a of degree n =
/// n_coeffs - 1 given by their Bernstein coefficients b[a * stride] (as bernstein_coefficients
/// returns them): the least and greatest Bernstein coefficients of the sum in degree 2n,
///   c_k = sum_a sum_{i + j = k} C(n, i) C(n, j) / C(2n, k) b[a][i] b[a][j].
/// The weights of each c_k add up to 1 (Vandermonde), so c_k lies within the squares' hull, and
/// the range is that of the components' box at worst, and exact where the sum's extremes are
/// (the speed |v|^2 of a path: each axis's peak at another time does not add up as in the
/// box's norm). Precondition: n_coeffs <= N <= 16, count <= 3.
template <std::size_t N>
Interval bernstein_sum_of_squares(const std::array<double, N>* b, std::size_t count,
                                  std::size_t n_coeffs, std::size_t stride = 1) {
  static_assert(N <= 16);
  if (n_coeffs == 0) return {0.0, 0.0};
  const std::size_t n = n_coeffs - 1;
  const auto& C = detail::kBinomial;
  std::array<std::array<double, N>, 3> w{};  // C(n, i) b[a][i]
  FF_DEMAND(count <= 3);
  for (std::size_t a = 0; a < count; ++a)
    for (std::size_t i = 0; i <= n; ++i) w[a][i] = C[n][i] * b[a * stride][i];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k <= 2 * n; ++k) {
    double sum = 0.0;
    for (std::size_t i = k > n ? k - n : 0; i <= std::min(k, n); ++i)
      for (std::size_t a = 0; a < count; ++a) sum += w[a][i] * w[a][k - i];
    sum /= C[2 * n][k];
    lo = std::min(lo, sum), hi = std::max(hi, sum);
  }
  return {std::max(lo, 0.0), hi};
}

}  // namespace flatflight
