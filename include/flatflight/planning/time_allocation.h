#pragma once
// Choosing the segment times of a minimum-snap path (Mellinger & Kumar 2011, with the exact
// gradient of min_snap_solver.h).
//
// Step 1, the distribution: minimise J(T) = snap(T) + rho * sum(T) over the free segment times
// (holds keep theirs), in x = log T (so T > 0), by NLopt's L-BFGS with dJ/dx_i = T_i (H_i + rho).
// With every fixed derivative zero the optimal path is homogeneous in time (T -> k T gives
// p(t / k)), so the distribution does not depend on rho; rho only matters for kWeighted.
// Step 2, the scale: kFastest scales every free time by the one factor at which the first limit
// (the vehicle's thrust, tilt, rates and rotors, and the PathLimits) is reached, the fix of a
// copy sped up tenfold (from step 1's times tenfold faster on) until it breaks a limit
// (feasible_time_scale: the report's fix, bounded between the samples), times 1.001 (room for a
// peak between samples); kWeighted keeps step 1's times if they are feasible and slows them to
// the first limit otherwise. Then the result is rebuilt and checked, bounded between its samples
// (feasible_time_scale); if a rebuilt path (a fixed velocity or a hold makes it inhomogeneous)
// still breaks a limit, it is slowed by the check's factor, then by 1% steps, until it fits. So the
// result is feasible at every instant (to the bounds' 1e-4), or allocate_times throws.
//
// "Fastest" is the fastest among uniformly scaled snap-optimal distributions, not the time-
// optimal path (which rides a limit at every instant): for a single rest-to-rest segment under
// an acceleration limit it takes 1.001 sqrt(7.51 d / a), 1.37 times the bang-bang minimum
// 2 sqrt(d / a).

#include <string>
#include <vector>

#include "flatflight/core/enum_names.h"
#include "flatflight/core/feasibility.h"
#include "flatflight/core/vehicle_params.h"
#include "flatflight/planning/min_snap_trajectory.h"

namespace flatflight {

struct TimeAllocationParams {
  enum class Objective {
    kFastest,   ///< as fast as the limits allow
    kWeighted,  ///< minimise snap + time_weight * duration, then slow to the limits if needed
  };
  Objective objective = Objective::kFastest;
  /// rho [m^2/s^8]: the snap cost [m^2/s^7] one second of flight is worth (kWeighted).
  double time_weight = 1.0;
  PathLimits limits;
  /// Sampling step of the feasibility checks [s] (also at most 1/20 of the shortest segment).
  double check_dt_s = 0.01;
  /// Empty when valid, else a message naming the key.
  std::string validate() const;
};

/// "fastest" or "weighted".
std::span<const EnumName<TimeAllocationParams::Objective>> enum_names(
    TimeAllocationParams::Objective);
const char* to_string(TimeAllocationParams::Objective objective);

struct TimeAllocation {
  std::vector<double> segment_s;  ///< one per waypoint segment, for WaypointParams::segment_s
  double duration_s = 0.0;        ///< of the whole path, holds included [s]
  double snap_cost = 0.0;         ///< [m^2/s^7]
  int evaluations = 0;            ///< minimum-snap solves in step 1
};

/// path.segment_s and path.speed_mps are ignored (the initial guess is each segment's rest-to-
/// rest time at 1 m/s). Throws ConfigError when a parameter is invalid, and
/// InfeasibleTrajectoryError (naming the peak and the limit) when no timing meets the limits,
/// for example when hovering needs more thrust than the vehicle has.
TimeAllocation allocate_times(const WaypointParams& path, const VehicleParams& vehicle,
                              const TimeAllocationParams& params);

}  // namespace flatflight
