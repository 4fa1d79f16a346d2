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

constexpr double kNoJoin_s = 1e4;  // join_time_s's answer when no time fits the limits

// A point at rest on the line of a moving state's velocity, behind it (sign -1: a run-up to
// it) or ahead (sign +1: a run-out from it), k v^2 / 2a away (an even acceleration at the
// limit a would take k = 1): the least k of a few that admits a join within the limits (the
// polynomial's peaks exceed the even profile's), and that join's time.
struct RestJoin {
  FlatOutput rest;
  double duration_s = kNoJoin_s;
};
RestJoin rest_along(const FlatOutput& moving, const JoinLimits& limits, double sign) {
  const double v = moving.v_ned_mps.norm();
  FF_DEMAND(v > 0.0);
  // Behind a climbing start (or ahead of a sinking end) the line of the velocity goes down,
  // towards the ground the vehicle took off from (PX4 SIH, lap 7.5 s: the run-up's rest point
  // 5 cm above it, where the estimate's error put the vehicle on the ground): the rest point is
  // first tried at the same height, along the horizontal velocity (f = 0), then ever nearer the
  // line (f = 1), the highest of them that admits a join within the limits.
  const Vec3 horizontal(moving.v_ned_mps.x(), moving.v_ned_mps.y(), 0.0);
  const Vec3 vertical = moving.v_ned_mps - horizontal;
  const bool raise = sign * moving.v_ned_mps.z() > 0.0 && horizontal.norm() > 1e-3 * v;
  RestJoin r;
  for (const double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    if (f < 1.0 && !raise) continue;
    const Vec3 away = (horizontal + f * vertical).normalized();
    for (const double k : {1.5, 2.0, 3.0, 4.5}) {
      const double d = k * v * v / (2.0 * limits.max_accel_mps2);
      r.rest = at_rest(moving.p_ned_m + sign * away * d, moving.psi_rad);
      r.duration_s =
          sign < 0.0 ? join_time_s(r.rest, moving, limits) : join_time_s(moving, r.rest, limits);
      if (r.duration_s < kNoJoin_s) return r;
    }
  }
  return r;
}

}  // namespace

Mission::Mission(const Trajectory& trajectory, double duration_s, const FlatOutput& start,
                 const JoinLimits& limits, double hold_s, bool climb_first)
    : trajectory_(trajectory), duration_s_(duration_s), hold_s_(hold_s) {
  FF_DEMAND(duration_s > 0.0 && hold_s >= 0.0);
  FlatOutput from = at_rest(start.p_ned_m, start.psi_rad);
  const FlatOutput first = trajectory.sample(0.0);
  ramp_limits_ = covering(limits, first);
  // Each leg from `from` to `to`; `from` becomes its end (the heading kept continuous).
  const auto leg = [&](const FlatOutput& to, double T) {
    ramp_.emplace_back(from, to, T);
    from = to;
    from.psi_rad += ramp_.back().end_offset_rad();
  };
  if (climb_first && first.p_ned_m.z() < from.p_ned_m.z()) {
    // Off the ground straight up to the start's height, heading kept: nothing sideways while
    // the rotors spin up against the ground.
    const FlatOutput above =
        at_rest(Vec3(from.p_ned_m.x(), from.p_ned_m.y(), first.p_ned_m.z()), from.psi_rad);
    leg(above, join_time_s(from, above, limits));
  }
  if (first.v_ned_mps.norm() > limits.max_speed_mps) {
    // A run-up: to rest at a point behind the start, then from there to the moving start
    // (from rest at the start itself no join has room).
    const RestJoin run_up = rest_along(first, ramp_limits_, -1.0);
    run_up_ = true;
    leg(run_up.rest, join_time_s(from, run_up.rest, ramp_limits_));
    leg(first, run_up.duration_s);
  } else {
    leg(first, join_time_s(from, first, ramp_limits_));
  }
  psi_offset_ = ramp_.back().end_offset_rad();
  for (const StateJoin& j : ramp_) ramp_s_ += j.duration_s();
  FlatOutput last = trajectory.sample(duration_s);
  last.psi_rad += psi_offset_;
  // The stop starts as fast as the trajectory ends (the ramp's limits may be lower).
  const JoinLimits brake = covering(limits, last);
  if (last.v_ned_mps.norm() > limits.max_speed_mps) {
    const RestJoin run_out = rest_along(last, brake, 1.0);
    brake_ = std::make_unique<StateJoin>(last, run_out.rest, run_out.duration_s);
    return;
  }
  // Its point depends on its time, so a few rounds settle both.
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
  if (t < ramp_s_) {
    double t0 = 0.0;
    std::size_t i = 0;
    while (i + 1 < ramp_.size() && t >= t0 + ramp_[i].duration_s()) t0 += ramp_[i++].duration_s();
    y = ramp_[i].sample(t - t0);  // each leg starts at its predecessor's shifted heading
  } else if (t < trajectory_end_s()) {
    y = trajectory_.sample(t - ramp_s_);
    y.psi_rad += psi_offset_;
  } else {
    y = brake_->sample(t - trajectory_end_s());  // holds its end after brake_s
  }
  y.t_s = t;
  return y;
}

}  // namespace flatflight::offboard
