#pragma once
// A non-blocking UDP link (POSIX sockets) for MAVLink datagrams.
//
// Addresses, as MAVSDK spells them:
//   udpin://HOST:PORT    bind to HOST:PORT and answer the first peer that sends a datagram
//                        (PX4 SITL sends from 14580 to 14540: udpin://0.0.0.0:14540 hears it);
//   udpout://HOST:PORT   send to HOST:PORT from an ephemeral port;
//   udp://HOST:PORT      MAVSDK's older spelling of udpin (bind), whatever HOST is.
// HOST is a dotted IPv4 address ("localhost" is taken as 127.0.0.1); PORT 0 on udpin picks a
// free port (local_port() says which). A listening link keeps its first peer, as PX4's mavlink
// module does: datagrams from elsewhere are still read, but answers never go there (one
// program sending from another port cannot divert the link). Ports are bound exclusively (no
// SO_REUSEADDR): a second program on the same port is refused.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "flatflight/bridge/link.h"

namespace flatflight::bridge {

struct UdpAddress {
  bool listen = false;
  std::string host;  ///< dotted IPv4 ("" and "localhost" already made 0.0.0.0 and 127.0.0.1)
  std::uint16_t port = 0;
};
/// Parses an address as above; nullopt when it is not one.
std::optional<UdpAddress> parse_udp_address(const std::string& url);

class UdpLink final : public Link {
 public:
  /// Throws ConfigError naming the address for a malformed one, flatflight::Error when the
  /// socket cannot be opened or bound (the message says why).
  /// `flag` names the URL's option in a refusal (--connect, --listen).
  explicit UdpLink(const std::string& url, const std::string& flag = "--connect");
  ~UdpLink() override;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  /// Sends one datagram; false when there is no peer yet (udpin before the first datagram) or
  /// the socket would block.
  bool send(const std::uint8_t* data, std::size_t n) override;
  /// Receives one datagram into buffer (at most capacity bytes); 0 when none is waiting.
  std::size_t receive(std::uint8_t* buffer, std::size_t capacity) override;
  /// Waits up to timeout_s for a datagram; true when one is waiting.
  bool wait(double timeout_s) const override;
  int native_handle() const override { return fd_; }
  std::uint16_t local_port() const { return local_port_; }
  /// A listening link's peer until a datagram arrives (PX4 SITL streams to 127.0.0.1:14540
  /// from boot, before anyone has spoken). Precondition: host is a dotted IPv4 address.
  void set_default_peer(const std::string& host, std::uint16_t port);
  bool has_peer() const { return has_peer_; }

 private:
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  bool listen_ = false;
  bool has_peer_ = false;
  bool peer_heard_ = false;      // the peer is the first sender (fixed from then on)
  unsigned char peer_[16] = {};  // a sockaddr_in, opaque here
};

}  // namespace flatflight::bridge
