#include "flatflight/planning/min_snap_trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "flatflight/core/assert.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight {
namespace {
// A number for a message, to 4 significant digits.
std::string g4(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

// The shorter turn from a to b, added to a (b - a wrapped to [-pi, pi)).
double shorter_turn(double a, double b) {
  const double d = std::remainder(b - a, 2.0 * std::numbers::pi);
  return a + d;
}

double power(double x, int k) {
  double p = 1.0;
  for (int i = 0; i < k; ++i) p *= x;
  return p;
}

}  // namespace

std::string WaypointParams::validate(bool times_allocated) const {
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
  // The solve is linear in the number of segments: `flatflight plan` of 100,001 waypoints
  // peaks at 145 MB.
  if (waypoints_ned_m.size() > kMaxWaypoints)
    return "waypoints_ned_m: " + std::to_string(waypoints_ned_m.size()) +
           " waypoints is not allowed: at most " + std::to_string(kMaxWaypoints);
  for (size_t i = 0; i < waypoints_ned_m.size(); ++i) {
    const Vec3& p = waypoints_ned_m[i];
    if (!p.allFinite()) return "waypoints_ned_m[" + std::to_string(i) + "] must be finite";
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate_m)
      return "waypoints_ned_m[" + std::to_string(i) + "] = [" + g4(p.x()) + ", " + g4(p.y()) +
             ", " + g4(p.z()) +
             "] m is not allowed: every coordinate must be within +-1e5 m of the origin";
  }
  const std::string segment_rule = "must be in [1e-9, 1e5] s";
  if (times_allocated) {
    // the allocation's times are checked when its path is built
  } else if (!segment_s.empty()) {
    if (segment_s.size() + 1 != waypoints_ned_m.size())
      return "segment_s: " + std::to_string(segment_s.size()) +
             " durations is not allowed: need one per segment (" +
             std::to_string(waypoints_ned_m.size() - 1) + ")";
    for (size_t i = 0; i < segment_s.size(); ++i)
      if (auto m = check_range("segment_s[" + std::to_string(i) + "]", segment_s[i], kMinSegment_s,
                               kMaxSegment_s, segment_rule);
          !m.empty())
        return m;
  } else if (auto m = check_positive("speed_mps", speed_mps); !m.empty()) {
    return m;
  } else {
    for (size_t i = 0; i + 1 < waypoints_ned_m.size(); ++i) {
      const double d = (waypoints_ned_m[i + 1] - waypoints_ned_m[i]).norm();
      const double t = d / speed_mps;
      if (d > 0.0 && !(t >= kMinSegment_s && t <= kMaxSegment_s))
        return "speed_mps = " + g4(speed_mps) + " is not allowed: the " + g4(d) +
               " m from waypoint " + std::to_string(i) + " to " + std::to_string(i + 1) +
               " would take " + g4(t) + " s, and each segment " + segment_rule;
    }
  }
  // A repeated point is no way to wait (the path passes it at speed and bows): hold_s is.
  for (size_t i = 0; i + 1 < waypoints_ned_m.size(); ++i)
    if ((waypoints_ned_m[i + 1] - waypoints_ned_m[i]).norm() == 0.0)
      return "waypoints_ned_m[" + std::to_string(i + 1) +
             "] repeats the one before: remove it, or give waypoints_ned_m[" + std::to_string(i) +
             "] a hold_s to wait there";
  if (heading.mode == HeadingProfile::Mode::kRotating)
    return "heading 'rotating' is not defined for waypoints; use constant, rate, waypoints or "
           "along_path";
  for (size_t i = 0; i < constraints.size(); ++i) {
    const auto& psi = constraints[i].psi_rad;
    if (psi && !std::isfinite(*psi))
      return "waypoints_ned_m[" + std::to_string(i) + "].psi_rad must be finite";
    if (psi && heading.mode != HeadingProfile::Mode::kWaypoints)
      return "waypoints_ned_m[" + std::to_string(i) +
             "].psi_rad is only used with heading=waypoints";
  }
  if (heading.mode == HeadingProfile::Mode::kWaypoints)
    for (size_t i = 0; i < waypoints_ned_m.size(); ++i)
      if (constraints.empty() || !constraints[i].psi_rad)
        return "waypoints_ned_m[" + std::to_string(i) +
               "] needs a psi_rad: heading=waypoints gives every waypoint a heading";
  if (heading.mode == HeadingProfile::Mode::kAlongPath)
    if (auto m = check_range("heading_min_speed_mps", heading.min_speed_mps, 1e-3, 100.0,
                             "must be in [0.001, 100] m/s");
        !m.empty())
      return m;
  if (!std::isfinite(heading.psi0_rad) || !std::isfinite(heading.rate_radps))
    return "heading.psi0_rad and heading.rate_radps must be finite";
  return {};
}

