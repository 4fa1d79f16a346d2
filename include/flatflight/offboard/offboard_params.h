#pragma once
// What `flatflight offboard` needs beyond the flight's configuration: the configuration's
// `link` section (README, "Flying a vehicle"; docs/offboard.md).

#include <cstdint>
#include <string>

#include "flatflight/bridge/autopilot_dialect.h"
#include "flatflight/bridge/frame_adapters.h"
#include "flatflight/bridge/thrust_model.h"
#include "flatflight/mocap/pose_filter.h"
#include "flatflight/planning/state_join.h"

namespace flatflight::offboard {

/// The configuration's `link.mocap`: a motion-capture stream the controller flies on, forwarded
/// to the autopilot's estimator (docs/offboard.md, "Motion capture").
struct MocapParams {
  /// none; vrpn://TRACKER@HOST[:PORT] (a VRPN server: Vicon Tracker, Motive, Qualisys);
  /// udpin://HOST:PORT (MAVLink ODOMETRY from a mocap bridge, in the frame its frame_id names).
  std::string source = "none";
  std::uint64_t sensor = 0;  ///< the VRPN tracker's sensor
  /// The VRPN stream's world frame and rigid-body axes (bridge/frame_adapters.h).
  bridge::WorldFrame frame = bridge::WorldFrame::kZUp;
  /// How old a pose is when it arrives (the system's processing and the network) [s].
  double latency_s = 0.0;
  /// Send each pose to the autopilot's estimator (PX4: ODOMETRY for EKF2's external vision;
  /// ArduPilot: VISION_POSITION_ESTIMATE), at most forward_rate_hz.
  bool forward = true;
  double forward_rate_hz = 50.0;
  mocap::PoseFilterParams filter;
  bool enabled() const { return source != "none"; }
  bool vrpn() const { return source.rfind("vrpn://", 0) == 0; }
  std::string validate() const;
};

struct OffboardParams {
  bridge::Autopilot autopilot = bridge::Autopilot::kPx4;
  std::uint8_t system_id = 245;     ///< ours (a companion computer's)
  std::uint8_t component_id = 191;  ///< MAV_COMP_ID_ONBOARD_COMPUTER
  /// Rate asked of the state telemetry; each state message is one control step [Hz].
  double telemetry_rate_hz = 100.0;
  /// A state older than this (wall clock) is lost telemetry: failsafe [s].
  double telemetry_timeout_s = 0.5;
  /// How long to wait for the autopilot's first heartbeat and state [s].
  double connect_timeout_s = 10.0;
  /// Setpoints streamed before the mode is requested (PX4 wants > 2 Hz beforehand) [s].
  double stream_before_mode_s = 1.0;
  /// How long a mode change or arming may take to show in the heartbeat [s].
  double command_timeout_s = 5.0;
  /// Without --arm: how long to wait for the pilot to arm [s].
  double arm_wait_s = 60.0;
  /// The ramp to the trajectory's start is refused beyond this distance [m].
  double max_start_distance_m = 3.0;
  /// The ramp's and the final stop's limits.
  JoinLimits ramp{1.0, 1.0, 1.0};
  /// Held at the end of the trajectory before the hand-over [s].
  double hold_s = 2.0;
  /// The autopilot mode handed over to at the end (hold or land).
  bridge::FlightMode end_mode = bridge::FlightMode::kHold;
  /// The mode asked for in a failsafe (hold or land).
  bridge::FlightMode failsafe_mode = bridge::FlightMode::kHold;
  /// A position error beyond this while flying is a failsafe [m].
  double max_position_error_m = 1.0;
  /// Thrust curve; hover_throttle_auto takes the hover throttle from the vehicle model (the
  /// weight over the largest thrust), otherwise thrust.hover_throttle as measured on the vehicle.
  bridge::ThrustCurveParams thrust;
  bool hover_throttle_auto = true;
  /// Estimate the hover throttle in flight from the vertical acceleration (thrust_model.h).
  bool hover_estimator = true;
  bridge::HoverEstimatorParams estimator;
  /// The motors' time constant the estimator delays the sent thrust by [s]; auto (the default):
  /// the vehicle's vehicle.motor_tau_s.
  double thrust_lag_s = 0.0;
  bool thrust_lag_auto = true;
  /// How much older a state is than its time stamp (a motion-capture latency the autopilot
  /// does not predict away): the estimator sets it against the thrust sent that much earlier
  /// [s]; auto (the default): controller.latency_compensation_s.
  double state_delay_s = 0.0;
  bool state_delay_auto = true;
  MocapParams mocap;
  /// Fly on the velocity of the reported positions (the constant-acceleration filter of
  /// mocap/pose_filter.h, velocity_filter) instead of the reported velocity: PX4's EKF2 on SIH's
  /// GPS reported a velocity 0.30 m/s rms away from the rate of its own position, which the
  /// LQR's velocity gain turns into about 1 m/s^2 of acceleration the position does not need.
  bool velocity_from_position = false;
  mocap::PoseFilterParams velocity_filter{0.001, 4.0};
  /// The rule broken, as "key = value is not allowed: ...", or empty.
  std::string validate() const;
};

}  // namespace flatflight::offboard
