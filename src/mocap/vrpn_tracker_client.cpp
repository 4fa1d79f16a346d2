#include "flatflight/mocap/vrpn_tracker_client.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "flatflight/core/errors.h"

namespace flatflight::mocap {

std::optional<VrpnAddress> parse_vrpn_address(const std::string& url) {
  const std::string prefix = "vrpn://";
  if (url.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  const std::string rest = url.substr(prefix.size());
  const std::size_t at = rest.find('@');
  if (at == std::string::npos) return std::nullopt;
  VrpnAddress a;
  a.tracker = rest.substr(0, at);
  if (!vrpn_name_allowed(a.tracker)) return std::nullopt;
  std::string host = rest.substr(at + 1);
  const std::size_t colon = host.rfind(':');
  if (colon != std::string::npos) {
    const std::string port = host.substr(colon + 1);
    host = host.substr(0, colon);
    if (port.empty() || port.size() > 5 ||
        port.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    const long p = std::stol(port);
    if (p < 1 || p > 65535) return std::nullopt;
    a.port = static_cast<std::uint16_t>(p);
  }
  a.host = host == "localhost" ? "127.0.0.1" : host;
  in_addr probe{};
  if (inet_pton(AF_INET, a.host.c_str(), &probe) != 1) return std::nullopt;
  return a;
}

VrpnTrackerClient::VrpnTrackerClient(const std::string& url, std::int32_t sensor,
                                     const std::string& key, double retry_s)
    : sensor_(sensor), retry_s_(retry_s), reader_("", sensor) {
  auto a = parse_vrpn_address(url);
  if (!a)
    throw ConfigError(key + " = '" + url.substr(0, 80) +
                      "' is not allowed: use vrpn://TRACKER@HOST[:PORT] (VRPN's Tracker0@host, "
                      "HOST an IPv4 address, port 3883 by default)");
  address_ = *a;
  reader_ = VrpnTrackerReader(address_.tracker, sensor_);
}

VrpnTrackerClient::~VrpnTrackerClient() {
  if (fd_ >= 0) ::close(fd_);
}

void VrpnTrackerClient::close_with(const std::string& why) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  connecting_ = false;
  last_error_ = why;
  reader_ = VrpnTrackerReader(address_.tracker, sensor_);
}

void VrpnTrackerClient::poll(double now_s, std::vector<StampedPose>& out) {
  const std::string where = address_.host + ":" + std::to_string(address_.port);
  if (fd_ < 0) {
    if (now_s < next_try_s_) return;
    next_try_s_ = now_s + retry_s_;
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) {
      last_error_ = std::string("socket: ") + std::strerror(errno);
      return;
    }
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(address_.port);
    inet_pton(AF_INET, address_.host.c_str(), &a.sin_addr);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno != EINPROGRESS) {
      close_with("VRPN server " + where + ": " + std::strerror(errno));
      return;
    }
    connecting_ = true;
  }
  if (connecting_) {
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, 0) <= 0) return;
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
    if (err != 0) {
      close_with("VRPN server " + where + ": " + std::strerror(err));
      return;
    }
    connecting_ = false;
    const auto cookie = vrpn_cookie();
    if (::send(fd_, cookie.data(), cookie.size(), MSG_NOSIGNAL) !=
        static_cast<ssize_t>(cookie.size())) {
      close_with("VRPN server " + where + ": cannot send the cookie");
      return;
    }
    ++connections_;
  }
  std::uint8_t buffer[8192];
  for (int reads = 0; reads < 64; ++reads) {  // bounded: the caller's loop runs on
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n == 0) {
      close_with("VRPN server " + where + " closed the connection");
      return;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
      close_with("VRPN server " + where + ": " + std::strerror(errno));
      return;
    }
    const std::size_t before = out.size();
    if (!reader_.push(buffer, static_cast<std::size_t>(n), out)) {
      close_with("VRPN server " + where + ": " + reader_.error());
      return;
    }
    poses_ += out.size() - before;
  }
}

}  // namespace flatflight::mocap