MinSnapTrajectory::MinSnapTrajectory(const WaypointParams& params)
    : params_(params),
      cos_psi0_(cos(Interval(params.heading.psi0_rad))),
      sin_psi0_(sin(Interval(params.heading.psi0_rad))) {
  if (auto m = params.validate(); !m.empty()) throw ConfigError("waypoints: " + m);
  const auto& w = params_.waypoints_ned_m;
  const bool per_waypoint = params_.heading.mode == HeadingProfile::Mode::kWaypoints;
  // Knots: the waypoints, a stop waypoint with hold_s twice (a hover segment between). Each
  // knot carries the heading too (column 3), solved separately: its own fixed derivatives are
  // the rests only (a waypoint's velocity fixes the position's derivatives, not the heading's).
  // The knots are scratch kept on the thread (a 1,000-segment path's 160 kB, with the solver's
  // own, had the heap grown and trimmed back by the kernel on every solve); the vectors kept
  // are sized once instead of grown by doubling.
  std::size_t holds = 0;
  for (const WaypointConstraint& c : params_.constraints) holds += c.hold_s > 0.0 ? 1 : 0;
  const std::size_t n_knots = w.size() + holds;
  thread_local std::vector<MinSnapKnot> kept;
  std::vector<MinSnapKnot> own;  // a very long path's, not kept
  std::vector<MinSnapKnot>& knots_in = n_knots <= kKeptScratchSegments + 1 ? kept : own;
  knots_in.clear();
  std::vector<MinSnapKnot> heading_knots;  // per_waypoint only
  if (per_waypoint) heading_knots.reserve(n_knots);
  knots_in.reserve(n_knots);
  knot_waypoint_.reserve(n_knots);
  segment_s_.reserve(n_knots);
  knots_.reserve(n_knots);
  auto add_knot = [&](std::size_t i, const std::optional<Vec3>& v, bool rest, double psi) {
    MinSnapKnot k;
    k.value = KnotValues::Zero(4, 3);
    k.value.row(0) = w[i].transpose();
    if (rest) k.fixed = {true, true, true};
    if (v) {
      k.fixed[0] = true;
      k.value.row(1) = v->transpose();
    }
    knots_in.push_back(k);
    if (per_waypoint) {
      MinSnapKnot h;
      h.value = KnotValues::Zero(4, 1);
      h.value(0, 0) = psi;
      if (rest) h.fixed = {true, true, true};
      heading_knots.push_back(h);
    }
    knot_waypoint_.push_back(i);
  };
  double psi = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const WaypointConstraint c =
        params_.constraints.empty() ? WaypointConstraint{} : params_.constraints[i];
    if (per_waypoint) psi = i == 0 ? *c.psi_rad : shorter_turn(psi, *c.psi_rad);
    if (i > 0)
      segment_s_.push_back(params_.segment_s.empty() ? (w[i] - w[i - 1]).norm() / params_.speed_mps
                                                     : params_.segment_s[i - 1]);
    const bool ends = i == 0 || i + 1 == w.size();
    add_knot(i, c.velocity_ned_mps, ends || c.stop || c.hold_s > 0.0, psi);
    if (c.hold_s > 0.0) {
      add_knot(i, std::nullopt, true, psi);
      segment_s_.push_back(c.hold_s);
    }
  }
  knots_.assign(1, 0.0);
  for (double Ti : segment_s_) knots_.push_back(knots_.back() + Ti);
  solution_ = solve_min_snap(knots_in, segment_s_);
  if (!solution_.ok)
    throw ConfigError("waypoints: the minimum-snap system is singular for these segment times");
  verify(knots_in);
  if (per_waypoint) {
    const MinSnapSolution h = solve_min_snap(heading_knots, segment_s_);
    if (!h.ok) throw ConfigError("waypoints: the heading's minimum-snap system is singular");
    heading_coeffs_ = h.coeffs;
  }
  if (params_.heading.mode == HeadingProfile::Mode::kAlongPath)
    along_.emplace(*this, knots_, params_.heading.min_speed_mps, params_.heading.psi0_rad);
}

