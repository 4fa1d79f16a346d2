#include "flatflight/core/min_snap_trajectory.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight {
namespace {

constexpr int kCoeffs = 8;    // degree 7
constexpr int kMaxDeriv = 6;  // continuity order at interior waypoints

// d^k/dtau^k of tau^j at tau: j!/(j-k)! tau^(j-k).
double monomial_derivative(int j, int k, double tau) {
  if (k > j) return 0.0;
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= j - i;
  return f * std::pow(tau, j - k);
}

}  // namespace

std::string WaypointParams::validate() const {
  if (waypoints_ned_m.size() < 2)
    return "waypoints_ned_m: " + std::to_string(waypoints_ned_m.size()) +
           " waypoints is not allowed: need at least 2";
  // The dense solve is cubic in the number of segments: 200 waypoints take about 1.4 s.
  if (waypoints_ned_m.size() > kMaxWaypoints)
    return "waypoints_ned_m: " + std::to_string(waypoints_ned_m.size()) +
           " waypoints is not allowed: at most " + std::to_string(kMaxWaypoints);
  for (size_t i = 0; i < waypoints_ned_m.size(); ++i)
    if (!waypoints_ned_m[i].allFinite())
      return "waypoints_ned_m[" + std::to_string(i) + "] must be finite";
  if (!segment_s.empty()) {
    if (segment_s.size() + 1 != waypoints_ned_m.size())
      return "segment_s: " + std::to_string(segment_s.size()) +
             " durations is not allowed: need one per segment (" +
             std::to_string(waypoints_ned_m.size() - 1) + ")";
    for (size_t i = 0; i < segment_s.size(); ++i)
      if (auto m = check_positive("segment_s[" + std::to_string(i) + "]", segment_s[i]); !m.empty())
        return m;
  } else {
    if (auto m = check_positive("speed_mps", speed_mps); !m.empty()) return m;
    for (size_t i = 0; i + 1 < waypoints_ned_m.size(); ++i)
      if ((waypoints_ned_m[i + 1] - waypoints_ned_m[i]).norm() == 0.0)
        return "waypoints_ned_m[" + std::to_string(i + 1) +
               "] repeats the one before: give segment_s to hold a point";
  }
  if (heading.mode == HeadingProfile::Mode::kRotating)
    return "heading 'rotating' is not defined for waypoints; use 'constant' or 'rate'";
  if (!std::isfinite(heading.psi0_rad) || !std::isfinite(heading.rate_radps))
    return "heading.psi0_rad and heading.rate_radps must be finite";
  return {};
}

MinSnapTrajectory::MinSnapTrajectory(const WaypointParams& params) : params_(params) {
  if (auto m = params.validate(); !m.empty()) throw ConfigError("waypoints: " + m);
  const auto& w = params_.waypoints_ned_m;
  const int m = static_cast<int>(w.size()) - 1;
  std::vector<double> T(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i)
    T[static_cast<size_t>(i)] =
        params_.segment_s.empty()
            ? (w[static_cast<size_t>(i) + 1] - w[static_cast<size_t>(i)]).norm() / params_.speed_mps
            : params_.segment_s[static_cast<size_t>(i)];
  knots_.assign(1, 0.0);
  for (double Ti : T) knots_.push_back(knots_.back() + Ti);

  // Unknowns: segment i's coefficients at rows 8i..8i+7. Rows of the system, scaled to dt:
  // derivative k of segment i at tau is monomial_derivative / T_i^k.
  const int n = kCoeffs * m;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 3);
  int row = 0;
  auto put = [&](int seg, int k, double tau, double sign) {
    const double scale = std::pow(T[static_cast<size_t>(seg)], -k);
    for (int j = 0; j < kCoeffs; ++j)
      A(row, kCoeffs * seg + j) += sign * scale * monomial_derivative(j, k, tau);
  };
  for (int i = 0; i < m; ++i) {  // waypoints at both ends of each segment
    put(i, 0, 0.0, 1.0);
    b.row(row++) = w[static_cast<size_t>(i)].transpose();
    put(i, 0, 1.0, 1.0);
    b.row(row++) = w[static_cast<size_t>(i) + 1].transpose();
  }
  for (int k = 1; k <= 3; ++k) {  // at rest at both ends
    put(0, k, 0.0, 1.0);
    ++row;
    put(m - 1, k, 1.0, 1.0);
    ++row;
  }
  for (int i = 0; i + 1 < m; ++i)  // derivatives 1..6 continuous at interior waypoints
    for (int k = 1; k <= kMaxDeriv; ++k) {
      put(i, k, 1.0, 1.0);
      put(i + 1, k, 0.0, -1.0);
      ++row;
    }
  const Eigen::MatrixXd c = A.fullPivLu().solve(b);
  coeffs_.resize(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) coeffs_[static_cast<size_t>(i)] = c.middleRows<kCoeffs>(kCoeffs * i);
}

FlatOutput MinSnapTrajectory::sample(double t) const {
  FlatOutput y;
  y.t_s = t;
  y.psi_rad = params_.heading.psi0_rad;
  if (params_.heading.mode == HeadingProfile::Mode::kRate) {
    y.psi_rad += params_.heading.rate_radps * t;
    y.psi_rate_radps = params_.heading.rate_radps;
  }
  if (!(t > 0.0)) {
    y.p_ned_m = params_.waypoints_ned_m.front();
    return y;
  }
  if (t >= knots_.back()) {
    y.p_ned_m = params_.waypoints_ned_m.back();
    return y;
  }
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  const size_t seg = static_cast<size_t>(it - knots_.begin()) - 1;
  const double Ti = knots_[seg + 1] - knots_[seg], tau = (t - knots_[seg]) / Ti;
  const Eigen::Matrix<double, 8, 3>& c = coeffs_[seg];
  Vec3* out[5] = {&y.p_ned_m, &y.v_ned_mps, &y.a_ned_mps2, &y.j_ned_mps3, &y.s_ned_mps4};
  for (int k = 0; k <= 4; ++k) {
    Vec3 v = Vec3::Zero();
    for (int j = kCoeffs - 1; j >= k; --j) {  // Horner in tau on the k-th derivative
      double f = 1.0;
      for (int i = 0; i < k; ++i) f *= j - i;
      v = v * tau + f * c.row(j).transpose();
    }
    *out[k] = v / std::pow(Ti, k);
  }
  return y;
}

double MinSnapTrajectory::snap_cost() const {
  // Integral over tau in [0, 1] of (p''''(tau) / T^4)^2 T dtau, exactly (Gauss-Legendre, 4 points
  // integrate the degree-6 squared snap exactly).
  const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                       0.8611363115940526};
  const double wq[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                        0.3478548451374538};
  double cost = 0.0;
  for (size_t s = 0; s < coeffs_.size(); ++s) {
    const double Ti = knots_[s + 1] - knots_[s];
    for (int q = 0; q < 4; ++q) {
      const FlatOutput y = sample(knots_[s] + Ti * 0.5 * (x[q] + 1.0));
      cost += 0.5 * Ti * wq[q] * y.s_ned_mps4.squaredNorm();
    }
  }
  return cost;
}

}  // namespace flatflight
