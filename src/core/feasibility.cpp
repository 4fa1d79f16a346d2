#include "flatflight/core/feasibility.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

#include "flatflight/core/assert.h"
#include "flatflight/core/cancellation.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/flatness_map.h"
#include "flatflight/core/full_flatness_map.h"
#include "flatflight/core/rotation.h"

namespace flatflight {

namespace {

// The flat output of the same path flown k times slower, at the matching instant.
FlatOutput slowed(FlatOutput y, double k) {
  y.v_ned_mps /= k;
  y.a_ned_mps2 /= k * k;
  y.j_ned_mps3 /= k * k * k;
  y.s_ned_mps4 /= k * k * k * k;
  y.psi_rate_radps /= k;
  y.psi_accel_radps2 /= k * k;
  return y;
}

// The slowest and the fastest rotor [rad/s] for the wrench of thrust T [N] and torque tau
// (the mixer's allocation). Precondition: v.rotors.known().
struct RotorSpread {
  double slowest_radps = 0.0, fastest_radps = 0.0;
};
RotorSpread rotor_spread(double thrust_N, const Vec3& torque_b_Nm, const VehicleParams& v) {
  const RotorVector f = v.rotors.thrusts_N(thrust_N, torque_b_Nm);
  return {v.rotors.speed_radps(f.minCoeff()), v.rotors.speed_radps(f.maxCoeff())};
}
// The same for the wrench of y through the full flatness map (y not singular).
RotorSpread rotor_spread(const FlatOutput& y, const VehicleParams& v) {
  const FullFeedForward full = full_feed_forward(y, v.mass_kg, v.gravity_mps2, v.inertia_b_kgm2);
  return rotor_spread(full.thrust_N, full.torque_b_Nm, v);
}

double roll_pitch_rate(const FeedForward& ff) {
  return std::max(std::abs(ff.omega_b_radps.x()), std::abs(ff.omega_b_radps.y()));
}

// First limit that the feed-forward of y breaks, if any.
std::optional<FeasibilityViolation> violation_at(const FlatOutput& y, double t,
                                                 const VehicleParams& v,
                                                 const PathLimits& limits = {}) {
  const FeedForward ff = feed_forward(y, v.mass_kg, v.gravity_mps2);
  if (ff.status == MapStatus::kFreeFall)
    return FeasibilityViolation{t, "free fall", ff.command.thrust_N, 0.0};
  if (ff.status == MapStatus::kRollSingular)
    return FeasibilityViolation{t, "roll singularity", ff.command.roll_rad, 0.0};
  if (ff.command.thrust_N > v.max_thrust_N)
    return FeasibilityViolation{t, "max_thrust_N", ff.command.thrust_N, v.max_thrust_N};
  if (ff.command.thrust_N < v.min_thrust_N)
    return FeasibilityViolation{t, "min_thrust_N", ff.command.thrust_N, v.min_thrust_N};
  const double tilt = tilt_rad(ff.command.roll_rad, ff.command.pitch_rad);
  if (tilt > v.max_tilt_rad) return FeasibilityViolation{t, "max_tilt_rad", tilt, v.max_tilt_rad};
  if (std::abs(ff.command.yaw_rate_radps) > v.max_yaw_rate_radps)
    return FeasibilityViolation{t, "max_yaw_rate_radps", std::abs(ff.command.yaw_rate_radps),
                                v.max_yaw_rate_radps};
  // NaN limits compare false: no limit.
  if (const double x = y.v_ned_mps.norm(); x > limits.max_speed_mps)
    return FeasibilityViolation{t, "max_speed_mps", x, limits.max_speed_mps};
  if (const double x = y.a_ned_mps2.norm(); x > limits.max_accel_mps2)
    return FeasibilityViolation{t, "max_accel_mps2", x, limits.max_accel_mps2};
  if (const double x = ff.omega_b_radps.norm(); x > limits.max_body_rate_radps)
    return FeasibilityViolation{t, "max_body_rate_radps", x, limits.max_body_rate_radps};
  if (const double x = roll_pitch_rate(ff); x > v.max_body_rate_radps)
    return FeasibilityViolation{t, "max_roll_pitch_rate_radps", x, v.max_body_rate_radps};
  if (v.rotors.known()) {
    const RotorSpread r = rotor_spread(y, v);
    const double hi = v.rotors.highest_speed_radps(limits.rotor_margin);
    const double lo = v.rotors.lowest_speed_radps(limits.rotor_margin);
    if (r.fastest_radps > hi)
      return FeasibilityViolation{t, "max_rotor_speed_radps", r.fastest_radps, hi};
    if (r.slowest_radps < lo)
      return FeasibilityViolation{t, "min_rotor_speed_radps", r.slowest_radps, lo};
  }
  return std::nullopt;
}

// Largest s = 1/k^2 such that every s' in [0, s] keeps this sample's thrust in
// [min, max] and its tilt below the limit (u = s a - g e3). Infinity: no bound. tan_max_tilt:
// tan(v.max_tilt_rad), computed once for a report's samples.
double largest_acceleration_scale(const Vec3& a, const VehicleParams& v, double tan_max_tilt) {
  const double g = v.gravity_mps2, a2 = a.squaredNorm();
  double s = std::numeric_limits<double>::infinity();
  if (a2 == 0.0) return s;
  // |s a - g e3|^2 = s^2 |a|^2 - 2 s g a_z + g^2 <= c^2: the larger root.
  const double c = v.max_thrust_N / v.mass_kg;
  const double disc_max = g * g * a.z() * a.z() - a2 * (g * g - c * c);
  s = std::min(s, (g * a.z() + std::sqrt(std::max(0.0, disc_max))) / a2);
  // >= d^2 (d also keeps the thrust direction defined): the smaller positive root, if any.
  const double d = std::max(v.min_thrust_N / v.mass_kg, kFreeFallAccel_mps2);
  const double disc_min = g * g * a.z() * a.z() - a2 * (g * g - d * d);
  if (a.z() > 0.0 && disc_min >= 0.0) s = std::min(s, (g * a.z() - std::sqrt(disc_min)) / a2);
  // Tilt: s |a_h| <= tan(max) (g - s a_z).
  const double grow = a.head<2>().norm() + tan_max_tilt * a.z();
  if (grow > 0.0) s = std::min(s, tan_max_tilt * g / grow);
  return s;
}

std::string fmt_number(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

}  // namespace

std::string PathLimits::validate(const std::string& prefix) const {
  const std::pair<const char*, double> all[] = {{"max_speed_mps", max_speed_mps},
                                                {"max_accel_mps2", max_accel_mps2},
                                                {"max_body_rate_radps", max_body_rate_radps}};
  for (const auto& [name, value] : all)
    if (!std::isnan(value) && !(value > 0.0 && value < 1e6))
      return prefix + name + " = " + fmt_number(value) +
             " is not allowed: must be in (0, 1e6), or absent for no limit";
  if (!(rotor_margin >= 0.0 && rotor_margin < 0.5))
    return prefix + "rotor_margin = " + fmt_number(rotor_margin) +
           " is not allowed: must be in [0, 0.5) (a fraction of each rotor's speed range)";
  return {};
}

std::string FeasibilityViolation::message() const {
  std::ostringstream s;
  s << "trajectory infeasible at t = " << t_s << " s: ";
  if (limit == "free fall" || limit == "roll singularity") {
    s << limit << " (" << value << ")";
    s << (limit == "free fall"
              ? ": the reference needs zero thrust, so its attitude is undefined"
              : ": the reference needs a roll of +-90 deg, where pitch is undefined");
  } else {
    s << "it needs " << limit << " " << value << " but the vehicle allows " << allowed;
  }
  return s.str();
}

std::optional<FeasibilityViolation> find_infeasibility(const Trajectory& trajectory,
                                                       const VehicleParams& v, double t0, double t1,
                                                       double dt) {
  FF_DEMAND(dt > 0.0 && t1 >= t0);
  const long n = static_cast<long>(std::floor((t1 - t0) / dt + 1e-9));
  for (long i = 0; i <= n; ++i) {
    const double t = t0 + static_cast<double>(i) * dt;
    if (auto bad = violation_at(trajectory.sample(t), t, v)) return bad;
  }
  return std::nullopt;
}

bool QuantityPeak::within() const {
  if (std::isnan(limit)) return true;
  if (!(floor ? peak >= limit : peak <= limit)) return false;
  // A bound beyond the limit by more than the bounds' resolution: a box that stayed open.
  const double slack = 2e-4 * std::abs(limit) + 1e-12;
  return std::isnan(bound) || (floor ? bound >= limit - slack : bound <= limit + slack);
}

bool FeasibilityReport::feasible() const {
  if (singular) return false;
  for (const auto& p : peaks)
    if (!p.within()) return false;
  return true;
}

std::string FeasibilityReport::table() const {
  std::ostringstream s;
  s << "  quantity              peak            at t [s]    limit           key\n";
  for (const auto& p : peaks) {
    std::string mark;
    if (!p.within())
      mark = (p.floor ? p.peak >= p.limit : p.peak <= p.limit)
                 ? "   <- may be exceeded between samples (bound " + fmt_number(p.bound) + " " +
                       p.unit + ")"
                 : "   <- exceeded";
    char line[320];
    std::snprintf(line, sizeof line, "  %-20s  %-14s  %-10s  %-14s  %s%s\n", p.quantity.c_str(),
                  (fmt_number(p.peak) + " " + p.unit).c_str(), fmt_number(p.t_s).c_str(),
                  std::isnan(p.limit) ? "none" : (fmt_number(p.limit) + " " + p.unit).c_str(),
                  std::isnan(p.limit) ? "" : p.key.c_str(), mark.c_str());
    s << line;
  }
  if (!peaks.empty() && !std::isnan(peaks.front().bound))
    s << "  (every peak bounded over the whole interval, not only at the samples)\n";
  if (singular) s << "  " << singular->message() << "\n";
  if (feasible())
    s << "  feasible\n";
  else if (std::isfinite(time_scale))
    s << "  infeasible: it fits when flown " << fmt_number(time_scale)
      << " times slower (every slower flight fits too)\n";
  else
    s << "  infeasible at any speed\n";
  return s.str();
}

std::string FeasibilityReport::summary() const {
  std::ostringstream s;
  s << "trajectory infeasible: ";
  if (singular) {
    s << singular->message();
  } else {
    bool first = true;
    for (const auto& p : peaks) {
      if (p.within()) continue;
      s << (first ? "" : "; ") << p.quantity << " needs " << fmt_number(p.peak) << " " << p.unit
        << " at t = " << fmt_number(p.t_s) << " s, " << (p.floor ? "below " : "beyond ")
        << fmt_number(p.limit) << " " << p.unit << " (" << p.key << ")";
      first = false;
    }
  }
  if (std::isfinite(time_scale))
    s << "; it fits when flown " << fmt_number(time_scale) << " times slower";
  else
    s << "; no slower flight fits (the vehicle cannot hover with these limits, or the path is "
         "singular at every speed)";
  return s.str();
}

// Named, not anonymous: FeasibilityCache::Kept (of external linkage) holds PointKinematics.
namespace feasibility_internal {

// The quantities of the report's peaks (in its order), each as a value to maximise: a floor
// (smallest thrust, slowest rotor) negated.
constexpr std::size_t kQuantities = 10;
using Values = std::array<double, kQuantities>;

// What a sample's values are made of that depends on the gravity alone, not on the vehicle's
// mass, inertia or rotors: both maps' thrust accelerations (the thrust is the mass times it,
// as the maps compute it), the full map's rates and the vehicle-free values. A check of one
// trajectory for many vehicles (a campaign's draws) keeps these and redoes only the rest.
struct PointKinematics {
  Values values;                   ///< [2..7] as point_values gives them; the rest unset
  double thrust_accel_mps2 = 0.0;  ///< feed_forward's thrust for a mass of 1
  double full_thrust_accel_mps2 = 0.0;
  Vec3 omega_b_radps = Vec3::Zero(), omega_dot_b_radps2 = Vec3::Zero();  ///< the full map's
  bool regular = false;  ///< feed_forward not singular
};

}  // namespace feasibility_internal

namespace {

using namespace feasibility_internal;

long sample_count(double t0, double t1, double dt) {
  FF_DEMAND(dt > 0.0 && t1 >= t0);
  return static_cast<long>(std::floor((t1 - t0) / dt + 1e-9));
}

// `full`: with the full map's part (the rotors' check needs it; a vehicle without known rotors
// does not).
PointKinematics point_kinematics(const FlatOutput& y, double g, bool full = true) {
  PointKinematics k;
  const FeedForward ff = feed_forward(y, 1.0, g);
  k.thrust_accel_mps2 = ff.command.thrust_N;
  k.values.fill(-std::numeric_limits<double>::infinity());
  k.values[6] = y.v_ned_mps.norm();
  k.values[7] = y.a_ned_mps2.norm();
  k.regular = ff.status == MapStatus::kOk;
  if (!k.regular) return k;
  k.values[2] = tilt_rad(ff.command.roll_rad, ff.command.pitch_rad) / kDegToRad;
  k.values[3] = std::abs(ff.command.yaw_rate_radps);
  k.values[4] = ff.omega_b_radps.norm();
  k.values[5] = roll_pitch_rate(ff);
  if (!full) return k;
  const FullFeedForward f = full_feed_forward(y, 1.0, g, Mat3::Zero());
  k.full_thrust_accel_mps2 = f.thrust_N;
  k.omega_b_radps = f.omega_b_radps;
  k.omega_dot_b_radps2 = f.omega_dot_b_radps2;
  return k;
}

// The values at one sample, in the report's units; false when the map is singular there
// (then only the thrust, speed and acceleration are set, the rest -inf: no value). The same
// numbers, bit for bit, as the maps give with the vehicle's mass and inertia. Precondition: k has
// the full map's part when v's rotors are known.
bool point_values(const PointKinematics& k, const VehicleParams& v, Values& out) {
  out = k.values;
  out[0] = v.mass_kg * k.thrust_accel_mps2;
  out[1] = -out[0];
  if (!k.regular) return false;
  if (v.rotors.known()) {
    const RotorSpread r =
        rotor_spread(v.mass_kg * k.full_thrust_accel_mps2,
                     euler_torque(v.inertia_b_kgm2, k.omega_b_radps, k.omega_dot_b_radps2), v);
    out[8] = r.fastest_radps;
    out[9] = -r.slowest_radps;
  }
  return true;
}
bool point_values(const FlatOutput& y, const VehicleParams& v, Values& out) {
  return point_values(point_kinematics(y, v.gravity_mps2, v.rotors.known()), v, out);
}

// The report from samples i = 0..n at t0 + i dt, given by sample(i), and their kinematics(i, y)
// (point_kinematics of y = sample(i), computed or kept); without find_fix the verdict and
// peaks only (time_scale left at 1).
template <class Sample, class Kinematics>
FeasibilityReport report_from(const Sample& sample, const Kinematics& kinematics, long n,
                              const VehicleParams& v, double t0, double dt,
                              const PathLimits& limits, bool find_fix = true) {
  QuantityPeak thrust_max{
      "thrust (largest)", "every rotor at vehicle.max_speed_radps", "N", -1e300, t0,
      v.max_thrust_N};
  QuantityPeak thrust_min{"thrust (smallest)",
                          "every rotor at vehicle.min_speed_radps",
                          "N",
                          1e300,
                          t0,
                          v.min_thrust_N,
                          true};
  QuantityPeak tilt{"tilt", "vehicle.max_tilt_deg", "deg", -1.0, t0, v.max_tilt_rad / kDegToRad};
  QuantityPeak yaw{"yaw rate", "vehicle.max_yaw_rate_radps", "rad/s", -1.0,
                   t0,         v.max_yaw_rate_radps};
  QuantityPeak body{"body rate", "trajectory.max_body_rate_radps", "rad/s", -1.0,
                    t0,          limits.max_body_rate_radps};
  QuantityPeak roll_pitch{"roll/pitch rate",    "vehicle.max_body_rate_radps", "rad/s", -1.0, t0,
                          v.max_body_rate_radps};
  const bool rotors = v.rotors.known();
  const double rotor_nan = std::numeric_limits<double>::quiet_NaN();
  QuantityPeak rotor_max{"rotor (fastest)",
                         "vehicle.max_speed_radps less trajectory.rotor_margin",
                         "rad/s",
                         -1e300,
                         t0,
                         rotors ? v.rotors.highest_speed_radps(limits.rotor_margin) : rotor_nan};
  QuantityPeak rotor_min{"rotor (slowest)",
                         "vehicle.min_speed_radps plus trajectory.rotor_margin",
                         "rad/s",
                         1e300,
                         t0,
                         rotors ? v.rotors.lowest_speed_radps(limits.rotor_margin) : rotor_nan,
                         true};
  QuantityPeak speed{"speed", "trajectory.max_speed_mps", "m/s", -1.0, t0, limits.max_speed_mps};
  QuantityPeak accel{"acceleration",       "trajectory.max_accel_mps2", "m/s^2", -1.0, t0,
                     limits.max_accel_mps2};
  FeasibilityReport r;
  // In the order of Values (point_values), the rotors' last.
  QuantityPeak* const peaks[kQuantities] = {&thrust_max, &thrust_min, &tilt,  &yaw,
                                            &body,       &roll_pitch, &speed, &accel,
                                            &rotor_max,  &rotor_min};
  Values at, best;  // best: each peak as a value to maximise (a floor negated)
  std::array<double, kQuantities> when;
  for (std::size_t q = 0; q < kQuantities; ++q)
    best[q] = peaks[q]->floor ? -peaks[q]->peak : peaks[q]->peak, when[q] = t0;
  for (long i = 0; i <= n; ++i) {
    if ((i & 4095) == 0) throw_if_cancelled();
    const double t = t0 + static_cast<double>(i) * dt;
    const FlatOutput y = sample(i);
    if (!point_values(kinematics(i, y), v, at) && !r.singular) r.singular = violation_at(y, t, v);
    for (std::size_t q = 0; q < kQuantities; ++q)
      if (at[q] > best[q]) best[q] = at[q], when[q] = t;
  }
  for (std::size_t q = 0; q < kQuantities; ++q)
    peaks[q]->peak = peaks[q]->floor ? -best[q] : best[q], peaks[q]->t_s = when[q];
  r.peaks = {thrust_max, thrust_min, tilt, yaw, body, roll_pitch, speed, accel};
  if (rotors) r.peaks.push_back(rotor_max), r.peaks.push_back(rotor_min);
  if (r.feasible() || !find_fix) return r;

  // The largest acceleration scale every sample's thrust and tilt allow (a second pass: a
  // feasible report, the common one, needs none).
  double s_star = std::numeric_limits<double>::infinity();
  const double tan_max_tilt = std::tan(v.max_tilt_rad);
  for (long i = 0; i <= n; ++i)
    s_star = std::min(s_star, largest_acceleration_scale(sample(i).a_ned_mps2, v, tan_max_tilt));
  const double hover_N = v.mass_kg * v.gravity_mps2;
  if (hover_N > v.max_thrust_N || hover_N < v.min_thrust_N) {
    r.time_scale = std::numeric_limits<double>::infinity();
    return r;
  }
  auto fits = [&](double k) {
    for (long i = 0; i <= n; ++i)
      if (violation_at(slowed(sample(i), k), t0 + static_cast<double>(i) * dt, v, limits))
        return false;
    return true;
  };
  // Thrust, tilt, speed and acceleration: exact. Then the yaw and body rates (and any rounding)
  // by doubling and bisection.
  double k = s_star >= 1.0 ? 1.0 : 1.0 / std::sqrt(s_star);
  if (speed.peak > limits.max_speed_mps) k = std::max(k, speed.peak / limits.max_speed_mps);
  if (accel.peak > limits.max_accel_mps2)
    k = std::max(k, std::sqrt(accel.peak / limits.max_accel_mps2));
  if (!fits(k)) {
    double lo = k, hi = 2.0 * k;
    int doublings = 0;
    while (!fits(hi)) {
      lo = hi;
      hi *= 2.0;
      if (++doublings > 30) {
        r.time_scale = std::numeric_limits<double>::infinity();
        return r;
      }
    }
    while (hi - lo > 1e-7 * lo) {  // to 1e-7 of the factor: far below any limit's precision
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? hi : lo) = mid;
    }
    k = hi;
  }
  r.time_scale = k * (1.0 + 1e-9);  // a hair above the boundary: the boundary itself is tight
  return r;
}

// Upper bounds of the same values over a box (full_feed_forward_box); infinite where the box
// may hold a singular point (then *regular is false). With stop_above (the verdict's
// thresholds), a box whose speed or acceleration is already above its threshold is returned
// without the map's bounds (infinite): it is halved whatever they are.
Values box_bounds(const FlatOutputBox& y, const VehicleParams& v, bool* regular,
                  const Values* stop_above = nullptr) {
  Values ub;
  ub.fill(std::numeric_limits<double>::infinity());
  ub[6] = std::min(norm(y.v_ned_mps).hi, std::sqrt(y.speed_sq_m2ps2.hi));
  ub[7] = norm(y.a_ned_mps2).hi;
  if (stop_above != nullptr && (ub[6] > (*stop_above)[6] || ub[7] > (*stop_above)[7])) return ub;
  const FullFeedForwardBox f = full_feed_forward_box(y, v.gravity_mps2, v.inertia_b_kgm2);
  const Interval T = Interval(v.mass_kg) * f.thrust_accel_mps2;
  ub[0] = T.hi;
  ub[1] = -T.lo;
  ub[2] = std::acos(std::clamp(f.cos_tilt.lo, -1.0, 1.0)) / kDegToRad;
  *regular = f.regular;
  if (!f.regular) return ub;
  ub[3] = abs(f.omega_b_radps[2]).hi;
  ub[4] = norm(f.omega_b_radps).hi;
  ub[5] = std::max(abs(f.omega_b_radps[0]).hi, abs(f.omega_b_radps[1]).hi);
  ub[8] = ub[9] = -std::numeric_limits<double>::infinity();
  if (v.rotors.known()) {
    const auto& M = v.rotors.thrust_from_wrench;
    const Interval w[4] = {T, f.torque_b_Nm[0], f.torque_b_Nm[1], f.torque_b_Nm[2]};
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      Interval fi(0.0);
      for (int k = 0; k < 4; ++k) fi = fi + Interval(M(i, k)) * w[k];
      ub[8] = std::max(ub[8], v.rotors.speed_radps(fi.hi));
      ub[9] = std::max(ub[9], -v.rotors.speed_radps(fi.lo));
    }
  }
  return ub;
}

// The peaks bounded over the whole interval (feasibility.h): branch and bound on boxes of time,
// seeded at the trajectory's breakpoints. A box is dropped once no quantity's bound exceeds
// its best sample by more than its tolerance; otherwise its midpoint is sampled and it is
// halved. A box still open at the smallest width (1e-12 s relative, or 1e-6 of its segment for
// a box that may hold a singular point: a path through a roll of 90 deg) or after the budget
// (kBoxesPerReport + kBoxesPerSegment per segment: bounded time, about 10 us a box) keeps
// its bound. The tolerance is 1e-4 of the peak for a limited quantity below its limit (the verdict
// depends on it) and 1e-3 for one without a limit; a quantity found beyond its limit is not
// refined further (its peak is then at least the one reported, its bound infinite).
//
// BoundMode::kVerdict asks only whether every limited quantity stays within its limit (the fix's
// search on slowed paths): a box is dropped once every limited bound is within its limit plus
// the tolerance, a quantity without a limit is not bounded, and the search stops at the first
// sample beyond a limit or box left open. Returns whether the report is then feasible (kPeaks:
// true).
enum class BoundMode { kPeaks, kVerdict };
constexpr double kBoundTolerance = 1e-4;
constexpr double kInformativeTolerance = 1e-3;
constexpr double kSingularWidth = 1e-6;
constexpr long kBoxesPerReport = 200000;
constexpr long kBoxesPerSegment = 1000;
bool bound_peaks(const Trajectory& trajectory, const VehicleParams& v, double t0, double t1,
                 FeasibilityReport& r, BoundMode mode = BoundMode::kPeaks) {
  if (!trajectory.enclose(t0, t0)) return true;
  const bool verdict = mode == BoundMode::kVerdict;
  const std::size_t n = r.peaks.size();
  Values best, bound, tol, limit;
  best.fill(-std::numeric_limits<double>::infinity());
  std::array<double, kQuantities> when{};
  for (std::size_t q = 0; q < n; ++q) {
    const QuantityPeak& p = r.peaks[q];
    best[q] = p.floor ? -p.peak : p.peak;
    when[q] = p.t_s;
    limit[q] = std::isnan(p.limit) ? std::numeric_limits<double>::infinity()
                                   : (p.floor ? -p.limit : p.limit);
    if (verdict) {
      tol[q] = std::isnan(p.limit) ? std::numeric_limits<double>::infinity()
                                   : kBoundTolerance * std::abs(p.limit) + 1e-12;
    } else {
      const double scale =
          std::max(std::abs(p.peak), std::isnan(p.limit) ? 0.0 : std::abs(p.limit));
      tol[q] = (std::isnan(p.limit) ? kInformativeTolerance : kBoundTolerance) * scale + 1e-12;
    }
  }
  const auto beyond = [&](std::size_t q) { return best[q] > limit[q]; };
  for (std::size_t q = 0; q < n; ++q)
    if (beyond(q)) {
      if (verdict) return false;
      tol[q] = std::numeric_limits<double>::infinity();
    }
  // A box is done when no bound exceeds this (kVerdict: the limit, not the best sample).
  const auto threshold = [&](std::size_t q) { return (verdict ? limit[q] : best[q]) + tol[q]; };
  bound = best;
  Values thresholds;
  thresholds.fill(std::numeric_limits<double>::infinity());
  for (std::size_t q = 0; q < n; ++q) thresholds[q] = threshold(q);
  std::vector<double> cuts = {t0};
  for (double b : trajectory.breakpoints_s())
    if (b > t0 && b < t1) cuts.push_back(b);
  cuts.push_back(t1);
  struct Box {
    double a, b, segment;  // [a, b] in a segment (between breakpoints) of that length
  };
  std::vector<Box> open;
  for (std::size_t i = cuts.size() - 1; i > 0; --i)
    open.push_back({cuts[i - 1], cuts[i], cuts[i] - cuts[i - 1]});
  long boxes = 0;
  const long max_boxes = kBoxesPerReport + kBoxesPerSegment * static_cast<long>(open.size());
  Values at;
  while (!open.empty()) {
    if ((boxes & 1023) == 0) throw_if_cancelled();  // a long path's bounds take seconds
    const auto [a, b, segment] = open.back();
    open.pop_back();
    ++r.boxes;
    bool regular = true;
    const Values ub =
        box_bounds(*trajectory.enclose(a, b), v, &regular, verdict ? &thresholds : nullptr);
    // A box that may hold a singular point leaves the rates and rotors unbounded: there only
    // the limited ones (the verdict) split it.
    constexpr bool kFromRates[kQuantities] = {false, false, false, true, true,
                                              true,  false, false, true, true};
    bool needed = false;
    for (std::size_t q = 0; q < n; ++q)
      needed = needed || (ub[q] > threshold(q) &&
                          (regular || !kFromRates[q] || !std::isnan(r.peaks[q].limit)));
    if (!needed) {
      for (std::size_t q = 0; q < n; ++q) bound[q] = std::max(bound[q], ub[q]);
      continue;
    }
    const double m = 0.5 * (a + b);
    const FlatOutput y = trajectory.sample(m);
    if (point_values(y, v, at)) {
      for (std::size_t q = 0; q < n; ++q)
        if (at[q] > best[q]) {
          best[q] = at[q], when[q] = m;
          if (beyond(q)) {
            if (verdict) return false;
            tol[q] = std::numeric_limits<double>::infinity();
          }
        }
    } else if (!r.singular) {
      r.singular = violation_at(y, m, v);
      if (verdict) return false;
    }
    if (++boxes > max_boxes || !(m > a && m < b) || b - a < 1e-12 * std::max(1.0, std::abs(m)) ||
        (!regular && b - a < kSingularWidth * segment)) {
      if (verdict) return false;  // left open: not proven within
      for (std::size_t q = 0; q < n; ++q) bound[q] = std::max(bound[q], ub[q]);
      continue;
    }
    open.push_back({m, b, segment});
    open.push_back({a, m, segment});
  }
  for (std::size_t q = 0; q < n; ++q) {
    QuantityPeak& p = r.peaks[q];
    p.peak = p.floor ? -best[q] : best[q];
    p.t_s = when[q];
    // kVerdict: every closed box's bound is within the limit plus tol, which within() allows.
    const double bq = verdict ? std::max(bound[q], best[q]) : std::max(bound[q], best[q]) + tol[q];
    p.bound = p.floor ? -bq : bq;
  }
  return true;
}

// A trajectory flown k times slower (feasibility.h), with its bounds.
class Slowed final : public Trajectory {
 public:
  Slowed(const Trajectory& inner, double k) : inner_(inner), k_(k) {}
  FlatOutput sample(double t) const override {
    FlatOutput y = slowed(inner_.sample(t / k_), k_);
    y.t_s = t;
    return y;
  }
  double period_s() const override { return inner_.period_s() * k_; }
  std::optional<FlatOutputBox> enclose(double t0, double t1) const override {
    auto b = inner_.enclose(t0 / k_, t1 / k_);
    if (!b) return b;
    const auto scale = [](IVec3& x, double f) { x = Interval(f) * x; };
    scale(b->v_ned_mps, 1.0 / k_);
    scale(b->a_ned_mps2, 1.0 / (k_ * k_));
    scale(b->j_ned_mps3, 1.0 / (k_ * k_ * k_));
    scale(b->s_ned_mps4, 1.0 / (k_ * k_ * k_ * k_));
    b->psi_rate_radps = Interval(1.0 / k_) * b->psi_rate_radps;
    b->psi_accel_radps2 = Interval(1.0 / (k_ * k_)) * b->psi_accel_radps2;
    b->speed_sq_m2ps2 = Interval(1.0 / (k_ * k_)) * b->speed_sq_m2ps2;
    b->horizontal_accel_sq_m2ps4 =
        Interval(1.0 / (k_ * k_ * k_ * k_)) * b->horizontal_accel_sq_m2ps4;
    return b;
  }
  std::vector<double> breakpoints_s() const override {
    std::vector<double> b = inner_.breakpoints_s();
    for (double& t : b) t *= k_;
    return b;
  }

