#pragma once
// A VRPN tracker's poses over TCP (POSIX sockets), non-blocking: the client side of
// vrpn_protocol.h. It connects straight to the server's TCP port, as VRPN's own clients do with
// a "tcp://" address (every VRPN server of version 07.x accepts it; the UDP connect-back that
// VRPN tries first is not needed), sends its cookie, and reads poses. A refused or dropped
// connection is tried again every retry_s (a motion-capture PC booted after the vehicle); a
// stream breaking the protocol is closed and tried again, with the reason kept.
//
// Address: vrpn://TRACKER@HOST[:PORT] (VRPN's own "Tracker0@host:3883"; HOST a dotted IPv4
// address or localhost, PORT 3883 by default).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/mocap/vrpn_protocol.h"

namespace flatflight::mocap {

struct VrpnAddress {
  std::string tracker;
  std::string host;  ///< dotted IPv4
  std::uint16_t port = kVrpnDefaultPort;
};
/// The address, or nullopt when url is not vrpn://TRACKER@HOST[:PORT].
std::optional<VrpnAddress> parse_vrpn_address(const std::string& url);

class VrpnTrackerClient {
 public:
  /// Throws ConfigError naming `key` for a malformed address.
  VrpnTrackerClient(const std::string& url, std::int32_t sensor, const std::string& key,
                    double retry_s = 1.0);
  ~VrpnTrackerClient();
  VrpnTrackerClient(const VrpnTrackerClient&) = delete;
  VrpnTrackerClient& operator=(const VrpnTrackerClient&) = delete;

  /// Connects when due, reads what waits; the poses completed are appended to out.
  /// now_s: a monotonic clock [s] (for the retries).
  void poll(double now_s, std::vector<StampedPose>& out);
  /// The socket to wait on (-1 while not connected).
  int fd() const { return fd_; }
  bool connected() const { return fd_ >= 0 && reader_.connected(); }
  std::size_t poses() const { return poses_; }
  std::size_t connections() const { return connections_; }
  /// Why the last connection ended or failed ("" none).
  const std::string& last_error() const { return last_error_; }
  const VrpnAddress& address() const { return address_; }

 private:
  void close_with(const std::string& why);
  VrpnAddress address_;
  std::int32_t sensor_;
  double retry_s_;
  int fd_ = -1;
  bool connecting_ = false;
  double next_try_s_ = -1e300;
  VrpnTrackerReader reader_;
  std::size_t poses_ = 0, connections_ = 0;
  std::string last_error_;
};

}  // namespace flatflight::mocap
