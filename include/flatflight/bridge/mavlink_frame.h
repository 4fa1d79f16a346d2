#pragma once
// MAVLink framing: a writer that numbers its frames per link, and a stream parser that takes
// any bytes (several frames per datagram, garbage between frames, a frame split over reads)
// and returns every valid frame of the messages flatflight speaks.
//
// MAVLink 2 frame: 0xFD, len, incompat flags, compat flags, seq, sysid, compid, msgid (3 bytes
// LE), payload (len bytes; trailing zeros truncated by the sender, at least one byte kept
// here), CRC-16/MCRF4XX over the bytes after 0xFD then the message's CRC_EXTRA, and, when
// incompat flag 0x01 is set, a 13-byte signature (link id, 6-byte timestamp, 6-byte hash).
// MAVLink 1 frame: 0xFE, len, seq, sysid, compid, msgid (1 byte), payload, CRC the same way.
// CRC_EXTRA and the lengths come from the message definitions (common.xml); a frame of a
// message not in message_spec() cannot be checked and is skipped (byte by byte: its start may
// be a random byte, and skipping its claimed length would swallow the valid frames after it).
//
// The parser checks the checksum, not the signature (no key is configured: a signed frame is
// accepted as an unsigned one would be, and is_signed says it was signed).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace flatflight::bridge {

struct MessageSpec {
  std::uint32_t id;
  const char* name;
  std::uint8_t crc_extra;
  std::uint8_t min_length;  ///< the payload without extension fields [bytes]
  std::uint8_t max_length;  ///< with every extension field [bytes]
};

/// The spec of a message flatflight speaks, or nullptr.
const MessageSpec* message_spec(std::uint32_t message_id);

constexpr std::size_t kMaxPayload = 255;
constexpr std::size_t kSignatureBytes = 13;
constexpr std::size_t kMaxFrameBytes = 10 + kMaxPayload + 2 + kSignatureBytes;

struct MavlinkFrame {
  int version = 2;  ///< 1 or 2
  std::uint8_t sequence = 0;
  std::uint8_t system_id = 0;
  std::uint8_t component_id = 0;
  std::uint32_t message_id = 0;
  std::uint8_t length = 0;  ///< payload bytes on the wire
  bool is_signed = false;
  /// The payload, zero beyond `length` up to the message's max_length (MAVLink 2 truncation
  /// and missing extension fields read as zero, as the protocol defines).
  std::array<std::uint8_t, kMaxPayload> payload{};
};

/// CRC-16/MCRF4XX (the MAVLink checksum), continuing from `crc` (start with 0xFFFF).
std::uint16_t crc16_mcrf4xx(const std::uint8_t* data, std::size_t n, std::uint16_t crc = 0xFFFF);

/// Writes MAVLink 2 frames from one sender (system, component) with its own sequence counter.
class FrameWriter {
 public:
  FrameWriter(std::uint8_t system_id, std::uint8_t component_id, std::uint8_t first_sequence = 0);
  /// Frames `length` payload bytes (trailing zeros truncated) of a message in message_spec()
  /// into out (at least kMaxFrameBytes); returns the frame's size. Precondition: known id,
  /// length <= its max_length.
  std::size_t write(std::uint32_t message_id, const std::uint8_t* payload, std::size_t length,
                    std::uint8_t* out);
  std::uint8_t next_sequence() const { return sequence_; }

 private:
  std::uint8_t system_id_, component_id_, sequence_ = 0;
};

class MavlinkParser {
 public:
  struct Stats {
    std::size_t frames = 0;  ///< valid frames returned
    /// Where the stream says a frame starts (after the last frame, or at the start): frames of
    /// a known message with a wrong CRC or length (corruption), frames of messages not in
    /// message_spec() (skipped byte by byte, the next frame expected at their end).
    std::size_t bad_checksum = 0;
    std::size_t unknown_message = 0;
    /// Start bytes elsewhere (inside a frame being skipped) that began no valid frame.
    std::size_t false_starts = 0;
    std::size_t skipped_bytes = 0;  ///< bytes outside any valid frame
  };
  /// Appends the bytes and moves every complete valid frame into `out` (appended, in order).
  /// Memory is bounded: at most one frame's worth of bytes waits for its end.
  void push(const std::uint8_t* data, std::size_t n, std::vector<MavlinkFrame>& out);
  const Stats& stats() const { return stats_; }

 private:
  static constexpr std::size_t kLost = static_cast<std::size_t>(-1);
  std::vector<std::uint8_t> buffer_;
  std::size_t expected_ = 0;  // offset in buffer_ where the next frame starts, or kLost
  Stats stats_;
};

}  // namespace flatflight::bridge
