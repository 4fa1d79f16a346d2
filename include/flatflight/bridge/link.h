#pragma once
// A byte link to an autopilot: UDP (udp_link.h) or a serial port (serial_link.h), chosen by
// the address's scheme as MAVSDK spells it:
//   udpin://HOST:PORT, udpout://HOST:PORT, udp://HOST:PORT   (udp_link.h)
//   serial:///dev/ttyACM0:921600                             (serial_link.h; baud optional)
// Non-blocking: send and receive never wait; wait() is the one call that sleeps.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>

namespace flatflight::bridge {

class Link {
 public:
  virtual ~Link() = default;
  /// Sends the bytes (one datagram on UDP); false when they could not all go (no peer yet, a
  /// full socket or port buffer).
  virtual bool send(const std::uint8_t* data, std::size_t n) = 0;
  /// Reads what is waiting (one datagram on UDP) into buffer; 0 when nothing is.
  virtual std::size_t receive(std::uint8_t* buffer, std::size_t capacity) = 0;
  /// Waits up to timeout_s for bytes; true when some are waiting.
  virtual bool wait(double timeout_s) const = 0;
  /// The descriptor to wait on beside others (wait_any).
  virtual int native_handle() const = 0;
};

/// Waits up to timeout_s until one of the descriptors (negative ones skipped) has bytes to read
/// (a link and a motion-capture stream); true when one has.
bool wait_any(std::initializer_list<int> fds, double timeout_s);

/// Opens the link an address names. Throws ConfigError naming the address and the forms
/// allowed for a malformed one, flatflight::Error when it cannot be opened (and why).
/// `flag` names the URL's option in the messages (--connect, --listen).
std::unique_ptr<Link> open_link(const std::string& url, const std::string& flag = "--connect");

}  // namespace flatflight::bridge
