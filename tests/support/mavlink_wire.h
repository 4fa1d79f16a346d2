#pragma once
// Messages carried as on the wire, without a socket: framed by one sender's FrameWriter (its
// sequence numbers) and parsed by the receiver's stream parser, for tests that drive the
// offboard client and the simulated autopilot directly.

#include <vector>

#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"

namespace flatflight::testing {

class MavlinkWire {
 public:
  MavlinkWire(std::uint8_t system_id, std::uint8_t component_id)
      : writer_(system_id, component_id) {}
  /// The frames of the payloads, in order; the payloads are consumed (cleared).
  std::vector<bridge::MavlinkFrame> carry(std::vector<bridge::Payload>& payloads) {
    std::vector<bridge::MavlinkFrame> frames;
    std::uint8_t buf[bridge::kMaxFrameBytes];
    for (const auto& p : payloads) parser_.push(buf, bridge::write(writer_, p, buf), frames);
    payloads.clear();
    return frames;
  }
  /// The frame of one payload.
  bridge::MavlinkFrame frame(const bridge::Payload& p) {
    std::vector<bridge::Payload> one = {p};
    return carry(one).at(0);
  }

 private:
  bridge::FrameWriter writer_;
  bridge::MavlinkParser parser_;
};

}  // namespace flatflight::testing
