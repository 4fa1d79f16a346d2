#pragma once
// The vehicle's state as its autopilot reports it over MAVLink, from one source per dialect
// (PX4 streams both, and mixing them steps the clock back: ODOMETRY carries the estimator's
// sample time in us, LOCAL_POSITION_NED its publication time in ms):
//   ODOMETRY     PX4: position, attitude, velocity and rates of one estimator sample;
//   LOCAL_POSITION_NED with the latest ATTITUDE_QUATERNION   ArduPilot (it sends no ODOMETRY).
// The other source's messages are ignored.
//
// ODOMETRY's velocity is in its child frame (MAVLink): with LOCAL_NED (1, as PX4's EKF2
// publishes it) it is NED; with BODY_FRD (12) it is turned into NED with the message's own
// attitude. Other frames are not decoded (MAV_FRAME_LOCAL_FRD: a frame of unknown heading).
//
// A state no newer than the last one taken (the same sample again, a clock stepping back) is
// dropped and counted: each state is one control step on the vehicle's clock. So is one whose
// clock ran ahead of the wall clock since the last by more than kMaxClockLead_s (a UNIX-epoch
// stamp, a rebooted autopilot): a telemetry fault, never the end of a mission; if it persists
// no state is taken and the client's telemetry timeout fails safe.

#include <Eigen/Geometry>
#include <optional>

#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/types.h"

namespace flatflight::offboard {

struct VehicleState {
  double time_s = 0.0;                    ///< the autopilot's clock (time since its boot) [s]
  ControlState x = ControlState::Zero();  ///< p [m], v [m/s] NED, psi [rad]
  Eigen::Quaterniond q_ib = Eigen::Quaterniond::Identity();  ///< body FRD -> NED
  EulerAngles attitude;
  Vec3 omega_b_radps = Vec3::Zero();
};

enum class StateSource { kOdometry, kLocalPositionAndAttitude };

/// The rule every stream of stamped states keeps (the autopilot's telemetry, a motion capture's
/// poses): a stamp is taken when it is newer than the last taken and its clock has not run ahead
/// of the wall clock since then by more than kMaxClockLead_s (a simulator faster than real time
/// stays well inside; a UNIX-epoch stamp or a rebooted source does not).
class StampOrder {
 public:
  static constexpr double kMaxClockLead_s = 0.5;
  enum class Verdict { kTaken, kStale, kJumped };
  /// Checks stamp_s (finite), received at wall time now_s; remembers it when taken.
  Verdict take(double stamp_s, double now_s);

 private:
  bool has_last_ = false;
  double last_stamp_s_ = 0.0, last_wall_s_ = 0.0;
};

class TelemetryDecoder {
 public:
  explicit TelemetryDecoder(StateSource source = StateSource::kOdometry) : source_(source) {}
  /// How far the vehicle's clock may run ahead of the wall clock between two states [s].
  static constexpr double kMaxClockLead_s = StampOrder::kMaxClockLead_s;
  /// Takes a frame from the autopilot, received at wall time now_s; returns the new state when
  /// the frame completes one (finite, newer than the last, its clock not jumped: NaN fields,
  /// unknown frames, old states and jumps are dropped and counted).
  std::optional<VehicleState> push(const bridge::MavlinkFrame& frame, double now_s);
  std::size_t rejected() const { return rejected_; }
  std::size_t stale() const { return stale_; }
  std::size_t clock_jumps() const { return clock_jumps_; }

 private:
  StateSource source_;
  std::optional<VehicleState> attitude_;  // the latest ATTITUDE_QUATERNION
  StampOrder order_;
  std::size_t rejected_ = 0, stale_ = 0, clock_jumps_ = 0;
};

}  // namespace flatflight::offboard