void MinSnapTrajectory::verify(const std::vector<MinSnapKnot>& knots_in) const {
  // The solve is checked, never trusted: every knot is reached, each fixed derivative has its
  // value, every free derivative is continuous up to order 6 except the optimality condition of
  // order 7 - k dropped for a fixed derivative k (its boundary term in the variation need not
  // vanish), to 1e-9 relative to the scale below (derivative k scaled by min(T_i, T_{i+1})^k).
  // Otherwise a wrong reference would fly.
  const auto& T = segment_s_;
  const auto& C = solution_.coeffs;
  double size = 1.0;
  for (const auto& k : knots_in) size = std::max(size, k.value.row(0).cwiseAbs().maxCoeff());
  for (const auto& c : C) size = std::max(size, c.cwiseAbs().maxCoeff());
  // T^k d^k p / dt^k is a sum of at most 8 coefficients times up to 7! / (7 - k)!: its
  // tolerance grows with that factor (the solve leaves derivative 6 about 1e-13 of its size off).
  auto tol = [&](int k) {
    double f = 1e-9 * size;
    for (int i = 0; i < k; ++i) f *= 7 - i;
    return f;
  };
  // T^k d^k p / dt^k at the ends of the segments around the knot being checked (derivative k in
  // normalised time), computed once per segment as the knots are walked: `before` at the end
  // of the segment before the knot, `after` at the start of the one after it.
  SegmentCoeffs before, after;
  auto end_of_before = [&](int k) -> Vec3 { return before.row(k).transpose(); };
  auto start_of_after = [&](int k) -> Vec3 { return after.row(k).transpose(); };
  auto fail = [&](std::size_t n, const std::string& what, double error) {
    std::ostringstream s;
    s << "waypoints: the minimum-snap solve missed waypoint " << knot_waypoint_[n] << " (" << what
      << " off by " << error << ") with segment_s " << T[n == 0 ? 0 : n - 1];
    if (n > 0 && n < T.size()) s << " and " << T[n];
    s << " s around it; segment times this different cannot be solved accurately: make them "
         "closer";
    throw ConfigError(s.str());
  };
  for (std::size_t n = 0; n < knots_in.size(); ++n) {
    if (n > 0) before = septic_end_values(C[n - 1], true);
    if (n < T.size()) after = septic_end_values(C[n], false);
    const Vec3 w = knots_in[n].value.row(0).transpose();
    if (n > 0)
      if (const double e = (end_of_before(0) - w).norm(); !(e <= tol(0))) fail(n, "position", e);
    if (n < T.size())
      if (const double e = (start_of_after(0) - w).norm(); !(e <= tol(0))) fail(n, "position", e);
    const auto& fixed = knots_in[n].fixed;
    for (int k = 1; k <= 6; ++k) {
      const bool is_fixed = k <= 3 && fixed[static_cast<std::size_t>(k - 1)];
      if (is_fixed) {
        const Vec3 v = knots_in[n].value.row(k).transpose();
        double e = 0.0;
        if (n > 0) e = std::max(e, (end_of_before(k) - v * power(T[n - 1], k)).norm());
        if (n < T.size()) e = std::max(e, (start_of_after(k) - v * power(T[n], k)).norm());
        if (!(e <= tol(k))) fail(n, "fixed derivative " + std::to_string(k), e);
        continue;
      }
      if (n == 0 || n == T.size()) continue;
      if (k >= 4 && fixed[static_cast<std::size_t>(7 - k - 1)]) continue;  // condition dropped
      const double t_ref = std::min(T[n - 1], T[n]);
      const double e = (end_of_before(k) * power(t_ref / T[n - 1], k) -
                        start_of_after(k) * power(t_ref / T[n], k))
                           .norm();
      if (!(e <= tol(k))) fail(n, "derivative " + std::to_string(k), e);
    }
  }
}

