#pragma once
// What PX4 and ArduPilot each expect of an offboard / guided attitude setpoint, and the
// commands that switch their modes (link.autopilot: px4 | ardupilot).
//
// SET_ATTITUDE_TARGET per command mode (type_mask bits: 0x01 / 0x02 / 0x04 ignore the body
// roll / pitch / yaw rate, 0x80 ignore the attitude):
//   mode               PX4 (offboard)                         ArduPilot Copter (guided)
//   attitude_yaw_rate  0x03: attitude + yaw rate, the rate    0x00: attitude + the body rates
//                      given as psi' (PX4 applies it about    R^T (0, 0, psi') of that heading
//                      the world z axis, yaw_sp_move_rate)    rate (4.6+ rejects a partial
//                                                             mask; it turns its target by
//                                                             the body rates every loop)
//   attitude_rates     0x00: attitude + body rates p, q, r    0x00: attitude + all three rates
//   rates              0x80: body rates only (CTBR)           0x80: body rates only
// In attitude_yaw_rate mode the quaternion carries the measured heading: both autopilots turn
// it at psi', so their heading loops have nothing to correct and the LQR closes the heading.
// Thrust: the newtons of the command through the vehicle's thrust curve (thrust_model.h) to
// the normalised thrust both take. On ArduPilot `thrust` is a thrust only with GUID_OPTIONS
// bit 3 set (otherwise it is read as a climb rate): the user must set it (docs/offboard.md); it
// is a fraction of the largest thrust (ArduPilot linearises its motors: curve factor 0), and
// ArduPilot multiplies it by its angle boost (thrust_boost), which the sender divides out.
// Modes: MAV_CMD_DO_SET_MODE (176) with base mode MAV_MODE_FLAG_CUSTOM_MODE_ENABLED (1) and
// custom mode PX4 main mode 6 (OFFBOARD) or ArduPilot Copter mode 4 (GUIDED); arming:
// MAV_CMD_COMPONENT_ARM_DISARM (400); telemetry rates: MAV_CMD_SET_MESSAGE_INTERVAL (511).

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>

#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/bridge/thrust_model.h"
#include "flatflight/core/command.h"

