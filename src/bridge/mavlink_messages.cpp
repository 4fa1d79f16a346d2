#include "flatflight/bridge/mavlink_messages.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace flatflight::bridge {
namespace {

// Little-endian field access at a byte offset of the payload.
template <class T>
void put(Payload& p, std::size_t offset, T v) {
  std::memcpy(p.bytes.data() + offset, &v, sizeof(T));  // the wire and this machine: LE
}
template <class T>
T get(const MavlinkFrame& f, std::size_t offset) {
  T v;
  std::memcpy(&v, f.payload.data() + offset, sizeof(T));
  return v;
}
template <std::size_t N>
void put_floats(Payload& p, std::size_t offset, const std::array<float, N>& v) {
  for (std::size_t i = 0; i < N; ++i) put(p, offset + 4 * i, v[i]);
}
template <std::size_t N>
std::array<float, N> get_floats(const MavlinkFrame& f, std::size_t offset) {
  std::array<float, N> v{};
  for (std::size_t i = 0; i < N; ++i) v[i] = get<float>(f, offset + 4 * i);
  return v;
}
// time_boot_ms, q, body rates and thrust at offsets 0-35: the same in SET_ATTITUDE_TARGET and
// ATTITUDE_TARGET, whose structs name them alike.
template <class M>
void put_attitude_block(Payload& p, const M& m) {
  put(p, 0, m.time_boot_ms);
  put_floats(p, 4, m.q);
  put(p, 20, m.body_roll_rate_radps);
  put(p, 24, m.body_pitch_rate_radps);
  put(p, 28, m.body_yaw_rate_radps);
  put(p, 32, m.thrust);
}
template <class M>
void get_attitude_block(const MavlinkFrame& f, M& m) {
  m.time_boot_ms = get<std::uint32_t>(f, 0);
  m.q = get_floats<4>(f, 4);
  m.body_roll_rate_radps = get<float>(f, 20);
  m.body_pitch_rate_radps = get<float>(f, 24);
  m.body_yaw_rate_radps = get<float>(f, 28);
  m.thrust = get<float>(f, 32);
}
// A 6x6 pose covariance (x, y, z, roll, pitch, yaw) as MAVLink sends it, its upper triangle row by
// row: the diagonal at 0, 6, 11, 15, 18, 20, the rest 0; a NaN position variance is "unknown", NaN
// in the first element.
void put_pose_covariance(Payload& p, std::size_t offset, float position_variance,
                         float attitude_variance) {
  if (std::isnan(position_variance)) {
    put(p, offset, std::numeric_limits<float>::quiet_NaN());
    return;
  }
  for (int i : {0, 6, 11}) put(p, offset + 4 * i, position_variance);
  for (int i : {15, 18, 20}) put(p, offset + 4 * i, attitude_variance);
}

Payload start(std::uint32_t id) {
  Payload p;
  p.message_id = id;
  p.length = message_spec(id)->max_length;
  return p;
}
static_assert(std::numeric_limits<float>::is_iec559, "MAVLink floats are IEEE 754");
static_assert(std::endian::native == std::endian::little, "put/get copy little-endian bytes");

}  // namespace

std::size_t write(FrameWriter& writer, const Payload& p, std::uint8_t* out) {
  return writer.write(p.message_id, p.bytes.data(), p.length, out);
}

Payload pack(const Heartbeat& m) {
  Payload p = start(m.kId);
  put(p, 0, m.custom_mode);
  put(p, 4, m.type);
  put(p, 5, m.autopilot);
  put(p, 6, m.base_mode);
  put(p, 7, m.system_status);
  put(p, 8, m.mavlink_version);
  return p;
}
template <>
std::optional<Heartbeat> unpack(const MavlinkFrame& f) {
  if (f.message_id != Heartbeat::kId) return std::nullopt;
  Heartbeat m;
  m.custom_mode = get<std::uint32_t>(f, 0);
  m.type = get<std::uint8_t>(f, 4);
  m.autopilot = get<std::uint8_t>(f, 5);
  m.base_mode = get<std::uint8_t>(f, 6);
  m.system_status = get<std::uint8_t>(f, 7);
  m.mavlink_version = get<std::uint8_t>(f, 8);
  return m;
}