 private:
  const Trajectory& inner_;
  double k_;
};

FeasibilityReport sampled_report(const Trajectory& trajectory, const VehicleParams& v, double t0,
                                 double t1, double dt, const PathLimits& limits,
                                 bool find_fix = true) {
  // Sampled where needed rather than stored: memory stays O(1) for a 1e9-sample report.
  const auto sample = [&](long i) { return trajectory.sample(t0 + static_cast<double>(i) * dt); };
  const auto kinematics = [&](long, const FlatOutput& y) {
    return point_kinematics(y, v.gravity_mps2, v.rotors.known());
  };
  return report_from(sample, kinematics, sample_count(t0, t1, dt), v, t0, dt, limits, find_fix);
}

// The fix of a path whose bounds break a limit (r: its sampled report, time_scale finite):
// the samples' time scale (at least 1), grown by 1e-4, 2e-4, 4e-4, ... of itself until the
// bounds of the slowed path (BoundMode::kVerdict) prove it within every limit (a peak between
// samples is a little higher than the samples: one or two steps), so the fix is at most twice
// its last step too slow; infinity after 2^60.
double bounded_fix(const Trajectory& trajectory, const VehicleParams& v, double t0, double t1,
                   double dt, const PathLimits& limits, const FeasibilityReport& r,
                   bool sampled_feasible, long& boxes) {
  const auto fits = [&](double k) {
    const Slowed s(trajectory, k);
    // The limits from one sample's report; the bounds cover every instant.
    FeasibilityReport x = sampled_report(s, v, t0 * k, t0 * k, dt * k, limits, false);
    const bool within = bound_peaks(s, v, t0 * k, t1 * k, x, BoundMode::kVerdict);
    boxes += x.boxes;
    return within && x.feasible();
  };
  const double k0 = sampled_feasible ? 1.0 : r.time_scale;
  if (!sampled_feasible && fits(k0)) return k0;
  // A peak the samples missed altogether (a segment shorter than the sampling step) may need
  // any factor: the growth doubles each step.
  for (double step = 1e-4; step < 1.2e18; step *= 2.0)
    if (fits(k0 * (1.0 + step))) return k0 * (1.0 + step);
  return std::numeric_limits<double>::infinity();
}

// The bounded peaks of the sampled report r and, when they break a limit the samples did not,
// the fix too (bounded_fix).
void bound_report(const Trajectory& trajectory, const VehicleParams& v, double t0, double t1,
                  double dt, const PathLimits& limits, FeasibilityReport& r) {
  if (!trajectory.enclose(t0, t0)) return;  // no bounds: the samples' report is the report
  const bool sampled_feasible = r.feasible();
  bound_peaks(trajectory, v, t0, t1, r);
  if (r.feasible() || !std::isfinite(r.time_scale)) return;
  r.time_scale = bounded_fix(trajectory, v, t0, t1, dt, limits, r, sampled_feasible, r.boxes);
}

}  // namespace

