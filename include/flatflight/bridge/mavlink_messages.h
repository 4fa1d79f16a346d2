#pragma once
// The MAVLink messages flatflight speaks, as structs with pack (to a payload for FrameWriter)
// and unpack (from a parsed MavlinkFrame). Field offsets follow the wire order of the
// definitions (common.xml: fields sorted by size, extension fields last); units as MAVLink
// defines them and as the field names say. unpack returns nullopt for a frame of another
// message.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>

#include "flatflight/bridge/mavlink_frame.h"

namespace flatflight::bridge {

struct Payload {
  std::uint32_t message_id = 0;
  std::array<std::uint8_t, kMaxPayload> bytes{};
  std::size_t length = 0;  ///< the message's full length (max_length)
};

struct Heartbeat {  // id 0
  static constexpr std::uint32_t kId = 0;
  std::uint32_t custom_mode = 0;
  std::uint8_t type = 0;       ///< MAV_TYPE (2 quadrotor, 13 hexarotor, 6 GCS)
  std::uint8_t autopilot = 0;  ///< MAV_AUTOPILOT (12 PX4, 3 ArduPilot, 8 invalid)
  std::uint8_t base_mode = 0;  ///< MAV_MODE_FLAG bits (128 armed, 1 custom mode enabled)
  std::uint8_t system_status = 0;
  std::uint8_t mavlink_version = 3;
};

struct Attitude {  // id 30: Euler angles (PX4 streams it at 100 Hz unasked)
  static constexpr std::uint32_t kId = 30;
  std::uint32_t time_boot_ms = 0;
  float roll_rad = 0.0f, pitch_rad = 0.0f, yaw_rad = 0.0f;
  float rollspeed_radps = 0.0f, pitchspeed_radps = 0.0f, yawspeed_radps = 0.0f;
};

struct AttitudeQuaternion {  // id 31
  static constexpr std::uint32_t kId = 31;
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q = {1.0f, 0.0f, 0.0f, 0.0f};  ///< (w, x, y, z), body FRD -> NED
  float rollspeed_radps = 0.0f, pitchspeed_radps = 0.0f, yawspeed_radps = 0.0f;
};

struct LocalPositionNed {  // id 32
  static constexpr std::uint32_t kId = 32;
  std::uint32_t time_boot_ms = 0;
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;
  float vx_mps = 0.0f, vy_mps = 0.0f, vz_mps = 0.0f;
};

struct CommandLong {  // id 76
  static constexpr std::uint32_t kId = 76;
  std::array<float, 7> param{};  ///< param1..param7
  std::uint16_t command = 0;     ///< MAV_CMD
  std::uint8_t target_system = 1, target_component = 1, confirmation = 0;
};

struct CommandAck {  // id 77
  static constexpr std::uint32_t kId = 77;
  std::uint16_t command = 0;
  std::uint8_t result = 0;  ///< MAV_RESULT (0 accepted)
  std::uint8_t progress = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0, target_component = 0;
};

struct SetAttitudeTarget {  // id 82
  static constexpr std::uint32_t kId = 82;
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q = {1.0f, 0.0f, 0.0f, 0.0f};  ///< (w, x, y, z), body FRD -> NED
  float body_roll_rate_radps = 0.0f, body_pitch_rate_radps = 0.0f, body_yaw_rate_radps = 0.0f;
  float thrust = 0.0f;  ///< normalised collective thrust, 0..1
  std::uint8_t target_system = 1, target_component = 1;
  std::uint8_t type_mask = 0;  ///< bits: 1 ignore roll rate, 2 pitch rate, 4 yaw rate, 128 attitude
  std::array<float, 3> thrust_body = {0.0f, 0.0f, 0.0f};  ///< extension, normalised, FRD
};

struct AttitudeTargetReport {  // id 83, ATTITUDE_TARGET: what the autopilot is tracking
  static constexpr std::uint32_t kId = 83;
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q = {1.0f, 0.0f, 0.0f, 0.0f};
  float body_roll_rate_radps = 0.0f, body_pitch_rate_radps = 0.0f, body_yaw_rate_radps = 0.0f;
  float thrust = 0.0f;
  std::uint8_t type_mask = 0;
};

struct VisionPositionEstimate {  // id 102: ArduPilot's external-vision input
  static constexpr std::uint32_t kId = 102;
  std::uint64_t usec = 0;  ///< the sample's time (the sender's clock, mapped by TIMESYNC)
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;                 ///< NED
  float roll_rad = 0.0f, pitch_rad = 0.0f, yaw_rad = 0.0f;  ///< ZYX Euler angles
  /// Extension: the diagonal of the 6x6 pose covariance (x, y, z, roll, pitch, yaw); NaN in the
  /// first element is "unknown" (MAVLink).
  float position_variance_m2 = std::numeric_limits<float>::quiet_NaN();
  float attitude_variance_rad2 = std::numeric_limits<float>::quiet_NaN();
  std::uint8_t reset_counter = 0;
};

struct Timesync {  // id 111
  static constexpr std::uint32_t kId = 111;
  std::int64_t tc1_ns = 0;  ///< 0 in a request; the responder's time in a reply
  std::int64_t ts1_ns = 0;  ///< the requester's time
  std::uint8_t target_system = 0, target_component = 0;  ///< extensions
};

struct AttPosMocap {  // id 138: motion capture forwarded to the autopilot's estimator
  static constexpr std::uint32_t kId = 138;
  std::uint64_t time_usec = 0;
  std::array<float, 4> q = {1.0f, 0.0f, 0.0f, 0.0f};  ///< (w, x, y, z), body FRD -> NED
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;           ///< NED
};

/// MAV_LANDED_STATE: what the autopilot's land detector says.
enum class LandedState : std::uint8_t {
  kUndefined = 0,
  kOnGround = 1,
  kInAir = 2,
  kTakeoff = 3,
  kLanding = 4
};

struct ExtendedSysState {  // id 245
  static constexpr std::uint32_t kId = 245;
  std::uint8_t vtol_state = 0;  ///< MAV_VTOL_STATE (0 undefined: not a VTOL)
  LandedState landed_state = LandedState::kUndefined;
};

struct Odometry {  // id 331
  static constexpr std::uint32_t kId = 331;
  std::uint64_t time_usec = 0;
  float x_m = 0.0f, y_m = 0.0f, z_m = 0.0f;
  std::array<float, 4> q = {1.0f, 0.0f, 0.0f, 0.0f};
  float vx_mps = 0.0f, vy_mps = 0.0f, vz_mps = 0.0f;
  float rollspeed_radps = 0.0f, pitchspeed_radps = 0.0f, yawspeed_radps = 0.0f;
  std::uint8_t frame_id = 1;                           ///< MAV_FRAME (1 LOCAL_NED, 20 LOCAL_FRD)
  std::uint8_t child_frame_id = 12;                    ///< MAV_FRAME (12 BODY_FRD)
  std::uint8_t reset_counter = 0, estimator_type = 0;  ///< extensions
  std::int8_t quality = 0;                             ///< extension, -1 failed .. 100 best
  /// The diagonals of the pose covariance (x, y, z; roll, pitch, yaw), the rest 0; NaN sends
  /// the pose covariance as unknown (NaN in its first element, as MAVLink defines). The
  /// velocity covariance is sent as unknown.
  float position_variance_m2 = std::numeric_limits<float>::quiet_NaN();
  float attitude_variance_rad2 = std::numeric_limits<float>::quiet_NaN();
};

Payload pack(const Heartbeat& m);
Payload pack(const Attitude& m);
Payload pack(const AttitudeQuaternion& m);
Payload pack(const LocalPositionNed& m);
Payload pack(const CommandLong& m);
Payload pack(const CommandAck& m);
Payload pack(const SetAttitudeTarget& m);
Payload pack(const AttitudeTargetReport& m);
Payload pack(const VisionPositionEstimate& m);
Payload pack(const Timesync& m);
Payload pack(const AttPosMocap& m);
Payload pack(const ExtendedSysState& m);
Payload pack(const Odometry& m);

/// unpack<M>(frame): the message, or nullopt when the frame holds another message.
template <class M>
std::optional<M> unpack(const MavlinkFrame& frame);
// The messages unpack is defined for (mavlink_messages.cpp), declared before any use: a use
// of an explicit specialization not yet declared would instantiate the undefined primary.
template <>
std::optional<Heartbeat> unpack<Heartbeat>(const MavlinkFrame& frame);
template <>
std::optional<Attitude> unpack<Attitude>(const MavlinkFrame& frame);
template <>
std::optional<ExtendedSysState> unpack<ExtendedSysState>(const MavlinkFrame& frame);
template <>
std::optional<AttitudeQuaternion> unpack<AttitudeQuaternion>(const MavlinkFrame& frame);
template <>
std::optional<LocalPositionNed> unpack<LocalPositionNed>(const MavlinkFrame& frame);
template <>
std::optional<CommandLong> unpack<CommandLong>(const MavlinkFrame& frame);
template <>
std::optional<CommandAck> unpack<CommandAck>(const MavlinkFrame& frame);
template <>
std::optional<SetAttitudeTarget> unpack<SetAttitudeTarget>(const MavlinkFrame& frame);
template <>
std::optional<AttitudeTargetReport> unpack<AttitudeTargetReport>(const MavlinkFrame& frame);
template <>
std::optional<VisionPositionEstimate> unpack<VisionPositionEstimate>(const MavlinkFrame& frame);
template <>
std::optional<Timesync> unpack<Timesync>(const MavlinkFrame& frame);
template <>
std::optional<AttPosMocap> unpack<AttPosMocap>(const MavlinkFrame& frame);
template <>
std::optional<Odometry> unpack<Odometry>(const MavlinkFrame& frame);

/// Frames a packed message with the writer (into out, at least kMaxFrameBytes).
std::size_t write(FrameWriter& writer, const Payload& p, std::uint8_t* out);

}  // namespace flatflight::bridge
