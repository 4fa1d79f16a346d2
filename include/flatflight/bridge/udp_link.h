#pragma once
// A non-blocking UDP link (POSIX sockets) for MAVLink datagrams.
//
// Addresses, as MAVSDK spells them:
//   udpin://HOST:PORT    bind to HOST:PORT and answer whoever sent the last datagram (the
//                        autopilot's side of PX4 SITL's 14540 offboard port);
//   udpout://HOST:PORT   send to HOST:PORT from an ephemeral port;
//   udp://HOST:PORT      udpin when HOST is empty or 0.0.0.0, else udpout.
// HOST is a dotted IPv4 address ("localhost" is taken as 127.0.0.1); PORT 0 on udpin picks a
// free port (local_port() says which).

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
  explicit UdpLink(const std::string& url);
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
  std::uint16_t local_port() const { return local_port_; }
  bool has_peer() const { return has_peer_; }

 private:
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  bool listen_ = false;
  bool has_peer_ = false;
  unsigned char peer_[16] = {};  // a sockaddr_in, opaque here
};

}  // namespace flatflight::bridge