FeasibilityReport feasibility_report(const Trajectory& trajectory, const VehicleParams& v,
                                     double t0, double t1, double dt, const PathLimits& limits) {
  FeasibilityReport r = sampled_report(trajectory, v, t0, t1, dt, limits);
  bound_report(trajectory, v, t0, t1, dt, limits, r);
  return r;
}

double feasible_time_scale(const Trajectory& trajectory, const VehicleParams& v, double t0,
                           double t1, double dt, const PathLimits& limits, long* boxes) {
  long count = 0;
  if (boxes == nullptr) boxes = &count;
  *boxes = 0;
  // Verdict first: bounds that prove every limit need no samples between them.
  const bool bounded = trajectory.enclose(t0, t0).has_value();
  if (bounded) {
    FeasibilityReport limits_only = sampled_report(trajectory, v, t0, t0, dt, limits, false);
    const bool within = bound_peaks(trajectory, v, t0, t1, limits_only, BoundMode::kVerdict);
    *boxes += limits_only.boxes;
    if (within && limits_only.feasible()) return 1.0;
  }
  const FeasibilityReport r = sampled_report(trajectory, v, t0, t1, dt, limits);
  if (!bounded) return r.feasible() ? 1.0 : r.time_scale;
  if (!std::isfinite(r.time_scale)) return r.time_scale;
  // Not proven within: a peak the samples see or one between them (then the samples' report
  // is feasible and its fix grows from 1).
  return bounded_fix(trajectory, v, t0, t1, dt, limits, r, r.feasible(), *boxes);
}