Payload pack(const Attitude& m) {
  Payload p = start(m.kId);
  put(p, 0, m.time_boot_ms);
  put(p, 4, m.roll_rad);
  put(p, 8, m.pitch_rad);
  put(p, 12, m.yaw_rad);
  put(p, 16, m.rollspeed_radps);
  put(p, 20, m.pitchspeed_radps);
  put(p, 24, m.yawspeed_radps);
  return p;
}
template <>
std::optional<Attitude> unpack(const MavlinkFrame& f) {
  if (f.message_id != Attitude::kId) return std::nullopt;
  Attitude m;
  m.time_boot_ms = get<std::uint32_t>(f, 0);
  m.roll_rad = get<float>(f, 4);
  m.pitch_rad = get<float>(f, 8);
  m.yaw_rad = get<float>(f, 12);
  m.rollspeed_radps = get<float>(f, 16);
  m.pitchspeed_radps = get<float>(f, 20);
  m.yawspeed_radps = get<float>(f, 24);
  return m;
}

Payload pack(const ExtendedSysState& m) {
  Payload p = start(m.kId);
  put(p, 0, m.vtol_state);
  put(p, 1, static_cast<std::uint8_t>(m.landed_state));
  return p;
}
template <>
std::optional<ExtendedSysState> unpack(const MavlinkFrame& f) {
  if (f.message_id != ExtendedSysState::kId) return std::nullopt;
  ExtendedSysState m;
  m.vtol_state = get<std::uint8_t>(f, 0);
  const auto landed = get<std::uint8_t>(f, 1);
  m.landed_state = landed <= 4 ? static_cast<LandedState>(landed) : LandedState::kUndefined;
  return m;
}

Payload pack(const AttitudeQuaternion& m) {
  Payload p = start(m.kId);
  put(p, 0, m.time_boot_ms);
  put_floats(p, 4, m.q);
  put(p, 20, m.rollspeed_radps);
  put(p, 24, m.pitchspeed_radps);
  put(p, 28, m.yawspeed_radps);
  return p;  // repr_offset_q (extension) zero: no offset
}
template <>
std::optional<AttitudeQuaternion> unpack(const MavlinkFrame& f) {
  if (f.message_id != AttitudeQuaternion::kId) return std::nullopt;
  AttitudeQuaternion m;
  m.time_boot_ms = get<std::uint32_t>(f, 0);
  m.q = get_floats<4>(f, 4);
  m.rollspeed_radps = get<float>(f, 20);
  m.pitchspeed_radps = get<float>(f, 24);
  m.yawspeed_radps = get<float>(f, 28);
  return m;
}

Payload pack(const LocalPositionNed& m) {
  Payload p = start(m.kId);
  put(p, 0, m.time_boot_ms);
  put(p, 4, m.x_m);
  put(p, 8, m.y_m);
  put(p, 12, m.z_m);
  put(p, 16, m.vx_mps);
  put(p, 20, m.vy_mps);
  put(p, 24, m.vz_mps);
  return p;
}
template <>
std::optional<LocalPositionNed> unpack(const MavlinkFrame& f) {
  if (f.message_id != LocalPositionNed::kId) return std::nullopt;
  LocalPositionNed m;
  m.time_boot_ms = get<std::uint32_t>(f, 0);
  m.x_m = get<float>(f, 4);
  m.y_m = get<float>(f, 8);
  m.z_m = get<float>(f, 12);
  m.vx_mps = get<float>(f, 16);
  m.vy_mps = get<float>(f, 20);
  m.vz_mps = get<float>(f, 24);
  return m;
}

