#pragma once
// A trajectory that joins two flight states in a given time: from rest at the vehicle's
// position to the start of a mission (position, velocity, acceleration and jerk matched), or
// from a mission's end to rest.
//
// Each position axis is the degree-7 polynomial in tau = t / T that takes p, v, a and j of
// both ends (8 conditions, 8 coefficients), so the reference's thrust and body rates are
// continuous at the joins; the heading is the quintic that takes psi, psi' and psi'' of both
// ends, turning the shorter way (the end heading shifted by a multiple of 2 pi, kept
// continuous with what follows by end_offset_rad()). Snap and the heading's jerk may jump at
// the joins. Before t = 0 it holds the start and after T the end (extrapolated with the end
// velocity would leave the join; a hold is what a caller sequencing pieces expects).
//
// join_time_s picks the shortest T on a grid (factor 1.1 from 0.2 s) whose speed and
// acceleration (sampled at 200 points) stay within the limits.

#include <array>

#include "flatflight/core/trajectory.h"

namespace flatflight {

class StateJoin final : public Trajectory {
 public:
  /// from, to: the states at t = 0 and t = duration_s (their t_s ignored). Precondition:
  /// duration_s > 0, finite states.
  StateJoin(const FlatOutput& from, const FlatOutput& to, double duration_s);
  FlatOutput sample(double t_s) const override;
  double period_s() const override { return 0.0; }
  double duration_s() const { return T_; }
  /// What was added to to.psi_rad so that the turn is the shorter one (a multiple of 2 pi).
  double end_offset_rad() const { return psi_offset_; }

 private:
  double T_;
  double psi_offset_ = 0.0;
  std::array<std::array<double, 8>, 3> c_{};  // per axis, coefficients of tau^0..tau^7
  std::array<double, 6> h_{};                 // heading, tau^0..tau^5
};

struct JoinLimits {
  double max_speed_mps = 1.0;
  double max_accel_mps2 = 1.0;
  double max_yaw_rate_radps = 1.0;
};

/// The shortest join time within the limits (see above); at most 1e4 s (then the limits are
/// too tight for the states, which the caller's feasibility check reports).
double join_time_s(const FlatOutput& from, const FlatOutput& to, const JoinLimits& limits);

}  // namespace flatflight
