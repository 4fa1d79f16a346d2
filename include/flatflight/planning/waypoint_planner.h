#pragma once
// The waypoint planner: segment times (time_allocation.h) and a corridor around the straight
// polygon, then one minimum-snap path that meets both.
//
// Corridor: every sample of segment i (waypoint i to i + 1) must lie within corridor_m of the
// straight line segment between them. Where a segment leaves it, a pass-through waypoint is
// inserted at the segment's midpoint (its time split in half, or the times allocated again)
// and the path solved again, at most 12 rounds; then a segment still outside is refused with
// its waypoints, the time and the distance. Holds stay on their point, so they never leave it.

#include <limits>
#include <optional>
#include <vector>

#include "flatflight/planning/time_allocation.h"

namespace flatflight {

struct WaypointPlanParams {
  WaypointParams path;
  std::optional<TimeAllocationParams> allocation;  ///< none: path.segment_s or speed_mps
  double corridor_m = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no corridor
  double check_dt_s = 0.002;  ///< corridor sampling step [s] (at least 20 samples a segment)
};

struct WaypointPlan {
  /// The path to fly: the waypoints with any inserted ones, and every segment time.
  WaypointParams path;
  /// Per waypoint of path: the index of the user's waypoint, or of the segment it was
  /// inserted in (then inserted[i] is true).
  std::vector<std::size_t> source;
  std::vector<bool> inserted;
  int rounds = 0;  ///< corridor rounds
  std::optional<TimeAllocation> allocation;
  double max_corridor_distance_m = 0.0;  ///< largest distance from the polygon, sampled
};

/// Throws ConfigError (a bad parameter, or a corridor that cannot be met: naming the user's
/// segment, the time and the distance) or InfeasibleTrajectoryError (limits no timing meets).
WaypointPlan plan_waypoints(const WaypointPlanParams& params, const VehicleParams& vehicle);

}  // namespace flatflight
