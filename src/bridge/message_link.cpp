#include "flatflight/bridge/message_link.h"

namespace flatflight::bridge {

MessageSender::MessageSender(Link& link, std::uint8_t sys, std::uint8_t comp)
    : link_(link), writer_(sys, comp) {}

void MessageSender::send(std::vector<Payload>& out, const std::function<bool()>& drop) {
  std::uint8_t frame[kMaxFrameBytes];
  for (const Payload& p : out) {
    const std::size_t n = write(writer_, p, frame);
    if (drop && drop()) continue;
    link_.send(frame, n);
  }
  out.clear();
}

MessageReceiver::MessageReceiver(Link& link) : link_(link) {}

void MessageReceiver::receive(const std::function<void(const MavlinkFrame&)>& on_frame,
                              const std::function<bool()>& drop) {
  for (std::size_t n; (n = link_.receive(rx_, sizeof rx_)) > 0;) {
    if (drop && drop()) {
      ++dropped_;
      continue;
    }
    frames_.clear();
    parser_.push(rx_, n, frames_);
    for (const auto& f : frames_) on_frame(f);
  }
}

}  // namespace flatflight::bridge
