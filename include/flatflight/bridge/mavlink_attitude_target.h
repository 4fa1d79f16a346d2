#pragma once
// Link to a real autopilot: the controller's (T, phi, theta, r) command as a MAVLink 2
// SET_ATTITUDE_TARGET message (id 82), which PX4 accepts in offboard mode and ArduPilot in
// guided mode. Pure encoding into a caller-owned buffer: no sockets, no allocation; send the
// bytes over the serial or UDP link of your choice.
//
// Frame (MAVLink 2): 0xFD, payload length, incompat flags, compat flags, sequence, system id,
// component id, message id (3 bytes, little endian), payload (trailing zero bytes dropped, at
// least one kept), CRC-16/MCRF4XX over everything after 0xFD plus the message's CRC_EXTRA (49).
// Payload, little endian: time_boot_ms u32, q[4] f32 (w, x, y, z; body FRD to NED), body roll,
// pitch, yaw rate f32 [rad/s], thrust f32 (normalised 0..1), target system u8, target
// component u8, type_mask u8.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "flatflight/core/flatness_map.h"

namespace flatflight::bridge {

constexpr std::uint32_t kSetAttitudeTargetId = 82;
constexpr std::uint8_t kSetAttitudeTargetCrcExtra = 49;
constexpr std::size_t kSetAttitudeTargetPayload = 39;
constexpr std::size_t kMaxFrame = 10 + kSetAttitudeTargetPayload + 2;
/// type_mask bits of SET_ATTITUDE_TARGET: ignore body roll rate, pitch rate (attitude given).
constexpr std::uint8_t kIgnoreRollPitchRates = 0x01 | 0x02;

/// The fields of SET_ATTITUDE_TARGET.
struct AttitudeTarget {
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q = {1.0f, 0.0f, 0.0f, 0.0f};  ///< (w, x, y, z), body FRD -> NED
  float body_roll_rate_radps = 0.0f;
  float body_pitch_rate_radps = 0.0f;
  float body_yaw_rate_radps = 0.0f;
  float thrust = 0.0f;  ///< normalised collective thrust, 0..1
  std::uint8_t target_system = 1;
  std::uint8_t target_component = 1;
  std::uint8_t type_mask = kIgnoreRollPitchRates;
};

/// From the controller's command: attitude (roll, pitch and the heading psi_rad, which the
/// command itself does not carry: pass the current or the reference heading), the yaw-rate
/// feed-forward as body yaw rate, thrust normalised by max_thrust_N (a linear thrust map; a
/// vehicle whose autopilot maps throttle non-linearly needs its own calibration).
AttitudeTarget attitude_target(const Command& command, double psi_rad, double max_thrust_N,
                               std::uint32_t time_boot_ms);

/// CRC-16/MCRF4XX (the MAVLink checksum), continuing from `crc` (start with 0xFFFF).
std::uint16_t crc16_mcrf4xx(const std::uint8_t* data, std::size_t n, std::uint16_t crc = 0xFFFF);

struct Frame {
  std::array<std::uint8_t, kMaxFrame> bytes{};
  std::size_t size = 0;  ///< bytes in use
};

/// Encodes a MAVLink 2 frame with the given sequence number and sender ids.
Frame encode(const AttitudeTarget& target, std::uint8_t sequence, std::uint8_t system_id,
             std::uint8_t component_id);

/// Decodes a frame made by encode (or by any MAVLink 2 sender); nullopt when it is not a
/// well-formed SET_ATTITUDE_TARGET frame with a correct checksum.
std::optional<AttitudeTarget> decode(const std::uint8_t* data, std::size_t n);

}  // namespace flatflight::bridge
