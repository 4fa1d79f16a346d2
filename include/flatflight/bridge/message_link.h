#pragma once
// MAVLink messages over a link (link.h): the sending side frames each message of an outbox as
// its own datagram, as PX4 and MAVSDK do; the receiving side reads every datagram waiting and
// hands each valid frame on. Both may drop datagrams on purpose (a lossy radio in tests).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "flatflight/bridge/link.h"
#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"

namespace flatflight::bridge {

class MessageSender {
 public:
  /// `sys`, `comp`: the system and component ids this side writes its frames with.
  MessageSender(Link& link, std::uint8_t sys, std::uint8_t comp);
  /// Sends every payload of `out`, then empties it; `drop`, when given, may lose any of them.
  void send(std::vector<Payload>& out, const std::function<bool()>& drop = {});

 private:
  Link& link_;
  FrameWriter writer_;
};

class MessageReceiver {
 public:
  explicit MessageReceiver(Link& link);
  /// Reads every waiting datagram and hands each valid frame to on_frame; `drop`, when given,
  /// may lose whole datagrams (counted in dropped()).
  void receive(const std::function<void(const MavlinkFrame&)>& on_frame,
               const std::function<bool()>& drop = {});
  std::size_t dropped() const { return dropped_; }
  const MavlinkParser::Stats& stats() const { return parser_.stats(); }

 private:
  Link& link_;
  MavlinkParser parser_;
  std::vector<MavlinkFrame> frames_;
  std::uint8_t rx_[4096];
  std::size_t dropped_ = 0;
};

}  // namespace flatflight::bridge
