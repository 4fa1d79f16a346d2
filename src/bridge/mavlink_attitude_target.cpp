#include "flatflight/bridge/mavlink_attitude_target.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "flatflight/core/rotation.h"

namespace flatflight::bridge {
AttitudeTarget attitude_target(const Command& c, double psi, double max_thrust_N,
                               std::uint32_t time_boot_ms) {
  AttitudeTarget t;
  t.time_boot_ms = time_boot_ms;
  const Eigen::Quaterniond q(rotation_ib({c.roll_rad, c.pitch_rad, psi}));
  t.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  t.body_yaw_rate_radps = static_cast<float>(c.yaw_rate_radps);
  t.thrust = static_cast<float>(std::clamp(c.thrust_N / max_thrust_N, 0.0, 1.0));
  t.type_mask = kIgnoreRollPitchRates;
  return t;
}

Frame encode(const AttitudeTarget& t, std::uint8_t seq, std::uint8_t sysid, std::uint8_t compid) {
  FrameWriter writer(sysid, compid, seq);
  Frame f;
  f.size = write(writer, pack(t), f.bytes.data());
  return f;
}

std::optional<AttitudeTarget> decode(const std::uint8_t* d, std::size_t n) {
  MavlinkParser parser;
  std::vector<MavlinkFrame> frames;
  parser.push(d, n, frames);
  for (const MavlinkFrame& f : frames)
    if (auto t = unpack<SetAttitudeTarget>(f)) return t;
  return std::nullopt;
}

}  // namespace flatflight::bridge