std::pair<std::size_t, double> MinSnapTrajectory::locate(double t) const {
  // Before 0 and after the end: at rest at the first / last point (tau clamped).
  if (t >= knots_.back()) return {solution_.coeffs.size() - 1, 1.0};
  if (!(t > 0.0)) return {0, 0.0};
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  const auto seg = static_cast<std::size_t>(it - knots_.begin()) - 1;
  return {seg, (t - knots_[seg]) / segment_s_[seg]};
}

Vec3 MinSnapTrajectory::position_ned_m(double t) const {
  const auto [seg, tau] = locate(t);
  const SegmentCoeffs& c = solution_.coeffs[seg];
  return {septic_derivative(c, 0, 0, tau), septic_derivative(c, 1, 0, tau),
          septic_derivative(c, 2, 0, tau)};
}

FlatOutput MinSnapTrajectory::sample(double t) const {
  FlatOutput y;
  y.t_s = t;
  y.psi_rad = params_.heading.psi0_rad;
  if (params_.heading.mode == HeadingProfile::Mode::kRate) {
    y.psi_rad += params_.heading.rate_radps * t;
    y.psi_rate_radps = params_.heading.rate_radps;
  }
  const auto [seg, tau] = locate(t);
  const SegmentCoeffs& c = solution_.coeffs[seg];
  const double Ti = segment_s_[seg];
  Vec3* out[5] = {&y.p_ned_m, &y.v_ned_mps, &y.a_ned_mps2, &y.j_ned_mps3, &y.s_ned_mps4};
  const bool moving = t > 0.0 && t < knots_.back();
  double scale = 1.0;
  for (int k = 0; k <= 4; ++k, scale /= Ti) {
    if (k > 0 && !moving) break;  // derivatives stay zero
    for (int a = 0; a < 3; ++a) (*out[k])(a) = septic_derivative(c, a, k, tau) * scale;
  }
  if (!heading_coeffs_.empty()) {
    const SegmentCoeffs& h = heading_coeffs_[seg];
    y.psi_rad = septic_derivative(h, 0, 0, tau);
    if (moving) {
      y.psi_rate_radps = septic_derivative(h, 0, 1, tau) / Ti;
      y.psi_accel_radps2 = septic_derivative(h, 0, 2, tau) / (Ti * Ti);
    }
  }
  if (along_) along_->apply(y);
  return y;
}

