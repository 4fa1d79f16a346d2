#pragma once
// Waypoint planning: the minimum-snap trajectory through a list of NED waypoints, starting and
// ending at rest, beyond the paper (whose trajectories are closed-form).
//
// Each segment i (duration T_i) and axis is a degree-7 polynomial minimising the integral of the
// squared snap with the waypoints (and any fixed derivatives) held: continuous up to the 6th
// derivative at a pass-through waypoint, at rest at a stop and at both ends. The solve is
// min_snap_solver.h's, O(m) for m segments. The result is checked after the solve (waypoints,
// fixed derivatives and the optimality conditions to 1e-9), never trusted. The heading is
// constant, a constant rate, per waypoint (a second minimum-snap solve on the unwrapped headings,
// at rest at stops, C6 elsewhere, each turn the shorter way) or along the path (along_path.h).
// Feasibility for a vehicle is checked with feasibility.h like any trajectory; time_allocation.h
// chooses the segment times.

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flatflight/core/trajectories.h"
#include "flatflight/planning/along_path.h"
#include "flatflight/planning/min_snap_solver.h"

namespace flatflight {

/// What a waypoint fixes besides its position. Default: a pass-through waypoint (velocity,
/// acceleration and jerk free and continuous). The first and last waypoints are at rest.
struct WaypointConstraint {
  bool stop = false;                     ///< rest there: velocity, acceleration and jerk zero
  double hold_s = 0.0;                   ///< > 0: stop and stay for this long [s]
  std::optional<Vec3> velocity_ned_mps;  ///< pass through at this velocity (not at a stop)
  std::optional<double> psi_rad;         ///< heading there [rad] (heading mode kWaypoints)
};

struct WaypointParams {
  static constexpr std::size_t kMaxWaypoints = 100001;
  /// A local NED frame's reach [m]: every coordinate within +-1e5 m (beyond, the solve's powers
  /// of the segment times overflow or lose every digit of a course's metres).
  static constexpr double kMaxCoordinate_m = 1e5;
  /// Each segment's time, given or distance / speed_mps, within [1e-9, 1e5] s (a flight's most).
  static constexpr double kMinSegment_s = 1e-9, kMaxSegment_s = 1e5;
  /// At least 2 points, NED [m]. Default: a 1 m box flown at 1 to 1.5 m altitude.
  std::vector<Vec3> waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1.5), Vec3(1, 1, -1),
                                       Vec3(0, 1, -1.5), Vec3(0, 0, -1)};
  /// Duration of each segment [s] (waypoints - 1 entries); empty: distance / speed_mps.
  std::vector<double> segment_s;
  double speed_mps = 0.5;  ///< average speed that sets the segment times when segment_s is empty
  /// kConstant, kRate, kWaypoints (every waypoint gives psi_rad) or kAlongPath.
  HeadingProfile heading;
  /// Empty (every interior waypoint passes through) or one per waypoint.
  std::vector<WaypointConstraint> constraints;
  /// The broken rule, or empty. times_allocated: the segment times are a time allocation's to
  /// choose (speed_mps and segment_s are not read).
  std::string validate(bool times_allocated = false) const;
};

class MinSnapTrajectory final : public Trajectory {
 public:
  /// Throws ConfigError when params.validate() fails.
  explicit MinSnapTrajectory(const WaypointParams& params);
  /// Before 0 and after the last waypoint the vehicle rests at the first / last waypoint.
  FlatOutput sample(double t_s) const override;
  /// sample(t_s).p_ned_m alone (the same numbers), for checks that need no derivative: the
  /// corridor's dense sampling.
  Vec3 position_ned_m(double t_s) const;
  /// Total duration [s].
  double period_s() const override { return knots_.back(); }
  /// Bounds from each segment's polynomials (their Bernstein coefficients over the part of the
  /// segment in [t0_s, t1_s]) and the heading's, across every segment the interval spans.
  std::optional<FlatOutputBox> enclose(double t0_s, double t1_s) const override;
  /// The knot times.
  std::vector<double> breakpoints_s() const override { return knots_; }
  /// Times at which the waypoints are reached [s] (first is 0).
  const std::vector<double>& knot_times_s() const { return knots_; }
  /// Integral of the squared snap over the whole trajectory [m^2/s^7] (sum of the axes).
  double snap_cost() const { return solution_.cost; }
  /// d snap_cost / d T_i per segment of the solve (a hold is a segment too) [m^2/s^8].
  const std::vector<double>& snap_cost_gradient() const { return solution_.cost_gradient; }
  /// Durations of the segments, holds included [s].
  const std::vector<double>& segment_s() const { return segment_s_; }
  /// Which waypoint each knot is (a hold's second knot repeats its waypoint's index).
  const std::vector<std::size_t>& knot_waypoint() const { return knot_waypoint_; }
  /// Per segment: 8 x 3 coefficients (n, e, d) in tau = (t - t_i) / T_i.
  const std::vector<SegmentCoeffs>& coefficients() const { return solution_.coeffs; }
  const WaypointParams& params() const { return params_; }

 private:
  /// Checks the solution against the knots it was solved for (their positions and fixed
  /// derivatives); throws ConfigError when it misses them.
  void verify(const std::vector<MinSnapKnot>& knots) const;
  /// The segment holding t_s and the fraction tau in [0, 1] through it (clamped outside).
  std::pair<std::size_t, double> locate(double t_s) const;
  WaypointParams params_;
  std::vector<std::size_t> knot_waypoint_;
  std::vector<double> segment_s_, knots_;
  MinSnapSolution solution_;
  std::vector<SegmentCoeffs> heading_coeffs_;  ///< kWaypoints: 8 x 1 per segment
  std::optional<AlongPathHeading> along_;
  Interval cos_psi0_, sin_psi0_;  ///< the constant heading's, for its bounds
};

}  // namespace flatflight
