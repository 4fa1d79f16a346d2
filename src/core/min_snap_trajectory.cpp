#include "flatflight/core/min_snap_trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "flatflight/core/assert.h"
#include "flatflight/core/banded_matrix.h"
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

// d^k/dtau^k tau^j at tau = 0 and at tau = 1, for the ends of a segment (no pow in the loops).
struct EndDerivatives {
  double at0[kCoeffs][kCoeffs] = {};  // [k][j]
  double at1[kCoeffs][kCoeffs] = {};
  EndDerivatives() {
    for (int k = 0; k < kCoeffs; ++k)
      for (int j = 0; j < kCoeffs; ++j) {
        at0[k][j] = monomial_derivative(j, k, 0.0);
        at1[k][j] = monomial_derivative(j, k, 1.0);
      }
  }
  const double* row(int k, double tau) const { return tau == 0.0 ? at0[k] : at1[k]; }
};
const EndDerivatives kEnds;

// What an interior knot imposes on derivative k = 1..6, given its fixed derivatives 1-3: the
// fixed value on both sides, continuity, or nothing. Fixing derivative k lifts the optimality
// condition of order 7 - k (its boundary term in the variation no longer has to vanish); the
// others are the Euler-Lagrange conditions, continuity up to order 6.
enum class KnotRule { kFixed, kContinuous, kFree };
KnotRule knot_rule(const std::array<std::optional<Vec3>, 4>& fixed, int k) {
  if (k <= 3) return fixed[static_cast<size_t>(k)] ? KnotRule::kFixed : KnotRule::kContinuous;
  return fixed[static_cast<size_t>(7 - k)] ? KnotRule::kFree : KnotRule::kContinuous;
}

// x^k for k = 0..7.
std::array<double, kCoeffs> powers(double x) {
  std::array<double, kCoeffs> p{};
  p[0] = 1.0;
  for (int k = 1; k < kCoeffs; ++k) p[static_cast<size_t>(k)] = p[static_cast<size_t>(k) - 1] * x;
  return p;
}

}  // namespace

std::string WaypointParams::validate() const {
  if (!constraints.empty()) {
    if (constraints.size() != waypoints_ned_m.size())
      return "waypoint constraints: " + std::to_string(constraints.size()) +
             " is not allowed: need one per waypoint (" + std::to_string(waypoints_ned_m.size()) +
             ") or none";
    for (size_t i = 0; i < constraints.size(); ++i) {
      const auto& c = constraints[i];
      const std::string key = "waypoints_ned_m[" + std::to_string(i) + "]";
      if (auto m = check_range(key + ".hold_s", c.hold_s, 0.0, 1e5, "must be in [0, 1e5] s");
          !m.empty())
        return m;
      if (c.velocity_ned_mps) {
        if (!c.velocity_ned_mps->allFinite()) return key + ".velocity_ned_mps must be finite";
        if (c.stop || c.hold_s > 0.0)
          return key + ": a velocity is not allowed at a stop (stop or hold_s): it rests there";
        if (i == 0 || i + 1 == constraints.size())
          return key + ".velocity_ned_mps is not allowed: the path starts and ends at rest";
      }
    }
  }
  if (waypoints_ned_m.size() < 2)
    return "waypoints_ned_m: " + std::to_string(waypoints_ned_m.size()) +
           " waypoints is not allowed: need at least 2";
  // The banded solve is linear in the number of segments: about 200 MB at the limit.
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
  } else if (auto m = check_positive("speed_mps", speed_mps); !m.empty()) {
    return m;
  }
  // A repeated point is no way to wait (the path passes it at speed and bows): hold_s is.
  for (size_t i = 0; i + 1 < waypoints_ned_m.size(); ++i)
    if ((waypoints_ned_m[i + 1] - waypoints_ned_m[i]).norm() == 0.0)
      return "waypoints_ned_m[" + std::to_string(i + 1) +
             "] repeats the one before: remove it, or give waypoints_ned_m[" + std::to_string(i) +
             "] a hold_s to wait there";
  if (heading.mode == HeadingProfile::Mode::kRotating)
    return "heading 'rotating' is not defined for waypoints; use 'constant' or 'rate'";
  if (!std::isfinite(heading.psi0_rad) || !std::isfinite(heading.rate_radps))
    return "heading.psi0_rad and heading.rate_radps must be finite";
  return {};
}