namespace flatflight::bridge {

enum class Autopilot { kPx4, kArduPilot };
/// "px4", "ardupilot": the names of dialect_traits().
std::span<const EnumName<Autopilot>> enum_names(Autopilot);
const char* to_string(Autopilot a);
std::optional<Autopilot> parse_autopilot(const std::string& s);

constexpr std::uint8_t kIgnoreRollRate = 0x01;
constexpr std::uint8_t kIgnorePitchRate = 0x02;
constexpr std::uint8_t kIgnoreYawRate = 0x04;
constexpr std::uint8_t kIgnoreAttitude = 0x80;

struct Setpoint {
  SetAttitudeTarget message;
  std::uint32_t thrust_flags = kThrottleOk;  ///< ThrustFlags of the thrust conversion
};

/// The heading rate psi' [rad/s] of a body turning about world z at body yaw rate r at roll and
/// pitch: in such a turn the world rate (0, 0, psi') is (-psi' sin theta, psi' sin phi cos
/// theta, psi' cos phi cos theta) in the body, so psi' = r / (cos phi cos theta); r itself when
/// the vehicle is tilted beyond about 84 deg (cos phi cos theta <= 0.1).
double heading_rate_from_yaw_rate(double r_radps, double roll_rad, double pitch_rad);

/// The setpoint for a command. psi_rad: the heading of the attitude in attitude_yaw_rate mode
/// (the command carries roll and pitch only); psi_rate_radps: the heading rate psi' the
/// autopilot turns it at in that mode. A non-finite thrust sends the hover throttle and
/// says so in thrust_flags; non-finite angles or rates are sent as a level hover.
Setpoint attitude_setpoint(Autopilot a, const Command& c, double psi_rad, double psi_rate_radps,
                           const ThrustCurve& thrust, std::uint32_t time_boot_ms,
                           std::uint8_t target_system = 1, std::uint8_t target_component = 1);

/// The modes the offboard program asks for: the one it flies in (PX4 OFFBOARD, ArduPilot
/// GUIDED), and the autopilot's own position hold (PX4 AUTO.LOITER, ArduPilot LOITER) and
/// landing (PX4 AUTO.LAND, ArduPilot LAND) it hands over to at the end or in a failsafe.
enum class FlightMode { kOffboard, kHold, kLand, kOther };
std::span<const EnumName<FlightMode>> enum_names(FlightMode);
const char* to_string(FlightMode m);
/// A mode as an autopilot numbers it: PX4 a main and a sub mode, ArduPilot Copter a mode
/// number (sub 0).
struct ModeNumbers {
  std::uint32_t main = 0, sub = 0;
};
/// What differs between the autopilots, one row each: what a new dialect fills in.
struct DialectTraits {
  Autopilot autopilot;
  const char* name;                  ///< link.autopilot
  ModeNumbers offboard, hold, land;  ///< the FlightMode values' numbers
  /// HEARTBEAT custom_mode as main << 16 | sub << 24 (PX4), else the mode number (ArduPilot).
  bool packs_sub_mode;
  /// In attitude_yaw_rate mode the heading rate psi' goes as the body rates R^T (0, 0, psi')
  /// with type_mask 0 (ArduPilot: body-frame rates, all or none), or in the body yaw-rate field
  /// with 0x03 (PX4: it turns its yaw setpoint about world z at that rate).
  bool heading_rate_as_body_rates;
  /// The vehicle state to ask for: ODOMETRY (PX4) or LOCAL_POSITION_NED and
  /// ATTITUDE_QUATERNION (ArduPilot).
  bool streams_odometry;
  /// External vision (motion capture) goes to the estimator as ODOMETRY (PX4's EKF2, with
  /// estimator_type VISION: PX4 routes MOCAP to a topic EKF2 does not read) or as
  /// VISION_POSITION_ESTIMATE (ArduPilot's EKF3).
  bool vision_as_odometry;
  /// The autopilot divides SET_ATTITUDE_TARGET's thrust by the cosine of its current tilt
  /// (ArduPilot's angle boost, ATC_ANGLE_BOOST = 1 by default: AC_AttitudeControl_Multi::
  /// get_throttle_boosted); the offboard program sends the thrust times that cosine.
  bool boosts_thrust_by_tilt;
  /// The autopilot streams the landed state (EXTENDED_SYS_STATE) unasked (PX4), or it must be
  /// asked for (ArduPilot streams nothing by default).
  bool streams_landed_state;
};
std::span<const DialectTraits> dialect_traits();
const DialectTraits& dialect(Autopilot a);

/// A motion-capture pose for the autopilot's estimator, in NED / FRD.
struct VisionSample {
  std::uint64_t time_usec = 0;  ///< when it was captured, on the clock our TIMESYNC answers give
  Vec3 p_ned_m = Vec3::Zero();
  Eigen::Quaterniond q_ned_frd = Eigen::Quaterniond::Identity();
  double position_variance_m2 = 0.0, attitude_variance_rad2 = 0.0;
  std::uint8_t reset_counter = 0;
};
/// MAV_FRAME
constexpr std::uint8_t kFrameLocalNed = 1, kFrameLocalEnu = 4, kFrameBodyFrd = 12,
                       kFrameLocalFrd = 20;
/// MAV_ESTIMATOR_TYPE: 0 unknown, 1 naive, 2 vision, 3 VIO, ... 6 mocap.
constexpr std::uint8_t kEstimatorVision = 2, kEstimatorVio = 3, kEstimatorMocap = 6;
/// The dialect's message: PX4 ODOMETRY (frame_id LOCAL_NED: the pose is in NED, which lets EKF2
/// take its heading from it (in LOCAL_FRD PX4 SITL without a compass never aligned its heading
/// and refused to arm); child BODY_FRD, velocity and rates
/// unknown, estimator_type VISION, quality 100); ArduPilot VISION_POSITION_ESTIMATE.
Payload vision_estimate(Autopilot a, const VisionSample& v);

/// MAV_CMD_DO_SET_MODE for a mode (kOther: precondition violated).
CommandLong set_mode(Autopilot a, FlightMode m, std::uint8_t target_system = 1,
                     std::uint8_t target_component = 1);
/// The mode a HEARTBEAT's custom_mode says the autopilot is in. PX4 packs it as
/// main_mode << 16 | sub_mode << 24; ArduPilot Copter sends its mode number.
FlightMode flight_mode(Autopilot a, const Heartbeat& hb);
/// The custom_mode a vehicle in mode m reports (the simulated autopilot's heartbeat).
std::uint32_t custom_mode(Autopilot a, FlightMode m);
/// The factor ArduPilot's angle boost multiplies the thrust by at a tilt whose cosine is
/// cos_tilt = cos(roll) cos(pitch): 1 / max(cos_tilt, 0.1), faded to 0 between 84 and 90 deg
/// (clamp(10 cos_tilt, 0, 1)); 1 for an autopilot without it.
double thrust_boost(Autopilot a, double cos_tilt);
inline bool is_armed(const Heartbeat& hb) { return (hb.base_mode & 0x80) != 0; }
/// MAV_MODE_FLAG_SAFETY_ARMED, MAV_MODE_FLAG_CUSTOM_MODE_ENABLED.
constexpr std::uint8_t kModeFlagArmed = 0x80;
constexpr std::uint8_t kModeFlagCustomModeEnabled = 0x01;
CommandLong arm_disarm(bool arm, std::uint8_t target_system = 1, std::uint8_t target_component = 1);
/// Asks for a message at rate_hz (MAV_CMD_SET_MESSAGE_INTERVAL, interval in microseconds).
CommandLong set_message_interval(std::uint32_t message_id, double rate_hz,
                                 std::uint8_t target_system = 1, std::uint8_t target_component = 1);

constexpr std::uint16_t kCmdDoSetMode = 176;
constexpr std::uint16_t kCmdComponentArmDisarm = 400;
constexpr std::uint16_t kCmdSetMessageInterval = 511;
constexpr std::uint16_t kCmdNavLand = 21;
constexpr std::uint32_t kPx4MainModeAuto = 4;
constexpr std::uint32_t kPx4MainModeOffboard = 6;
constexpr std::uint32_t kPx4AutoSubModeLoiter = 3;
constexpr std::uint32_t kPx4AutoSubModeLand = 6;
constexpr std::uint32_t kArduCopterModeStabilize = 0;  ///< its boot mode (INITIAL_MODE)
constexpr std::uint32_t kArduCopterModeGuided = 4;
constexpr std::uint32_t kArduCopterModeLoiter = 5;
constexpr std::uint32_t kArduCopterModeLand = 9;
/// MAV_RESULT
constexpr std::uint8_t kResultAccepted = 0;
constexpr std::uint8_t kResultTemporarilyRejected = 1;
constexpr std::uint8_t kResultDenied = 2;
constexpr std::uint8_t kResultUnsupported = 3;
constexpr std::uint8_t kResultFailed = 4;

}  // namespace flatflight::bridge
