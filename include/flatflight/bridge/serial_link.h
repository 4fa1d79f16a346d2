#pragma once
// A serial port (a USB CDC autopilot, a telemetry radio, a pseudo-terminal) as a MAVLink link:
// raw 8N1, no flow control, non-blocking (POSIX termios).
//   serial://PATH[:BAUD]   e.g. serial:///dev/ttyACM0:921600; BAUD one of 9600, 19200, 38400,
//                          57600, 115200, 230400, 460800, 500000, 921600, 1000000, 1500000,
//                          2000000, 3000000 (default 57600); ignored by a pseudo-terminal.

#include <optional>
#include <string>

#include "flatflight/bridge/link.h"

namespace flatflight::bridge {

struct SerialAddress {
  std::string path;
  unsigned baud = 57600;
};
/// nullopt when url is not a serial address with an allowed baud rate.
std::optional<SerialAddress> parse_serial_address(const std::string& url);

class SerialLink final : public Link {
 public:
  /// Throws ConfigError for a malformed address, flatflight::Error when the port cannot be
  /// opened or configured (the message says why).
  /// `flag` names the URL's option in a refusal (--connect, --listen).
  explicit SerialLink(const std::string& url, const std::string& flag = "--connect");
  ~SerialLink() override;
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;
  bool send(const std::uint8_t* data, std::size_t n) override;
  std::size_t receive(std::uint8_t* buffer, std::size_t capacity) override;
  bool wait(double timeout_s) const override;
  int native_handle() const override { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace flatflight::bridge