MinSnapTrajectory::MinSnapTrajectory(const WaypointParams& params) : params_(params) {
  if (auto m = params.validate(); !m.empty()) throw ConfigError("waypoints: " + m);
  const auto& w = params_.waypoints_ned_m;
  // Knots: the waypoints, a stop waypoint with hold_s twice (a hover segment between).
  std::vector<double> T;
  const std::array<std::optional<Vec3>, 4> free{};
  std::array<std::optional<Vec3>, 4> rest = free;
  for (int k = 1; k <= 3; ++k) rest[static_cast<size_t>(k)] = Vec3::Zero();
  for (size_t i = 0; i < w.size(); ++i) {
    const WaypointConstraint c =
        params_.constraints.empty() ? WaypointConstraint{} : params_.constraints[i];
    if (i > 0)
      T.push_back(params_.segment_s.empty() ? (w[i] - w[i - 1]).norm() / params_.speed_mps
                                            : params_.segment_s[i - 1]);
    auto fixed = c.stop || c.hold_s > 0.0 ? rest : free;
    if (c.velocity_ned_mps) fixed[1] = *c.velocity_ned_mps;
    points_.push_back(w[i]);
    fixed_.push_back(fixed);
    if (c.hold_s > 0.0) {
      points_.push_back(w[i]);
      fixed_.push_back(rest);
      T.push_back(c.hold_s);
    }
  }
  fixed_.front() = rest;  // the ends are at rest
  fixed_.back() = rest;
  const int m = static_cast<int>(T.size());
  knots_.assign(1, 0.0);
  for (double Ti : T) knots_.push_back(knots_.back() + Ti);

  // Unknowns: segment i's 8 coefficients (normalised time tau) at 8i..8i+7. The 8m rows are
  // ordered so that the matrix is banded (kl = ku = 10):
  //   3 rows   start at rest (derivatives 1-3 of segment 0 at tau = 0),
  //   per segment i: 2 rows (its waypoints at tau = 0 and 1), then, at an interior knot,
  //            6 rows: for k = 1..3 either continuity of derivative k (free) or derivative k
  //            of both neighbours equal to the fixed value (2 rows), then the optimality
  //            conditions, continuity of derivatives 4..6 except 7 - k for each fixed k
  //            (the boundary term of the fixed derivative k no longer has to vanish),
  //   3 rows   end at rest.
  // Derivative k of segment i in time is d^k/dtau^k / T_i^k. A continuity row at the knot
  // between T_i and T_{i+1} is multiplied by min(T_i, T_{i+1})^k, so that its time factors
  // (t_ref / T)^k are at most 1 whatever the segment times (unscaled, a 0.01 s segment gave
  // entries of 1e12); a fixed-value or rest row is multiplied by T^k and has none.
  const int n = kCoeffs * m;
  BandedMatrix A(n, 10, 10);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 3);
  int row = 0;
  // put(seg, k, tau, s): row += s (d^k/dtau^k of segment seg at tau, tau = 0 or 1); the time
  // scaling 1 / T^k is folded into s by the caller.
  auto put = [&](int seg, int k, double tau, double s) {
    const double* d = kEnds.row(k, tau);
    for (int j = k; j < kCoeffs; ++j)
      if (d[j] != 0.0) A(row, kCoeffs * seg + j) += s * d[j];
  };
  for (int k = 1; k <= 3; ++k, ++row) put(0, k, 0.0, 1.0);
  for (int i = 0; i < m; ++i) {
    const auto I = static_cast<size_t>(i);
    put(i, 0, 0.0, 1.0);
    b.row(row++) = points_[I].transpose();
    put(i, 0, 1.0, 1.0);
    b.row(row++) = points_[I + 1].transpose();
    if (i + 1 == m) break;
    const double Ti = T[I], Tn = T[I + 1];
    const double t_ref = std::min(Ti, Tn);
    const auto left = powers(t_ref / Ti), right = powers(t_ref / Tn);
    const auto& fixed = fixed_[I + 1];
    for (int k = 1; k <= kMaxDeriv; ++k) {
      const auto K = static_cast<size_t>(k);
      switch (knot_rule(fixed, k)) {
        case KnotRule::kFixed:
          put(i, k, 1.0, 1.0);
          b.row(row++) = (*fixed[K] * std::pow(Ti, k)).transpose();
          put(i + 1, k, 0.0, 1.0);
          b.row(row++) = (*fixed[K] * std::pow(Tn, k)).transpose();
          break;
        case KnotRule::kContinuous:
          put(i, k, 1.0, left[K]);
          put(i + 1, k, 0.0, -right[K]);
          ++row;
          break;
        case KnotRule::kFree:
          break;
      }
    }
  }
  for (int k = 1; k <= 3; ++k, ++row) put(m - 1, k, 1.0, 1.0);
  FF_DEMAND(row == n);
  if (!A.solve(b))
    throw ConfigError("waypoints: the minimum-snap system is singular for these segment times");
  coeffs_.resize(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) coeffs_[static_cast<size_t>(i)] = b.middleRows<kCoeffs>(kCoeffs * i);
  verify(T);
}

