#pragma once
// The whole flight the offboard program flies, as one trajectory on its own clock (t = 0 when
// the vehicle, armed and in offboard mode, starts to move):
//
//   [0, ramp_s)                    ramp: a StateJoin from rest at the vehicle's position and
//                                  heading to the trajectory's start state (p, v, a, j, psi);
//                                  for a start faster than the ramp's speed limit two: to
//                                  rest at a run-up point behind the start, then from there
//                                  to the start; from the ground a straight climb to the
//                                  start's height before them
//   [ramp_s, ramp_s + duration_s)  the trajectory, its heading shifted by whole turns so that
//                                  it continues the ramp's
//   [.., .. + brake_s)             brake: a StateJoin from the trajectory's end state to rest
//   [end_s - hold_s, end_s]        hold at the stopping point
//
// Ramp and brake take the shortest times within the ramp limits (join_time_s), raised to
// 1.25 x the speed, acceleration and yaw rate of the state they join (a trajectory starting
// faster than link.ramp_speed_mps is joined at its own speed). A start faster than the ramp's
// speed limit gets a run-up from a point at rest k v^2 / (2 a) behind it along its velocity (a:
// the raised acceleration limit; k the least of 1.5, 2, 3, 4.5 that admits a join), and an end
// faster than it a run-out to a point so far ahead. Where that line goes down (behind a climb,
// ahead of a descent) the point is raised: at the state's height along the horizontal velocity
// first, then 1/4, 1/2, 3/4 of the way back to the line, the first that admits a join. Otherwise
// the brake stops at p_end + v_end brake_s / 2, where an even deceleration from v_end would.

#include <memory>
#include <vector>

#include "flatflight/core/trajectory.h"
#include "flatflight/planning/state_join.h"

namespace flatflight::offboard {

class Mission final : public Trajectory {
 public:
  /// trajectory must outlive the mission. start: the vehicle at rest (its velocity and
  /// derivatives are ignored). climb_first: the vehicle is on the ground, so the ramp rises
  /// straight up to the start's height first. Precondition: duration_s > 0, hold_s >= 0.
  Mission(const Trajectory& trajectory, double duration_s, const FlatOutput& start,
          const JoinLimits& limits, double hold_s, bool climb_first = false);
  FlatOutput sample(double t_s) const override;
  double period_s() const override { return 0.0; }
  double ramp_s() const { return ramp_s_; }
  /// Whether the ramp has a run-up (a start faster than the ramp's speed limit).
  bool has_run_up() const { return run_up_; }
  /// The ramp's legs: [climb,] [to the run-up point,] to the start.
  const std::vector<StateJoin>& ramp_legs() const { return ramp_; }
  /// The ramp's limits as flown (the configured ones, raised to cover the start state).
  const JoinLimits& ramp_limits() const { return ramp_limits_; }
  double duration_s() const { return duration_s_; }
  double brake_s() const { return brake_->duration_s(); }
  /// When the trajectory starts and ends on the mission's clock [s].
  double trajectory_start_s() const { return ramp_s(); }
  double trajectory_end_s() const { return ramp_s() + duration_s_; }
  double end_s() const { return trajectory_end_s() + brake_s() + hold_s_; }

 private:
  const Trajectory& trajectory_;
  double duration_s_, hold_s_;
  double psi_offset_ = 0.0;
  JoinLimits ramp_limits_;
  std::vector<StateJoin> ramp_;
  double ramp_s_ = 0.0;
  bool run_up_ = false;
  std::unique_ptr<StateJoin> brake_;
};

}  // namespace flatflight::offboard