namespace {

// The box of one instant: its sample's values.
FlatOutputBox point_box(const FlatOutput& y) {
  const auto point = [](const Vec3& x) { return IVec3{x.x(), x.y(), x.z()}; };
  FlatOutputBox b;
  b.v_ned_mps = point(y.v_ned_mps);
  b.a_ned_mps2 = point(y.a_ned_mps2);
  b.j_ned_mps3 = point(y.j_ned_mps3);
  b.s_ned_mps4 = point(y.s_ned_mps4);
  b.cos_psi = Interval(std::cos(y.psi_rad));
  b.sin_psi = Interval(std::sin(y.psi_rad));
  b.psi_rate_radps = Interval(y.psi_rate_radps);
  b.psi_accel_radps2 = Interval(y.psi_accel_radps2);
  b.speed_sq_m2ps2 = Interval(y.v_ned_mps.squaredNorm());
  b.horizontal_accel_sq_m2ps4 = Interval(y.a_ned_mps2.head<2>().squaredNorm());
  return b;
}

FlatOutputBox hull(const FlatOutputBox& a, const FlatOutputBox& b) {
  FlatOutputBox h;
  h.v_ned_mps = flatflight::hull(a.v_ned_mps, b.v_ned_mps);
  h.a_ned_mps2 = flatflight::hull(a.a_ned_mps2, b.a_ned_mps2);
  h.j_ned_mps3 = flatflight::hull(a.j_ned_mps3, b.j_ned_mps3);
  h.s_ned_mps4 = flatflight::hull(a.s_ned_mps4, b.s_ned_mps4);
  h.cos_psi = flatflight::hull(a.cos_psi, b.cos_psi);
  h.sin_psi = flatflight::hull(a.sin_psi, b.sin_psi);
  h.psi_rate_radps = flatflight::hull(a.psi_rate_radps, b.psi_rate_radps);
  h.psi_accel_radps2 = flatflight::hull(a.psi_accel_radps2, b.psi_accel_radps2);
  h.speed_sq_m2ps2 = flatflight::hull(a.speed_sq_m2ps2, b.speed_sq_m2ps2);
  h.horizontal_accel_sq_m2ps4 =
      flatflight::hull(a.horizontal_accel_sq_m2ps4, b.horizontal_accel_sq_m2ps4);
  return h;
}

// The ranges over tau in [u0, u1] of d^k/dtau^k of column `col` of a septic, divided by T^k, for
// k = k0 .. k0 + count - 1 (out[k - k0]); bernstein, when given, receives the Bernstein
// coefficients on [u0, u1] of d^k/dtau^k for k = k0 .. k0 + kb - 1 (not divided by T^k).
void derivative_ranges(const SegmentCoeffs& c, int col, int k0, int count, double u0, double u1,
                       double T, Interval* out, std::array<double, 8>* bernstein = nullptr,
                       std::size_t kb = 0) {
  std::array<double, 8> p{};
  for (int m = 0; m < 8; ++m) p[static_cast<std::size_t>(m)] = c(m, col);
  const auto k = static_cast<std::size_t>(k0);
  flatflight::derivative_ranges(derivative_coefficients(p, 8, k), 8 - k, u0, u1,
                                static_cast<std::size_t>(count - 1), out, bernstein, kb);
  double Tk = 1.0;
  for (int i = 0; i < k0; ++i) Tk *= T;
  for (int j = 0; j < count; ++j, Tk *= T) out[j] = {out[j].lo / Tk, out[j].hi / Tk};
}

}  // namespace