void MinSnapTrajectory::verify(const std::vector<double>& T) const {
  // The solve is checked, never trusted: every knot is reached, each fixed derivative has its
  // value and every imposed continuity holds (derivative k scaled by min(T_i, T_{i+1})^k),
  // and the ends are at rest, to 1e-9 relative to the scale below. Otherwise a wrong
  // reference would fly.
  const auto& w = points_;
  // Scale: the path's size and the largest normalised coefficient (a scaled derivative
  // T^k d^k p / dt^k is a sum of at most 8 coefficients times 7!/(7-k)!).
  double size = 1.0;
  for (const Vec3& p : w) size = std::max(size, p.cwiseAbs().maxCoeff());
  for (const auto& c : coeffs_) size = std::max(size, c.cwiseAbs().maxCoeff());
  const double tol = 1e-9 * size;
  // T^k d^k p / dt^k of segment seg at tau = 0 or 1 (derivative k in normalised time).
  auto scaled = [&](std::size_t seg, int k, double tau) {
    const double* d = kEnds.row(k, tau);
    Vec3 v = Vec3::Zero();
    for (int j = k; j < kCoeffs; ++j) v += d[j] * coeffs_[seg].row(j).transpose();
    return v;
  };
  auto fail = [&](std::size_t i, const std::string& what, double error) {
    std::ostringstream s;
    s << "waypoints: the minimum-snap solve missed knot " << i << " (" << what << " off by "
      << error << ") with segment_s " << T[i == 0 ? 0 : i - 1];
    if (i > 0 && i < T.size()) s << " and " << T[i];
    s << " s around it; segment times this different cannot be solved accurately: make them "
         "closer";
    throw ConfigError(s.str());
  };
  for (std::size_t i = 0; i < T.size(); ++i) {
    const double e0 = (scaled(i, 0, 0.0) - w[i]).norm();
    const double e1 = (scaled(i, 0, 1.0) - w[i + 1]).norm();
    if (!(e0 <= tol)) fail(i, "position", e0);
    if (!(e1 <= tol)) fail(i + 1, "position", e1);
    if (i + 1 < T.size()) {
      const double t_ref = std::min(T[i], T[i + 1]);
      const auto left = powers(t_ref / T[i]), right = powers(t_ref / T[i + 1]);
      const auto& fixed = fixed_[i + 1];
      for (int k = 1; k <= kMaxDeriv; ++k) {
        const auto K = static_cast<size_t>(k);
        const KnotRule rule = knot_rule(fixed, k);
        double e = 0.0;
        switch (rule) {
          case KnotRule::kFixed:
            e = std::max((scaled(i, k, 1.0) - *fixed[K] * std::pow(T[i], k)).norm(),
                         (scaled(i + 1, k, 0.0) - *fixed[K] * std::pow(T[i + 1], k)).norm());
            break;
          case KnotRule::kContinuous:
            e = (scaled(i, k, 1.0) * left[K] - scaled(i + 1, k, 0.0) * right[K]).norm();
            break;
          case KnotRule::kFree:
            break;
        }
        if (!(e <= tol))
          fail(i + 1,
               (rule == KnotRule::kFixed ? "fixed derivative " : "derivative ") + std::to_string(k),
               e);
      }
    }
  }
  for (int k = 1; k <= 3; ++k) {
    const double e0 = scaled(0, k, 0.0).norm();
    const double e1 = scaled(T.size() - 1, k, 1.0).norm();
    if (!(e0 <= tol)) fail(0, "rest, derivative " + std::to_string(k), e0);
    if (!(e1 <= tol)) fail(T.size(), "rest, derivative " + std::to_string(k), e1);
  }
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
