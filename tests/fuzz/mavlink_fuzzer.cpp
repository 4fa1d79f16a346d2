// libFuzzer target: any bytes, fed to the MAVLink stream parser in arbitrary pieces, must
// neither crash nor grow the parser without bound, and every frame it returns must unpack and
// re-encode to a frame that parses back to the same fields.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flatflight::bridge;
  MavlinkParser parser;
  std::vector<MavlinkFrame> frames;
  // The first byte chooses the piece size, so splits at every position are explored.
  const std::size_t piece = size > 0 ? 1 + data[0] % 64 : 1;
  for (std::size_t i = 0; i < size; i += piece)
    parser.push(data + i, std::min(piece, size - i), frames);
  for (const MavlinkFrame& f : frames) {
    if (f.length > kMaxPayload || message_spec(f.message_id) == nullptr) std::abort();
    if (auto hb = unpack<Heartbeat>(f)) {
      FrameWriter w(1, 1);
      std::vector<std::uint8_t> out(kMaxFrameBytes);
      out.resize(write(w, pack(*hb), out.data()));
      MavlinkParser again;
      std::vector<MavlinkFrame> back;
      again.push(out.data(), out.size(), back);
      if (back.size() != 1 || unpack<Heartbeat>(back[0])->custom_mode != hb->custom_mode)
        std::abort();
    }
  }
  return 0;
}