Payload pack(const CommandLong& m) {
  Payload p = start(m.kId);
  put_floats(p, 0, m.param);
  put(p, 28, m.command);
  put(p, 30, m.target_system);
  put(p, 31, m.target_component);
  put(p, 32, m.confirmation);
  return p;
}
template <>
std::optional<CommandLong> unpack(const MavlinkFrame& f) {
  if (f.message_id != CommandLong::kId) return std::nullopt;
  CommandLong m;
  m.param = get_floats<7>(f, 0);
  m.command = get<std::uint16_t>(f, 28);
  m.target_system = get<std::uint8_t>(f, 30);
  m.target_component = get<std::uint8_t>(f, 31);
  m.confirmation = get<std::uint8_t>(f, 32);
  return m;
}

Payload pack(const CommandAck& m) {
  Payload p = start(m.kId);
  put(p, 0, m.command);
  put(p, 2, m.result);
  put(p, 3, m.progress);
  put(p, 4, m.result_param2);
  put(p, 8, m.target_system);
  put(p, 9, m.target_component);
  return p;
}
template <>
std::optional<CommandAck> unpack(const MavlinkFrame& f) {
  if (f.message_id != CommandAck::kId) return std::nullopt;
  CommandAck m;
  m.command = get<std::uint16_t>(f, 0);
  m.result = get<std::uint8_t>(f, 2);
  m.progress = get<std::uint8_t>(f, 3);
  m.result_param2 = get<std::int32_t>(f, 4);
  m.target_system = get<std::uint8_t>(f, 8);
  m.target_component = get<std::uint8_t>(f, 9);
  return m;
}

Payload pack(const SetAttitudeTarget& m) {
  Payload p = start(m.kId);
  put_attitude_block(p, m);
  put(p, 36, m.target_system);
  put(p, 37, m.target_component);
  put(p, 38, m.type_mask);
  put_floats(p, 39, m.thrust_body);
  return p;
}
template <>
std::optional<SetAttitudeTarget> unpack(const MavlinkFrame& f) {
  if (f.message_id != SetAttitudeTarget::kId) return std::nullopt;
  SetAttitudeTarget m;
  get_attitude_block(f, m);
  m.target_system = get<std::uint8_t>(f, 36);
  m.target_component = get<std::uint8_t>(f, 37);
  m.type_mask = get<std::uint8_t>(f, 38);
  m.thrust_body = get_floats<3>(f, 39);
  return m;
}

Payload pack(const AttitudeTargetReport& m) {
  Payload p = start(m.kId);
  put_attitude_block(p, m);
  put(p, 36, m.type_mask);
  return p;
}
template <>
std::optional<AttitudeTargetReport> unpack(const MavlinkFrame& f) {
  if (f.message_id != AttitudeTargetReport::kId) return std::nullopt;
  AttitudeTargetReport m;
  get_attitude_block(f, m);
  m.type_mask = get<std::uint8_t>(f, 36);
  return m;
}

Payload pack(const Timesync& m) {
  Payload p = start(m.kId);
  put(p, 0, m.tc1_ns);
  put(p, 8, m.ts1_ns);
  put(p, 16, m.target_system);
  put(p, 17, m.target_component);
  return p;
}
template <>
std::optional<Timesync> unpack(const MavlinkFrame& f) {
  if (f.message_id != Timesync::kId) return std::nullopt;
  Timesync m;
  m.tc1_ns = get<std::int64_t>(f, 0);
  m.ts1_ns = get<std::int64_t>(f, 8);
  m.target_system = get<std::uint8_t>(f, 16);
  m.target_component = get<std::uint8_t>(f, 17);
  return m;
}

Payload pack(const AttPosMocap& m) {
  Payload p = start(m.kId);
  put(p, 0, m.time_usec);
  put_floats(p, 8, m.q);
  put(p, 24, m.x_m);
  put(p, 28, m.y_m);
  put(p, 32, m.z_m);
  put(p, 36, std::numeric_limits<float>::quiet_NaN());  // covariance unknown
  return p;
}
template <>
std::optional<AttPosMocap> unpack(const MavlinkFrame& f) {
  if (f.message_id != AttPosMocap::kId) return std::nullopt;
  AttPosMocap m;
  m.time_usec = get<std::uint64_t>(f, 0);
  m.q = get_floats<4>(f, 8);
  m.x_m = get<float>(f, 24);
  m.y_m = get<float>(f, 28);
  m.z_m = get<float>(f, 32);
  return m;
}