struct FeasibilityCache::Kept {
  std::optional<std::string> identity;  ///< of the trajectory the samples are of, if it has one
  std::vector<FlatOutput> samples;
  std::vector<feasibility_internal::PointKinematics>
      kinematics;                ///< of samples, at the gravity of key[0]
  std::vector<double> sampling;  ///< gravity, t0, t1, dt
  std::vector<double> key;       ///< every other input of the last report
  FeasibilityReport last;
};

FeasibilityCache::FeasibilityCache() : kept_(std::make_unique<Kept>()) {}
FeasibilityCache::~FeasibilityCache() = default;
FeasibilityCache::FeasibilityCache(FeasibilityCache&&) noexcept = default;
FeasibilityCache& FeasibilityCache::operator=(FeasibilityCache&&) noexcept = default;

const FeasibilityReport& FeasibilityCache::report(const Trajectory& trajectory,
                                                  const VehicleParams& v, double t0, double t1,
                                                  double dt, const PathLimits& limits) {
  Kept& k = *kept_;
  const long n = sample_count(t0, t1, dt);
  if (n >= kMaxSamples) {
    k.sampling.clear();  // the kept samples and report are no longer those of the last check
    return k.last = feasibility_report(trajectory, v, t0, t1, dt, limits);
  }
  // Bit for bit (NaN limits included: memcmp, not ==).
  const auto equal = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  };
  const std::vector<double> sampling = {v.gravity_mps2, t0, t1, dt};
  std::vector<double> key = {v.mass_kg,
                             v.max_thrust_N,
                             v.min_thrust_N,
                             v.max_tilt_rad,
                             v.max_yaw_rate_radps,
                             limits.max_speed_mps,
                             limits.max_accel_mps2,
                             limits.max_body_rate_radps,
                             limits.rotor_margin,
                             v.max_body_rate_radps,
                             v.rotors.kf_N_per_radps2,
                             v.rotors.min_speed_radps,
                             v.rotors.max_speed_radps,
                             static_cast<double>(v.rotors.thrust_from_wrench.rows())};
  key.insert(key.end(), v.inertia_b_kgm2.data(), v.inertia_b_kgm2.data() + 9);
  const auto& alloc = v.rotors.thrust_from_wrench;
  key.insert(key.end(), alloc.data(), alloc.data() + alloc.size());
  static_assert(sizeof(FlatOutput) == 19 * sizeof(double), "FlatOutput is compared as 19 doubles");
  // Samples equal to the kept ones from the first on keep their kinematics; the rest are redone.
  // A trajectory with the kept one's identity has its samples: they are not taken again.
  bool same_samples =
      equal(k.sampling, sampling) && k.samples.size() == static_cast<std::size_t>(n + 1);
  if (!same_samples) k.samples.clear(), k.kinematics.clear();
  std::optional<std::string> identity = trajectory.identity();
  const bool same_trajectory = same_samples && identity && identity == k.identity;
  for (long i = 0; i <= n && !same_trajectory; ++i) {
    const FlatOutput y = trajectory.sample(t0 + static_cast<double>(i) * dt);
    const auto j = static_cast<std::size_t>(i);
    if (same_samples && std::memcmp(&k.samples[j], &y, sizeof y) == 0) continue;
    if (same_samples) k.samples.resize(j), k.kinematics.resize(j), same_samples = false;
    k.samples.push_back(y);
    k.kinematics.push_back(point_kinematics(y, v.gravity_mps2));
  }
  k.sampling = sampling;
  k.identity = std::move(identity);
  if (same_samples && equal(k.key, key)) {
    ++reused_;
    return k.last;
  }
  k.key = std::move(key);
  k.last = report_from([&](long i) { return k.samples[static_cast<std::size_t>(i)]; },
                       [&](long i, const FlatOutput&) -> const PointKinematics& {
                         return k.kinematics[static_cast<std::size_t>(i)];
                       },
                       n, v, t0, dt, limits);
  bound_report(trajectory, v, t0, t1, dt, limits, k.last);
  return k.last;
}

namespace {
void throw_unless_feasible(const FeasibilityReport& r) {
  if (!r.feasible()) throw InfeasibleTrajectoryError(r.summary(), r.time_scale);
}
}  // namespace

void check_feasible(const Trajectory& trajectory, const VehicleParams& vehicle, double t0,
                    double t1, double dt, const PathLimits& limits) {
  throw_unless_feasible(feasibility_report(trajectory, vehicle, t0, t1, dt, limits));
}

void check_feasible(FeasibilityCache* cache, const Trajectory& trajectory,
                    const VehicleParams& vehicle, double t0, double t1, double dt) {
  if (!cache) return check_feasible(trajectory, vehicle, t0, t1, dt);
  throw_unless_feasible(cache->report(trajectory, vehicle, t0, t1, dt));
}
}  // namespace flatflight
