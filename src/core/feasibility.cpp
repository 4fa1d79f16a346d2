#include "flatflight/core/feasibility.h"

#include <cmath>
#include <sstream>

#include "flatflight/core/assert.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/flatness_map.h"

namespace flatflight {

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
    const FlatOutput y = trajectory.sample(t);
    const FeedForward ff = feed_forward(y, v.mass_kg, v.gravity_mps2);
    if (ff.status == MapStatus::kFreeFall)
      return FeasibilityViolation{t, "free fall", ff.command.thrust_N, 0.0};
    if (ff.status == MapStatus::kRollSingular)
      return FeasibilityViolation{t, "roll singularity", ff.command.roll_rad, 0.0};
    if (ff.command.thrust_N > v.max_thrust_N)
      return FeasibilityViolation{t, "max_thrust_N", ff.command.thrust_N, v.max_thrust_N};
    if (ff.command.thrust_N < v.min_thrust_N)
      return FeasibilityViolation{t, "min_thrust_N", ff.command.thrust_N, v.min_thrust_N};
    const double tilt = std::acos(std::cos(ff.command.roll_rad) * std::cos(ff.command.pitch_rad));
    if (tilt > v.max_tilt_rad) return FeasibilityViolation{t, "max_tilt_rad", tilt, v.max_tilt_rad};
    if (std::abs(ff.command.yaw_rate_radps) > v.max_yaw_rate_radps)
      return FeasibilityViolation{t, "max_yaw_rate_radps", std::abs(ff.command.yaw_rate_radps),
                                  v.max_yaw_rate_radps};
  }
  return std::nullopt;
}

void check_feasible(const Trajectory& trajectory, const VehicleParams& vehicle, double t0,
                    double t1, double dt) {
  if (auto violation = find_infeasibility(trajectory, vehicle, t0, t1, dt))
    throw InfeasibleTrajectoryError(violation->message());
}

}  // namespace flatflight