Payload pack(const Odometry& m) {
  Payload p = start(m.kId);
  put(p, 0, m.time_usec);
  put(p, 8, m.x_m);
  put(p, 12, m.y_m);
  put(p, 16, m.z_m);
  put_floats(p, 20, m.q);
  put(p, 36, m.vx_mps);
  put(p, 40, m.vy_mps);
  put(p, 44, m.vz_mps);
  put(p, 48, m.rollspeed_radps);
  put(p, 52, m.pitchspeed_radps);
  put(p, 56, m.yawspeed_radps);
  put_pose_covariance(p, 60, m.position_variance_m2, m.attitude_variance_rad2);
  put(p, 144, std::numeric_limits<float>::quiet_NaN());  // velocity covariance unknown
  put(p, 228, m.frame_id);
  put(p, 229, m.child_frame_id);
  put(p, 230, m.reset_counter);
  put(p, 231, m.estimator_type);
  put(p, 232, m.quality);
  return p;
}
template <>
std::optional<Odometry> unpack(const MavlinkFrame& f) {
  if (f.message_id != Odometry::kId) return std::nullopt;
  Odometry m;
  m.time_usec = get<std::uint64_t>(f, 0);
  m.x_m = get<float>(f, 8);
  m.y_m = get<float>(f, 12);
  m.z_m = get<float>(f, 16);
  m.q = get_floats<4>(f, 20);
  m.vx_mps = get<float>(f, 36);
  m.vy_mps = get<float>(f, 40);
  m.vz_mps = get<float>(f, 44);
  m.rollspeed_radps = get<float>(f, 48);
  m.pitchspeed_radps = get<float>(f, 52);
  m.yawspeed_radps = get<float>(f, 56);
  m.frame_id = get<std::uint8_t>(f, 228);
  m.child_frame_id = get<std::uint8_t>(f, 229);
  m.reset_counter = get<std::uint8_t>(f, 230);
  m.estimator_type = get<std::uint8_t>(f, 231);
  m.quality = get<std::int8_t>(f, 232);
  m.position_variance_m2 = get<float>(f, 60);
  m.attitude_variance_rad2 = get<float>(f, 60 + 4 * 15);
  return m;
}

Payload pack(const VisionPositionEstimate& m) {
  Payload p = start(m.kId);
  put(p, 0, m.usec);
  put(p, 8, m.x_m);
  put(p, 12, m.y_m);
  put(p, 16, m.z_m);
  put(p, 20, m.roll_rad);
  put(p, 24, m.pitch_rad);
  put(p, 28, m.yaw_rad);
  put_pose_covariance(p, 32, m.position_variance_m2, m.attitude_variance_rad2);
  put(p, 116, m.reset_counter);
  return p;
}
template <>
std::optional<VisionPositionEstimate> unpack(const MavlinkFrame& f) {
  if (f.message_id != VisionPositionEstimate::kId) return std::nullopt;
  VisionPositionEstimate m;
  m.usec = get<std::uint64_t>(f, 0);
  m.x_m = get<float>(f, 8);
  m.y_m = get<float>(f, 12);
  m.z_m = get<float>(f, 16);
  m.roll_rad = get<float>(f, 20);
  m.pitch_rad = get<float>(f, 24);
  m.yaw_rad = get<float>(f, 28);
  m.position_variance_m2 = get<float>(f, 32);
  m.attitude_variance_rad2 = get<float>(f, 32 + 4 * 15);
  m.reset_counter = get<std::uint8_t>(f, 116);
  return m;
}

}  // namespace flatflight::bridge
