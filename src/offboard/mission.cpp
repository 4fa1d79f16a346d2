#include "flatflight/offboard/mission.h"

#include <algorithm>
#include <cmath>

#include "flatflight/core/assert.h"

namespace flatflight::offboard {
namespace {

FlatOutput at_rest(const Vec3& p, double psi) {
  FlatOutput y;
  y.p_ned_m = p;
  y.psi_rad = psi;
  return y;
}

// The limits raised to cover a join's moving end (factor x its speed, acceleration and yaw
// rate): a join to a state faster than the limits could never stay within them.
JoinLimits covering(const JoinLimits& limits, const FlatOutput& end) {
  constexpr double factor = 1.25;
  JoinLimits l = limits;
  l.max_speed_mps = std::max(limits.max_speed_mps, factor * end.v_ned_mps.norm());
  l.max_accel_mps2 = std::max(limits.max_accel_mps2, factor * end.a_ned_mps2.norm());
  l.max_yaw_rate_radps = std::max(limits.max_yaw_rate_radps, factor * std::abs(end.psi_rate_radps));
  return l;
}

}  // namespace

Mission::Mission(const Trajectory& trajectory, double duration_s, const FlatOutput& start,
                 const JoinLimits& limits, double hold_s)
    : trajectory_(trajectory), duration_s_(duration_s), hold_s_(hold_s) {
  FF_DEMAND(duration_s > 0.0 && hold_s >= 0.0);
  const FlatOutput from = at_rest(start.p_ned_m, start.psi_rad);
  const FlatOutput first = trajectory.sample(0.0);
  ramp_limits_ = covering(limits, first);
  ramp_ = std::make_unique<StateJoin>(from, first, join_time_s(from, first, ramp_limits_));
  psi_offset_ = ramp_->end_offset_rad();
  FlatOutput last = trajectory.sample(duration_s);
  last.psi_rad += psi_offset_;
  // The stop starts as fast as the trajectory ends (the ramp's limits may be lower); its
  // point depends on its time, so a few rounds settle both.
  const JoinLimits brake = covering(limits, last);
  double T = 0.2;
  for (int i = 0; i < 8; ++i) {
    const FlatOutput stop = at_rest(last.p_ned_m + 0.5 * T * last.v_ned_mps, last.psi_rad);
    const double next = join_time_s(last, stop, brake);
    if (next <= T) break;
    T = next;
  }
  brake_ = std::make_unique<StateJoin>(
      last, at_rest(last.p_ned_m + 0.5 * T * last.v_ned_mps, last.psi_rad), T);
}

FlatOutput Mission::sample(double t) const {
  FlatOutput y;
  if (t < ramp_s()) {
    y = ramp_->sample(t);
  } else if (t < trajectory_end_s()) {
    y = trajectory_.sample(t - ramp_s());
    y.psi_rad += psi_offset_;
  } else {
    y = brake_->sample(t - trajectory_end_s());  // holds its end after brake_s
  }
  y.t_s = t;
  return y;
}

}  // namespace flatflight::offboard
