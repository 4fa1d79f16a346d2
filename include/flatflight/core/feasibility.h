#pragma once
// Checks, before a flight, that the feed-forward of a trajectory stays inside the vehicle's
// limits (thrust, tilt, yaw rate) and away from the flatness map's singularities.

#include <optional>
#include <string>

#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

struct FeasibilityViolation {
  double t_s = 0.0;      ///< first time the limit is broken [s]
  std::string limit;     ///< which limit: "max_thrust_N", "min_thrust_N", "max_tilt_rad",
                         ///< "max_yaw_rate_radps", "free fall", "roll singularity"
  double value = 0.0;    ///< the value the trajectory needs there
  double allowed = 0.0;  ///< the limit
  std::string message() const;
};

/// Samples the feed-forward on [t0_s, t1_s] every dt_s and returns the first violation, if any.
std::optional<FeasibilityViolation> find_infeasibility(const Trajectory& trajectory,
                                                       const VehicleParams& vehicle, double t0_s,
                                                       double t1_s, double dt_s);

/// Throws InfeasibleTrajectoryError with the violation's message.
void check_feasible(const Trajectory& trajectory, const VehicleParams& vehicle, double t0_s,
                    double t1_s, double dt_s);

}  // namespace flatflight
