#include "flatflight/planning/time_allocation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <sstream>

#include "flatflight/core/cancellation.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight {
namespace {

// The path with these waypoint-segment times (holds keep theirs).
WaypointParams with_times(WaypointParams p, const std::vector<double>& T) {
  p.segment_s = T;
  return p;
}

// Sampling step for a path whose shortest free segment lasts min_T.
double check_step(const TimeAllocationParams& params, const std::vector<double>& T) {
  return std::min(params.check_dt_s, *std::min_element(T.begin(), T.end()) / 20.0);
}

FeasibilityReport report_of(const WaypointParams& p, const std::vector<double>& T,
                            const VehicleParams& v, const TimeAllocationParams& params) {
  const MinSnapTrajectory traj(with_times(p, T));
  return feasibility_report(traj, v, 0.0, traj.period_s(), check_step(params, T), params.limits);
}

std::vector<double> scaled(std::vector<double> T, double k) {
  for (double& t : T) t *= k;
  return T;
}

// Scaled to a limit, 0.1% slower than the boundary found on the samples: between samples a
// peak can sit a little higher (feasibility.h).
constexpr double kMargin = 1.001;
// How much a rebuilt path may be slowed beyond its scale before it is refused.
constexpr double kMaxRegrowth = 4.0;

}  // namespace

std::span<const EnumName<TimeAllocationParams::Objective>> enum_names(
    TimeAllocationParams::Objective) {
  using O = TimeAllocationParams::Objective;
  static constexpr EnumName<O> kNames[] = {{O::kFastest, "fastest"}, {O::kWeighted, "weighted"}};
  return kNames;
}

const char* to_string(TimeAllocationParams::Objective objective) { return enum_name(objective); }

std::string TimeAllocationParams::validate() const {
  if (auto m = limits.validate(); !m.empty()) return m;
  if (auto m = check_range("trajectory.time_weight", time_weight, 1e-12, 1e12,
                           "must be in [1e-12, 1e12] m^2/s^8");
      !m.empty())
    return m;
  return check_range("trajectory.check_dt_s", check_dt_s, 1e-4, 1.0, "must be in [1e-4, 1] s");
}

