#pragma once
// The VRPN wire protocol, as far as a tracker needs it (VRPN 07.x, vrpn_Connection.C and
// vrpn_Tracker.C; Vicon Tracker, OptiTrack Motive and Qualisys serve it), without sockets:
// bytes in, messages out, and the other way.
//
// A connection is one TCP stream. Each side first sends a 24-byte cookie, "vrpn: ver. 07.35"
// (16 characters), two spaces, the log mode as a digit ('0': none), zero-padded; a peer of
// another major version ("vrpn: ver. 07." differs) is refused. Then messages, each
//   header  5 big-endian 32-bit words: length (header 24 + payload, without padding),
//           time seconds, time microseconds, sender id, type id; a sixth word (a sequence
//           number) and the header padded to 24 bytes;
//   payload padded with zeros to a multiple of 8 bytes.
// Ids are the sender's own: before use, a system message names each (type -1 names a sender,
// -2 a message type; its sender field is the id named, its payload a big-endian 32-bit length
// counting the terminating zero, then the name and the zero). A tracker's pose is a message of
// type "vrpn_Tracker Pos_Quat" from the tracker's sender (its name, "Tracker0" or the rigid
// body's): int32 sensor, int32 padding, position x, y, z, quaternion x, y, z, w, each a
// big-endian IEEE double; time: when the frame was captured, on the server's clock.
//
// Bounds: a message is at most kMaxMessageBytes (VRPN's TCP buffer); a name at most
// kMaxNameBytes (vrpn_CNAME); a connection at most kMaxIds senders and types (VRPN's limit).
// Anything else is a protocol error: the decoder stops and says why.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "flatflight/core/types.h"

namespace flatflight::mocap {

constexpr std::uint16_t kVrpnDefaultPort = 3883;
constexpr std::size_t kCookieBytes = 24;
constexpr std::size_t kHeaderBytes = 24;
constexpr std::size_t kMaxMessageBytes = 64000;
constexpr std::size_t kMaxNameBytes = 100;
constexpr std::size_t kMaxIds = 2000;
constexpr std::int32_t kSenderDescription = -1;
constexpr std::int32_t kTypeDescription = -2;
inline constexpr const char* kPosQuatType = "vrpn_Tracker Pos_Quat";

/// A tracker's name as a VRPN address can carry it: 1 to kMaxNameBytes - 1 printable ASCII
/// characters, no space and no '@'.
bool vrpn_name_allowed(const std::string& name);

/// The cookie this side sends (log mode none).
std::array<std::uint8_t, kCookieBytes> vrpn_cookie();
/// True when a peer's cookie is of VRPN's major version 07 (minor versions interoperate).
bool vrpn_cookie_compatible(const std::uint8_t* cookie);

struct VrpnMessage {
  std::int32_t sender = 0, type = 0;
  double time_s = 0.0;  ///< seconds and microseconds of the sender's clock
  std::vector<std::uint8_t> payload;
};

/// Appends the message, framed and padded, to out. Precondition: payload within the bound.
void append_vrpn_message(std::vector<std::uint8_t>& out, const VrpnMessage& m,
                         std::uint32_t sequence = 0);
/// A description's payload: the name's length (with its zero), the name, the zero.
std::vector<std::uint8_t> vrpn_name_payload(const std::string& name);

struct TrackerPose {
  std::int32_t sensor = 0;
  Vec3 position = Vec3::Zero();  ///< in the tracker's world frame [m]
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
};
std::vector<std::uint8_t> pack_pos_quat(const TrackerPose& pose);
/// The pose; nullopt when the payload is not 64 bytes or holds a non-finite number.
std::optional<TrackerPose> unpack_pos_quat(const std::vector<std::uint8_t>& payload);

/// One side's view of a connection's incoming bytes: the cookie, then messages; system
/// messages fill the maps of the peer's ids to names.
class VrpnStreamDecoder {
 public:
  /// Takes bytes as they came (any split). False once the stream broke a rule (error() says
  /// which); nothing more is decoded then.
  bool push(const std::uint8_t* data, std::size_t n);
  /// The next complete message (system messages included, after they were applied).
  std::optional<VrpnMessage> next();
  bool cookie_received() const { return cookie_done_; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  /// The peer's name of a sender or type id ("" when not described).
  std::string sender_name(std::int32_t id) const;
  std::string type_name(std::int32_t id) const;

 private:
  void fail(std::string why);
  std::vector<std::uint8_t> buffer_;
  std::size_t read_ = 0;
  bool cookie_done_ = false;
  std::string error_;
  std::unordered_map<std::int32_t, std::string> senders_, types_;
};

/// A tracker's poses out of a connection's stream: those of one sender (the tracker's name)
/// and sensor, their capture time on the server's clock.
struct StampedPose {
  double time_s = 0.0;
  TrackerPose pose;
};
class VrpnTrackerReader {
 public:
  VrpnTrackerReader(std::string tracker, std::int32_t sensor)
      : tracker_(std::move(tracker)), sensor_(sensor) {}
  /// Bytes from the connection; the poses they completed are appended to out. False once the
  /// stream broke a rule (error()).
  bool push(const std::uint8_t* data, std::size_t n, std::vector<StampedPose>& out);
  const std::string& error() const { return decoder_.error(); }
  bool connected() const { return decoder_.cookie_received(); }
  std::size_t poses() const { return poses_; }
  /// Pos_Quat messages of other trackers or sensors, and poses not finite.
  std::size_t ignored() const { return ignored_; }

 private:
  VrpnStreamDecoder decoder_;
  std::string tracker_;
  std::int32_t sensor_;
  std::size_t poses_ = 0, ignored_ = 0;
};

}  // namespace flatflight::mocap
