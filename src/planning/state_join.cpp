#include "flatflight/planning/state_join.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "flatflight/core/assert.h"

namespace flatflight {
namespace {

// Coefficients of the polynomial of degree 2n-1 in tau in [0, 1] whose first n derivatives
// (in tau) take the values a (at 0) and b (at 1).
template <int N>
std::array<double, 2 * N> hermite(const std::array<double, N>& a, const std::array<double, N>& b) {
  constexpr int D = 2 * N;
  Eigen::Matrix<double, D, D> M = Eigen::Matrix<double, D, D>::Zero();
  Eigen::Matrix<double, D, 1> rhs;
  for (int k = 0; k < N; ++k) {
    // d^k/dtau^k tau^i = i!/(i-k)! tau^(i-k)
    for (int i = k; i < D; ++i) {
      double f = 1.0;
      for (int m = 0; m < k; ++m) f *= static_cast<double>(i - m);
      if (i == k) M(k, i) = f;
      M(N + k, i) = f;
    }
    rhs(k) = a[k];
    rhs(N + k) = b[k];
  }
  const Eigen::Matrix<double, D, 1> c = M.fullPivLu().solve(rhs);
  std::array<double, D> out{};
  for (int i = 0; i < D; ++i) out[i] = c(i);
  return out;
}

// The value and first `count` derivatives (in tau) of a polynomial.
template <std::size_t D>
void derivatives(const std::array<double, D>& c, double tau, double* d, int count) {
  for (int k = 0; k <= count; ++k) {
    double s = 0.0;
    for (int i = static_cast<int>(D) - 1; i >= k; --i) {
      double f = 1.0;
      for (int m = 0; m < k; ++m) f *= static_cast<double>(i - m);
      s = s * tau + f * c[i];
    }
    d[k] = s;
  }
}

}  // namespace

StateJoin::StateJoin(const FlatOutput& from, const FlatOutput& to, double duration_s)
    : T_(duration_s) {
  FF_DEMAND(duration_s > 0.0 && std::isfinite(duration_s));
  const double T = T_;
  for (int ax = 0; ax < 3; ++ax) {
    const std::array<double, 4> a = {from.p_ned_m(ax), from.v_ned_mps(ax) * T,
                                     from.a_ned_mps2(ax) * T * T, from.j_ned_mps3(ax) * T * T * T};
    const std::array<double, 4> b = {to.p_ned_m(ax), to.v_ned_mps(ax) * T,
                                     to.a_ned_mps2(ax) * T * T, to.j_ned_mps3(ax) * T * T * T};
    c_[ax] = hermite<4>(a, b);
  }
  const double two_pi = 2.0 * std::numbers::pi;
  psi_offset_ = -two_pi * std::round((to.psi_rad - from.psi_rad) / two_pi);
  const std::array<double, 3> ha = {from.psi_rad, from.psi_rate_radps * T,
                                    from.psi_accel_radps2 * T * T};
  const std::array<double, 3> hb = {to.psi_rad + psi_offset_, to.psi_rate_radps * T,
                                    to.psi_accel_radps2 * T * T};
  h_ = hermite<3>(ha, hb);
}

FlatOutput StateJoin::sample(double t_s) const {
  FlatOutput y;
  y.t_s = t_s;
  const bool outside = t_s < 0.0 || t_s > T_;  // held: the position and heading of that end
  const double tau = std::clamp(t_s / T_, 0.0, 1.0);
  const double scale[5] = {1.0, 1.0 / T_, 1.0 / (T_ * T_), 1.0 / (T_ * T_ * T_),
                           1.0 / (T_ * T_ * T_ * T_)};
  double d[5];
  for (int ax = 0; ax < 3; ++ax) {
    derivatives(c_[ax], tau, d, outside ? 0 : 4);
    y.p_ned_m(ax) = d[0];
    if (outside) continue;
    y.v_ned_mps(ax) = d[1] * scale[1];
    y.a_ned_mps2(ax) = d[2] * scale[2];
    y.j_ned_mps3(ax) = d[3] * scale[3];
    y.s_ned_mps4(ax) = d[4] * scale[4];
  }
  double h[3];
  derivatives(h_, tau, h, outside ? 0 : 2);
  y.psi_rad = h[0];
  if (!outside) {
    y.psi_rate_radps = h[1] * scale[1];
    y.psi_accel_radps2 = h[2] * scale[2];
  }
  return y;
}

double join_time_s(const FlatOutput& from, const FlatOutput& to, const JoinLimits& limits) {
  for (double T = 0.2; T < 1e4; T *= 1.1) {
    const StateJoin join(from, to, T);
    bool ok = true;
    for (int i = 0; i <= 200 && ok; ++i) {
      const FlatOutput y = join.sample(T * i / 200.0);
      ok = y.v_ned_mps.norm() <= limits.max_speed_mps &&
           y.a_ned_mps2.norm() <= limits.max_accel_mps2 &&
           std::abs(y.psi_rate_radps) <= limits.max_yaw_rate_radps;
    }
    if (ok) return T;
  }
  return 1e4;
}

}  // namespace flatflight
