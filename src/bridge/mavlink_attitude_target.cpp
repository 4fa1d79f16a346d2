#include "flatflight/bridge/mavlink_attitude_target.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>

#include "flatflight/core/rotation.h"

namespace flatflight::bridge {
namespace {

void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
void put_f32(std::uint8_t* p, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put_u32(p, v);
}
float get_f32(const std::uint8_t* p) {
  const std::uint32_t v = get_u32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

}  // namespace

AttitudeTarget attitude_target(const Command& c, double psi, double max_thrust_N,
                               std::uint32_t time_boot_ms) {
  AttitudeTarget t;
  t.time_boot_ms = time_boot_ms;
  const Eigen::Quaterniond q(rotation_ib({c.roll_rad, c.pitch_rad, psi}));
  t.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  t.body_yaw_rate_radps = static_cast<float>(c.yaw_rate_radps);
  t.thrust = static_cast<float>(std::clamp(c.thrust_N / max_thrust_N, 0.0, 1.0));
  return t;
}

std::uint16_t crc16_mcrf4xx(const std::uint8_t* data, std::size_t n, std::uint16_t crc) {
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t tmp = static_cast<std::uint8_t>(data[i] ^ (crc & 0xFF));
    tmp = static_cast<std::uint8_t>(tmp ^ (tmp << 4));
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
  }
  return crc;
}

Frame encode(const AttitudeTarget& t, std::uint8_t seq, std::uint8_t sysid, std::uint8_t compid) {
  std::array<std::uint8_t, kSetAttitudeTargetPayload> p{};
  put_u32(&p[0], t.time_boot_ms);
  for (int i = 0; i < 4; ++i) put_f32(&p[4 + 4 * i], t.q[static_cast<std::size_t>(i)]);
  put_f32(&p[20], t.body_roll_rate_radps);
  put_f32(&p[24], t.body_pitch_rate_radps);
  put_f32(&p[28], t.body_yaw_rate_radps);
  put_f32(&p[32], t.thrust);
  p[36] = t.target_system;
  p[37] = t.target_component;
  p[38] = t.type_mask;
  std::size_t len = p.size();
  while (len > 1 && p[len - 1] == 0) --len;  // MAVLink 2 payload truncation

  Frame f;
  auto& b = f.bytes;
  b[0] = 0xFD;
  b[1] = static_cast<std::uint8_t>(len);
  b[2] = 0;  // incompat flags: unsigned
  b[3] = 0;  // compat flags
  b[4] = seq;
  b[5] = sysid;
  b[6] = compid;
  b[7] = static_cast<std::uint8_t>(kSetAttitudeTargetId & 0xFF);
  b[8] = static_cast<std::uint8_t>((kSetAttitudeTargetId >> 8) & 0xFF);
  b[9] = static_cast<std::uint8_t>((kSetAttitudeTargetId >> 16) & 0xFF);
  std::copy(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(len), b.begin() + 10);
  std::uint16_t crc = crc16_mcrf4xx(&b[1], 9 + len);
  crc = crc16_mcrf4xx(&kSetAttitudeTargetCrcExtra, 1, crc);
  b[10 + len] = static_cast<std::uint8_t>(crc & 0xFF);
  b[11 + len] = static_cast<std::uint8_t>(crc >> 8);
  f.size = 12 + len;
  return f;
}

std::optional<AttitudeTarget> decode(const std::uint8_t* d, std::size_t n) {
  if (n < 12 || d[0] != 0xFD || d[2] != 0) return std::nullopt;
  const std::size_t len = d[1];
  if (len == 0 || len > kSetAttitudeTargetPayload || n != 12 + len) return std::nullopt;
  const std::uint32_t id = d[7] | (d[8] << 8) | (static_cast<std::uint32_t>(d[9]) << 16);
  if (id != kSetAttitudeTargetId) return std::nullopt;
  std::uint16_t crc = crc16_mcrf4xx(&d[1], 9 + len);
  crc = crc16_mcrf4xx(&kSetAttitudeTargetCrcExtra, 1, crc);
  if (d[10 + len] != (crc & 0xFF) || d[11 + len] != (crc >> 8)) return std::nullopt;
  std::array<std::uint8_t, kSetAttitudeTargetPayload> p{};  // truncated bytes are zero
  std::copy(d + 10, d + 10 + len, p.begin());
  AttitudeTarget t;
  t.time_boot_ms = get_u32(&p[0]);
  for (int i = 0; i < 4; ++i) t.q[static_cast<std::size_t>(i)] = get_f32(&p[4 + 4 * i]);
  t.body_roll_rate_radps = get_f32(&p[20]);
  t.body_pitch_rate_radps = get_f32(&p[24]);
  t.body_yaw_rate_radps = get_f32(&p[28]);
  t.thrust = get_f32(&p[32]);
  t.target_system = p[36];
  t.target_component = p[37];
  t.type_mask = p[38];
  return t;
}

}  // namespace flatflight::bridge