std::optional<FlatOutputBox> MinSnapTrajectory::enclose(double t0, double t1) const {
  FF_DEMAND(t0 <= t1);
  // An instant: its sample is its box (and the checks' probe for bounds).
  if (t0 == t1) return point_box(sample(t0));
  std::optional<FlatOutputBox> out;
  FlatOutputBox scratch;
  const auto add = [&](const FlatOutputBox& b) { out = out ? hull(*out, b) : b; };
  const double end = knots_.back();
  const HeadingProfile& heading = params_.heading;
  // Heading bounds from the heading's own profile (along the path: from the box's velocity).
  const auto set_heading = [&](FlatOutputBox& b, std::size_t seg, double a, double u0, double u1) {
    if (heading.mode == HeadingProfile::Mode::kConstant) {
      b.cos_psi = cos_psi0_, b.sin_psi = sin_psi0_;
      return;
    }
    Interval psi(heading.psi0_rad);
    if (heading.mode == HeadingProfile::Mode::kRate) {
      psi = Interval(heading.psi0_rad + heading.rate_radps * a,
                     heading.psi0_rad + heading.rate_radps * (a + (u1 - u0) * segment_s_[seg]));
      if (psi.lo > psi.hi) std::swap(psi.lo, psi.hi);
      b.psi_rate_radps = Interval(heading.rate_radps);
    }
    if (!heading_coeffs_.empty()) {
      Interval r[3];  // psi, psi', psi'' (the angle itself is not divided by T)
      derivative_ranges(heading_coeffs_[seg], 0, 0, 3, u0, u1, segment_s_[seg], r);
      psi = r[0];
      b.psi_rate_radps = r[1];
      b.psi_accel_radps2 = r[2];
    }
    b.cos_psi = cos(psi);
    b.sin_psi = sin(psi);
  };
  // At rest before 0 and after the end: the samples there, whose derivatives are zero.
  for (const double t : {t0, t1})
    if (t <= 0.0 || t >= end) add(point_box(sample(t <= 0.0 ? 0.0 : end)));
  const double lo = std::max(t0, 0.0), hi = std::min(t1, end);
  if (lo <= hi) {
    auto first = std::upper_bound(knots_.begin(), knots_.end(), lo);
    std::size_t seg =
        first == knots_.begin() ? 0 : static_cast<std::size_t>(first - knots_.begin()) - 1;
    for (; seg < segment_s_.size() && knots_[seg] <= hi; ++seg) {
      const double T = segment_s_[seg];
      const double a = std::max(lo, knots_[seg]), b = std::min(hi, knots_[seg + 1]);
      // Not the next segment's first instant when the interval ends at its knot: an instant is
      // taken above, and a wider interval has its part of positive length (before 0 and after
      // the end: the rest's box).
      if (!(a < b)) continue;
      const double u0 = std::clamp((a - knots_[seg]) / T, 0.0, 1.0);
      const double u1 = std::clamp((b - knots_[seg]) / T, 0.0, 1.0);
      const SegmentCoeffs& c = solution_.coeffs[seg];
      // The first segment's box is built in place (the usual case: one segment), the others
      // beside it and joined.
      FlatOutputBox& box = out ? scratch : out.emplace();
      IVec3* d[4] = {&box.v_ned_mps, &box.a_ned_mps2, &box.j_ned_mps3, &box.s_ned_mps4};
      // d/dtau and d^2/dtau^2 of each axis in Bernstein form on [u0, u1], for |v|^2 and |a_h|^2
      std::array<double, 8> bern[3][2];
      for (int col = 0; col < 3; ++col) {
        Interval r[4];  // velocity .. snap from one conversion of the velocity
        derivative_ranges(c, col, 1, 4, u0, u1, T, r, bern[col], 2);
        for (int k = 0; k < 4; ++k) (*d[k])[static_cast<std::size_t>(col)] = r[k];
      }
      const double T2 = T * T;
      const Interval speed_sq = bernstein_sum_of_squares(&bern[0][0], 3, 7, 2);
      box.speed_sq_m2ps2 = {speed_sq.lo / T2, speed_sq.hi / T2};
      const Interval side_sq = bernstein_sum_of_squares(&bern[0][1], 2, 6, 2);
      box.horizontal_accel_sq_m2ps4 = {side_sq.lo / (T2 * T2), side_sq.hi / (T2 * T2)};
      set_heading(box, seg, a, u0, u1);
      if (along_) along_->enclose(a, b, box);
      if (&box == &scratch) *out = hull(*out, scratch);
    }
  }
  FF_DEMAND(out.has_value());
  return out;
}

}  // namespace flatflight
