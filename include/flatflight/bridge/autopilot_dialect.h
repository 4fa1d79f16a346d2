#pragma once
// What PX4 and ArduPilot each expect of an offboard / guided attitude setpoint, and the
// commands that switch their modes (link.autopilot: px4 | ardupilot).
//
// SET_ATTITUDE_TARGET per command mode (type_mask bits: 0x01 / 0x02 / 0x04 ignore the body
// roll / pitch / yaw rate, 0x80 ignore the attitude):
//   mode               PX4 (offboard)                         ArduPilot Copter (guided)
//   attitude_yaw_rate  0x03: attitude + yaw rate, the rate    0x07: attitude only (a partial
//                      given as psi' (PX4 applies it about    rate mask makes it fall back);
//                      the world z axis, yaw_sp_move_rate)    the heading is in the quaternion
//   attitude_rates     0x00: attitude + body rates p, q, r    0x00: attitude + all three rates
//   rates              0x80: body rates only (CTBR)           0x80: body rates only
// Thrust: the newtons of the command through the vehicle's thrust curve (thrust_model.h) to
// the normalised thrust both take. On ArduPilot `thrust` is a throttle only with GUID_OPTIONS
// bit 3 set (otherwise it is read as a climb rate): the user must set it (README).
// Modes: MAV_CMD_DO_SET_MODE (176) with base mode MAV_MODE_FLAG_CUSTOM_MODE_ENABLED (1) and
// custom mode PX4 main mode 6 (OFFBOARD) or ArduPilot Copter mode 4 (GUIDED); arming:
// MAV_CMD_COMPONENT_ARM_DISARM (400); telemetry rates: MAV_CMD_SET_MESSAGE_INTERVAL (511).

#include <cstdint>
#include <optional>
#include <string>

#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/bridge/thrust_model.h"
#include "flatflight/core/command.h"

namespace flatflight::bridge {

enum class Autopilot { kPx4, kArduPilot };
/// "px4", "ardupilot".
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

/// The setpoint for a command. psi_rad: the heading of the attitude in attitude_yaw_rate mode
/// (the command carries roll and pitch only); psi_rate_radps: the heading rate psi' PX4 wants
/// for its yaw feed-forward in that mode. A non-finite thrust sends the hover throttle and
/// says so in thrust_flags; non-finite angles or rates are sent as a level hover.
Setpoint attitude_setpoint(Autopilot a, const Command& c, double psi_rad, double psi_rate_radps,
                           const ThrustCurve& thrust, std::uint32_t time_boot_ms,
                           std::uint8_t target_system = 1, std::uint8_t target_component = 1);

/// The mode the offboard program flies in: PX4 OFFBOARD, ArduPilot GUIDED.
CommandLong set_offboard_mode(Autopilot a, std::uint8_t target_system = 1,
                              std::uint8_t target_component = 1);
CommandLong arm_disarm(bool arm, std::uint8_t target_system = 1, std::uint8_t target_component = 1);
/// Asks for a message at rate_hz (MAV_CMD_SET_MESSAGE_INTERVAL, interval in microseconds).
CommandLong set_message_interval(std::uint32_t message_id, double rate_hz,
                                 std::uint8_t target_system = 1, std::uint8_t target_component = 1);

constexpr std::uint16_t kCmdDoSetMode = 176;
constexpr std::uint16_t kCmdComponentArmDisarm = 400;
constexpr std::uint16_t kCmdSetMessageInterval = 511;
constexpr std::uint32_t kPx4MainModeOffboard = 6;
constexpr std::uint32_t kArduCopterModeGuided = 4;

}  // namespace flatflight::bridge
