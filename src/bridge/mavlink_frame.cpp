#include "flatflight/bridge/mavlink_frame.h"

#include <algorithm>

#include "flatflight/core/assert.h"

namespace flatflight::bridge {
namespace {

// From the MAVLink message definitions (common.xml and minimal.xml).
constexpr MessageSpec kSpecs[] = {
    {0, "HEARTBEAT", 50, 9, 9},
    {30, "ATTITUDE", 39, 28, 28},
    {31, "ATTITUDE_QUATERNION", 246, 32, 48},
    {32, "LOCAL_POSITION_NED", 185, 28, 28},
    {76, "COMMAND_LONG", 152, 33, 33},
    {77, "COMMAND_ACK", 143, 3, 10},
    {82, "SET_ATTITUDE_TARGET", 49, 39, 51},
    {83, "ATTITUDE_TARGET", 22, 37, 37},
    {102, "VISION_POSITION_ESTIMATE", 158, 32, 117},
    {111, "TIMESYNC", 34, 16, 18},
    {138, "ATT_POS_MOCAP", 109, 36, 120},
    {245, "EXTENDED_SYS_STATE", 130, 2, 2},
    {331, "ODOMETRY", 91, 230, 233},
};

constexpr std::uint8_t kMagicV2 = 0xFD;
constexpr std::uint8_t kMagicV1 = 0xFE;
constexpr std::uint8_t kIncompatSigned = 0x01;

}  // namespace

const MessageSpec* message_spec(std::uint32_t id) {
  for (const MessageSpec& s : kSpecs)
    if (s.id == id) return &s;
  return nullptr;
}

std::uint16_t crc16_mcrf4xx(const std::uint8_t* data, std::size_t n, std::uint16_t crc) {
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t tmp = static_cast<std::uint8_t>(data[i] ^ (crc & 0xFF));
    tmp = static_cast<std::uint8_t>(tmp ^ (tmp << 4));
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
  }
  return crc;
}

FrameWriter::FrameWriter(std::uint8_t system_id, std::uint8_t component_id,
                         std::uint8_t first_sequence)
    : system_id_(system_id), component_id_(component_id), sequence_(first_sequence) {}

std::size_t FrameWriter::write(std::uint32_t id, const std::uint8_t* payload, std::size_t length,
                               std::uint8_t* b) {
  const MessageSpec* spec = message_spec(id);
  FF_DEMAND(spec != nullptr && length <= spec->max_length);
  std::size_t len = length;
  while (len > 1 && payload[len - 1] == 0) --len;  // MAVLink 2 payload truncation
  b[0] = kMagicV2;
  b[1] = static_cast<std::uint8_t>(len);
  b[2] = 0;  // incompat flags: unsigned
  b[3] = 0;  // compat flags
  b[4] = sequence_++;
  b[5] = system_id_;
  b[6] = component_id_;
  b[7] = static_cast<std::uint8_t>(id & 0xFF);
  b[8] = static_cast<std::uint8_t>((id >> 8) & 0xFF);
  b[9] = static_cast<std::uint8_t>((id >> 16) & 0xFF);
  std::copy(payload, payload + len, b + 10);
  std::uint16_t crc = crc16_mcrf4xx(b + 1, 9 + len);
  crc = crc16_mcrf4xx(&spec->crc_extra, 1, crc);
  b[10 + len] = static_cast<std::uint8_t>(crc & 0xFF);
  b[11 + len] = static_cast<std::uint8_t>(crc >> 8);
  return 12 + len;
}

void MavlinkParser::push(const std::uint8_t* data, std::size_t n, std::vector<MavlinkFrame>& out) {
  buffer_.insert(buffer_.end(), data, data + n);
  std::size_t pos = 0;
  const auto drop = [&](std::size_t k) {
    stats_.skipped_bytes += k;
    pos += k;
  };
  // A candidate that is no valid frame: where the stream says a frame starts (expected_) it
  // counts as corrupted or unknown and the next frame is expected at next (kLost: nowhere
  // known); elsewhere (a start byte inside a frame being skipped) it is a false start.
  const auto miscount = [&](std::size_t& at_boundary, std::size_t next) {
    if (pos != expected_) {
      ++stats_.false_starts;
      return;
    }
    ++at_boundary;
    expected_ = next;
  };
  while (pos < buffer_.size()) {
    const std::uint8_t* b = buffer_.data() + pos;
    const std::size_t have = buffer_.size() - pos;
    if (b[0] != kMagicV2 && b[0] != kMagicV1) {
      if (pos == expected_) expected_ = kLost;  // garbage where a frame should start
      drop(1);
      continue;
    }
    const bool v2 = b[0] == kMagicV2;
    const std::size_t header = v2 ? 10 : 6;
    if (have < header) break;  // wait for the rest of the header
    const std::size_t len = b[1];
    if (v2 && (b[2] & ~kIncompatSigned) != 0) {  // a feature this parser does not know
      miscount(stats_.bad_checksum, kLost);
      drop(1);
      continue;
    }
    const bool is_signed = v2 && (b[2] & kIncompatSigned) != 0;
    const std::size_t total = header + len + 2 + (is_signed ? kSignatureBytes : 0);
    const std::uint32_t id =
        v2 ? (b[7] | (b[8] << 8) | (static_cast<std::uint32_t>(b[9]) << 16)) : b[5];
    const MessageSpec* spec = message_spec(id);
    if (spec == nullptr) {
      // Cannot be checked without its CRC_EXTRA. Skipping its claimed length would let one
      // random start byte swallow the valid frames after it, and waiting for that length
      // would hold them back: move on by one byte now (a false start inside its payload must
      // still pass the checksum of a known message), expecting the next frame at its end.
      miscount(stats_.unknown_message, pos + total);
      drop(1);
      continue;
    }
    if (len > spec->max_length || (!v2 && len != spec->min_length)) {
      miscount(stats_.bad_checksum, kLost);  // cannot be this message: no wait for its end
      drop(1);
      continue;
    }
    if (have < total) break;  // wait for the rest of the frame
    std::uint16_t crc = crc16_mcrf4xx(b + 1, header - 1 + len);
    crc = crc16_mcrf4xx(&spec->crc_extra, 1, crc);
    const bool crc_ok = b[header + len] == (crc & 0xFF) && b[header + len + 1] == (crc >> 8);
    if (!crc_ok) {
      // A corrupted frame at a boundary keeps its length: the next one follows it.
      miscount(stats_.bad_checksum, pos + total);
      drop(1);  // resynchronise on the next start byte
      continue;
    }
    MavlinkFrame f;
    f.version = v2 ? 2 : 1;
    f.length = static_cast<std::uint8_t>(len);
    f.sequence = b[v2 ? 4 : 2];
    f.system_id = b[v2 ? 5 : 3];
    f.component_id = b[v2 ? 6 : 4];
    f.message_id = id;
    f.is_signed = is_signed;
    std::copy(b + header, b + header + len, f.payload.begin());
    out.push_back(f);
    ++stats_.frames;
    pos += total;
    expected_ = pos;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(pos));
  expected_ = expected_ == kLost || expected_ < pos ? kLost : expected_ - pos;
}

}  // namespace flatflight::bridge