TimeAllocation allocate_times(const WaypointParams& path, const VehicleParams& vehicle,
                              const TimeAllocationParams& params) {
  if (auto m = params.validate(); !m.empty()) throw ConfigError(m);
  WaypointParams p = path;
  p.segment_s.clear();
  if (auto m = p.validate(true); !m.empty()) throw ConfigError("waypoints: " + m);
  const auto& w = p.waypoints_ned_m;
  const std::size_t m = w.size() - 1;
  std::vector<double> T0(m);
  // A first guess at 1 m/s, inside the segments' time range (WaypointParams::kMaxSegment_s).
  for (std::size_t i = 0; i < m; ++i)
    T0[i] = std::clamp((w[i + 1] - w[i]).norm() / 1.0, 0.1, 0.1 * WaypointParams::kMaxSegment_s);

  // Step 1 on the position alone (the heading does not enter the snap cost).
  WaypointParams shape = p;
  shape.heading = HeadingProfile{};
  for (auto& c : shape.constraints) c.psi_rad.reset();
  TimeAllocation out;
  auto solve = [&](const std::vector<double>& T) {
    ++out.evaluations;
    return MinSnapTrajectory(with_times(shape, T));
  };
  const MinSnapTrajectory first = solve(T0);
  double total0 = 0.0;
  for (double t : T0) total0 += t;
  // kFastest: the rho whose optimum keeps T0's overall scale (d/dk of k^-7 S + rho k sum T).
  const double rho = params.objective == TimeAllocationParams::Objective::kWeighted
                         ? params.time_weight
                         : 7.0 * first.snap_cost() / total0;
  // The solver's segments: a hold connects two knots of the same waypoint.
  const auto& kw = first.knot_waypoint();
  std::vector<long> free_index(first.segment_s().size(), -1);
  for (std::size_t s = 0; s + 1 < kw.size(); ++s)
    if (kw[s] != kw[s + 1]) free_index[s] = static_cast<long>(kw[s]);
  std::vector<double> best_x(m);
  double best_J = HUGE_VAL;
  // NLopt turns an exception from the objective into its own: a cancellation is kept here and
  // rethrown after it stopped.
  std::exception_ptr cancelled;
  auto objective = [&](const std::vector<double>& x, std::vector<double>& grad) {
    if (cancel_requested()) {
      cancelled = std::make_exception_ptr(Cancelled());
      throw nlopt::forced_stop();
    }
    std::vector<double> T(m);
    for (std::size_t i = 0; i < m; ++i) T[i] = std::exp(x[i]);
    try {
      const MinSnapTrajectory traj = solve(T);
      double J = traj.snap_cost();
      if (!grad.empty()) std::fill(grad.begin(), grad.end(), 0.0);
      for (std::size_t i = 0; i < m; ++i) J += rho * T[i];
      const auto& g = traj.snap_cost_gradient();
      if (!grad.empty())
        for (std::size_t s = 0; s < g.size(); ++s)
          if (free_index[s] >= 0) {
            const auto i = static_cast<std::size_t>(free_index[s]);
            grad[i] = T[i] * (g[s] + rho);
          }
      if (J < best_J) best_J = J, best_x = x;
      return J;
    } catch (const ConfigError&) {
      return HUGE_VAL;  // times too different to solve accurately: not a candidate
    }
  };
  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(m));
  std::vector<double> x(m), lo(m), hi(m);
  for (std::size_t i = 0; i < m; ++i) {
    x[i] = std::log(T0[i]);
    lo[i] = x[i] - std::log(1e3);
    hi[i] = x[i] + std::log(1e3);
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  using Fn = decltype(objective);
  opt.set_min_objective([](const std::vector<double>& xv, std::vector<double>& g,
                           void* data) { return (*static_cast<Fn*>(data))(xv, g); },
                        &objective);
  opt.set_ftol_rel(1e-7);
  opt.set_xtol_rel(1e-5);
  opt.set_maxeval(300);
  double J = 0.0;
  best_x = x;
  try {
    opt.optimize(x, J);
  } catch (const std::runtime_error&) {
    // NLopt gave up (roundoff, or a start already optimal): the best point seen is kept
  }
  if (cancelled) std::rethrow_exception(cancelled);
  std::vector<double> T(m);
  for (std::size_t i = 0; i < m; ++i) T[i] = std::exp(best_x[i]);

  // Step 2: the scale, from the checks' verdicts and fixes alone (feasible_time_scale: 1 when
  // feasible); a path no slower flight fixes is refused with the report of the times held then
  // (step 1's, not a sped-up probe's).
  const auto refuse = [&] {
    const FeasibilityReport r = report_of(p, T, vehicle, params);
    throw InfeasibleTrajectoryError(r.summary(), r.time_scale);
  };
  const auto scale_of = [&](const std::vector<double>& times) {
    const MinSnapTrajectory traj(with_times(p, times));
    const double k = feasible_time_scale(traj, vehicle, 0.0, traj.period_s(),
                                         check_step(params, times), params.limits);
    if (!std::isfinite(k)) refuse();
    return k;
  };
  if (params.objective == TimeAllocationParams::Objective::kFastest) {
    // Sped up until a limit is broken, from 10 times faster on: the fix of a broken path is the
    // boundary (every slower flight fits), so step 1's own times need no check of their own.
    double faster = 0.1;
    double k = scale_of(scaled(T, faster));
    while (k == 1.0 && faster > 1e-6) {
      faster *= 0.1;
      k = scale_of(scaled(T, faster));
    }
    T = scaled(T, faster * k * kMargin);
  } else if (const double k = scale_of(T); k != 1.0) {
    T = scaled(T, k * kMargin);
  }
  // The check of the result as it will fly (its own heading, its holds). A path the scale
  // leaves beyond a limit (fixed velocities at waypoints do not scale with the times) is slowed
  // by its check's factor, then by 1% steps, at most kMaxRegrowth in all: beyond that the fixed
  // velocities, not the timing, break the limit, and slowing further only grows the path.
  double regrown = 1.0;
  for (int attempt = 0;; ++attempt) {
    const MinSnapTrajectory traj(with_times(p, T));
    const double fix = feasible_time_scale(traj, vehicle, 0.0, traj.period_s(),
                                           check_step(params, T), params.limits);
    if (fix == 1.0) {
      out.segment_s = T;
      out.duration_s = traj.period_s();
      out.snap_cost = traj.snap_cost();
      return out;
    }
    // The exact factor, unless the path is inhomogeneous enough to need more than a few tries.
    const double grow = std::max(attempt < 3 ? 1.0 + 1e-9 : 1.01, fix);
    const double longest = *std::max_element(T.begin(), T.end());
    if (!std::isfinite(fix) || regrown * grow > kMaxRegrowth ||
        longest * grow > WaypointParams::kMaxSegment_s) {
      if (!std::isfinite(fix)) refuse();
      const FeasibilityReport r = report_of(p, T, vehicle, params);
      std::ostringstream message;
      message.precision(3);
      message << r.summary() << "; slowed " << regrown
              << " times more it still did not fit: the waypoints' fixed velocities "
                 "(velocity_ned_mps), which do not slow with the times, keep it beyond the "
                 "limit (lower them or raise the limit)";
      throw InfeasibleTrajectoryError(message.str(), std::numeric_limits<double>::infinity());
    }
    T = scaled(T, grow);
    regrown *= grow;
  }
}

}  // namespace flatflight
