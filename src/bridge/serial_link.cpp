#include "flatflight/bridge/serial_link.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "flatflight/core/errors.h"
#include "link_internal.h"

namespace flatflight::bridge {
namespace {

constexpr std::pair<unsigned, speed_t> kBauds[] = {
    {9600, B9600},      {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},  {230400, B230400},   {460800, B460800},   {500000, B500000},
    {921600, B921600},  {1000000, B1000000}, {1500000, B1500000}, {2000000, B2000000},
    {3000000, B3000000}};

std::optional<speed_t> speed_of(unsigned baud) {
  for (const auto& [b, s] : kBauds)
    if (b == baud) return s;
  return std::nullopt;
}

}  // namespace

std::optional<SerialAddress> parse_serial_address(const std::string& url) {
  const std::string prefix = "serial://";
  if (url.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  SerialAddress a;
  std::string rest = url.substr(prefix.size());
  const std::size_t colon = rest.rfind(':');
  if (colon != std::string::npos) {
    const std::string baud = rest.substr(colon + 1);
    if (baud.empty() || baud.size() > 7 ||
        baud.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    a.baud = static_cast<unsigned>(std::stoul(baud));
    if (!speed_of(a.baud)) return std::nullopt;
    rest = rest.substr(0, colon);
  }
  if (rest.empty() || rest[0] != '/') return std::nullopt;
  a.path = rest;
  return a;
}

SerialLink::SerialLink(const std::string& url, const std::string& flag) {
  const auto a = parse_serial_address(url);
  if (!a)
    throw ConfigError(flag + " = '" + url.substr(0, 80) +
                      "' is not allowed: use serial:///PATH[:BAUD] with BAUD one of 9600 ... "
                      "3000000 (serial_link.h)");
  fd_ = ::open(a->path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw Error("serial " + a->path + ": cannot open: " + std::strerror(errno));
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw Error("serial " + a->path + ": not a terminal device: " + why);
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t s = *speed_of(a->baud);
  ::cfsetispeed(&t, s);
  ::cfsetospeed(&t, s);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw Error("serial " + a->path + ": cannot configure: " + why);
  }
}

SerialLink::~SerialLink() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialLink::send(const std::uint8_t* data, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    done += static_cast<std::size_t>(w);
  }
  return true;
}

std::size_t SerialLink::receive(std::uint8_t* buffer, std::size_t capacity) {
  const ssize_t got = ::read(fd_, buffer, capacity);
  return got > 0 ? static_cast<std::size_t>(got) : 0;
}

bool SerialLink::wait(double timeout_s) const { return wait_readable(fd_, timeout_s); }
}  // namespace flatflight::bridge
