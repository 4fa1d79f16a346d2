#pragma once
// The vehicle's state as its autopilot reports it over MAVLink: ODOMETRY (position, attitude,
// velocity and rates in one message, as PX4 sends it), or LOCAL_POSITION_NED with the latest
// ATTITUDE_QUATERNION (as both PX4 and ArduPilot send by default).
//
// ODOMETRY's velocity is in its child frame (MAVLink): with child_frame_id BODY_FRD (12, as
// PX4 sends it) it is turned into NED with the message's own attitude; with LOCAL_NED (1) it is
// NED already. Other frames are not decoded (MAV_FRAME_LOCAL_FRD: a frame of unknown heading).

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

class TelemetryDecoder {
 public:
  /// Takes a frame from the autopilot; returns the new state when the frame completes one
  /// (a finite one: NaN fields and unknown frames are dropped and counted).
  std::optional<VehicleState> push(const bridge::MavlinkFrame& frame);
  std::size_t rejected() const { return rejected_; }

 private:
  std::optional<VehicleState> attitude_;  // the latest ATTITUDE_QUATERNION
  std::size_t rejected_ = 0;
};

}  // namespace flatflight::offboard
