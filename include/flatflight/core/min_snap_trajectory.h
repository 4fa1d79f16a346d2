#pragma once
// Waypoint planning: the minimum-snap trajectory through a list of NED waypoints, starting and
// ending at rest, beyond the paper (whose trajectories are closed-form).
//
// Each segment i (duration T_i) and axis is a degree-7 polynomial. Minimising the integral of
// the squared snap with the waypoints fixed gives, by the Euler-Lagrange equations, degree-7
// pieces that are continuous up to the 6th derivative at interior waypoints; with velocity,
// acceleration and jerk zero at both ends these 8m conditions determine the 8m coefficients
// (m segments), so the optimum is one banded linear solve (kl = ku = 10) in normalised segment
// time: O(m) time and memory. The result is checked after the solve (waypoints and
// continuity to 1e-9), never trusted. Feasibility for a vehicle is checked with feasibility.h like
// any trajectory.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/core/trajectories.h"

namespace flatflight {

/// What a waypoint fixes besides its position. Default: a pass-through waypoint (velocity,
/// acceleration and jerk free and continuous). The first and last waypoints are at rest.
struct WaypointConstraint {
  bool stop = false;                     ///< rest there: velocity, acceleration and jerk zero
  double hold_s = 0.0;                   ///< > 0: stop and stay for this long [s]
  std::optional<Vec3> velocity_ned_mps;  ///< pass through at this velocity (not at a stop)
};

struct WaypointParams {
  static constexpr std::size_t kMaxWaypoints = 100001;
  /// At least 2 points, NED [m]. Default: a 1 m box flown at 1 to 1.5 m altitude.
  std::vector<Vec3> waypoints_ned_m = {Vec3(0, 0, -1), Vec3(1, 0, -1.5), Vec3(1, 1, -1),
                                       Vec3(0, 1, -1.5), Vec3(0, 0, -1)};
  /// Duration of each segment [s] (waypoints - 1 entries); empty: distance / speed_mps.
  std::vector<double> segment_s;
  double speed_mps = 0.5;  ///< average speed that sets the segment times when segment_s is empty
  HeadingProfile heading;  ///< kConstant or kRate (kRotating is not defined here)
  /// Empty (every interior waypoint passes through) or one per waypoint.
  std::vector<WaypointConstraint> constraints;
  std::string validate() const;
};

class MinSnapTrajectory final : public Trajectory {
 public:
  /// Throws ConfigError when params.validate() fails.
  explicit MinSnapTrajectory(const WaypointParams& params);
  /// Before 0 and after the last waypoint the vehicle rests at the first / last waypoint.
  FlatOutput sample(double t_s) const override;
  /// Total duration [s].
  double period_s() const override { return knots_.back(); }
  /// Times at which the waypoints are reached [s] (first is 0).
  const std::vector<double>& knot_times_s() const { return knots_; }
  /// Integral of the squared snap over the whole trajectory [m^2/s^7] (sum of the axes).
  double snap_cost() const;

 private:
  void verify(const std::vector<double>& segment_s) const;
  /// The knots' points and fixed derivatives (holds add a knot at the same point).
  std::vector<Vec3> points_;
  /// Per knot, derivatives 1-3 fixed to a value (NED, per second^k), if any.
  std::vector<std::array<std::optional<Vec3>, 4>> fixed_;
  WaypointParams params_;
  std::vector<double> knots_;
  /// Per segment, per axis: 8 coefficients in normalised time tau = (t - t_i) / T_i.
  std::vector<Eigen::Matrix<double, 8, 3>> coeffs_;
};

}  // namespace flatflight
