#pragma once
// Link to a real autopilot: the controller's (T, phi, theta, r) command as a MAVLink 2
// SET_ATTITUDE_TARGET message (id 82), which PX4 accepts in offboard mode and ArduPilot in
// guided mode. Pure encoding into a caller-owned buffer: no sockets; send the bytes over the
// serial or UDP link of your choice. Framing in mavlink_frame.h, the message in
// mavlink_messages.h.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/core/flatness_map.h"

namespace flatflight::bridge {

/// type_mask bits of SET_ATTITUDE_TARGET: ignore body roll rate, pitch rate (attitude given).
constexpr std::uint8_t kIgnoreRollPitchRates = 0x01 | 0x02;
constexpr std::size_t kMaxFrame = kMaxFrameBytes;

/// The command as SET_ATTITUDE_TARGET (mavlink_messages.h).
using AttitudeTarget = SetAttitudeTarget;

/// From the controller's command: attitude (roll, pitch and the heading psi_rad, which the
/// command itself does not carry: pass the current or the reference heading), the yaw-rate
/// feed-forward as body yaw rate, thrust normalised by max_thrust_N (a linear thrust map; a
/// vehicle whose autopilot maps throttle non-linearly needs its own calibration), type_mask
/// kIgnoreRollPitchRates.
AttitudeTarget attitude_target(const Command& command, double psi_rad, double max_thrust_N,
                               std::uint32_t time_boot_ms);

struct Frame {
  std::array<std::uint8_t, kMaxFrame> bytes{};
  std::size_t size = 0;  ///< bytes in use
};

/// Encodes a MAVLink 2 frame with the given sequence number and sender ids.
Frame encode(const AttitudeTarget& target, std::uint8_t sequence, std::uint8_t system_id,
             std::uint8_t component_id);

/// The first SET_ATTITUDE_TARGET in the bytes (any valid MAVLink 1 or 2 frame: extensions,
/// signed, other frames or garbage around it), or nullopt when there is none.
std::optional<AttitudeTarget> decode(const std::uint8_t* data, std::size_t n);

}  // namespace flatflight::bridge
