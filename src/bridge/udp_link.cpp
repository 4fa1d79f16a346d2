#include "flatflight/bridge/udp_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "flatflight/core/errors.h"
#include "link_internal.h"

namespace flatflight::bridge {
namespace {

// Precondition: host is a dotted IPv4 address (UdpAddress::host is).
sockaddr_in to_sockaddr(const std::string& host, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  return a;
}

}  // namespace

std::optional<UdpAddress> parse_udp_address(const std::string& url) {
  UdpAddress a;
  std::string rest;
  int scheme = 0;  // 1 udpin, 2 udpout, 3 udp
  for (const auto& [prefix, kind] :
       {std::pair<const char*, int>{"udpin://", 1}, {"udpout://", 2}, {"udp://", 3}}) {
    const std::size_t n = std::strlen(prefix);
    if (url.compare(0, n, prefix) == 0) {
      rest = url.substr(n);
      scheme = kind;
      break;
    }
  }
  if (scheme == 0) return std::nullopt;
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos) return std::nullopt;
  const std::string host = rest.substr(0, colon);
  a.host = host.empty() ? "0.0.0.0" : host == "localhost" ? "127.0.0.1" : host;
  const std::string port = rest.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const long p = std::stol(port);
  if (p > 65535) return std::nullopt;
  a.port = static_cast<std::uint16_t>(p);
  in_addr probe{};
  if (inet_pton(AF_INET, a.host.c_str(), &probe) != 1) return std::nullopt;
  a.listen = scheme != 2;
  if (!a.listen && a.port == 0) return std::nullopt;  // nowhere to send to
  return a;
}

UdpLink::UdpLink(const std::string& url, const std::string& flag) {
  const auto a = parse_udp_address(url);
  if (!a)
    throw ConfigError(flag + " = '" + url.substr(0, 80) +
                      "' is not allowed: use udpin://HOST:PORT, udpout://HOST:PORT or "
                      "udp://HOST:PORT (IPv4, port 1-65535)");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw Error(std::string("UDP socket: ") + std::strerror(errno));
  listen_ = a->listen;
  sockaddr_in local = listen_ ? to_sockaddr(a->host, a->port) : to_sockaddr("0.0.0.0", 0);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
    const int code = errno;
    const std::string why = std::strerror(code);
    ::close(fd_);
    throw Error(
        "UDP " + url.substr(0, 80) + ": cannot bind: " + why +
        (code == EADDRINUSE ? " (another program, or another flatflight, has the port)" : ""));
  }
  socklen_t len = sizeof local;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len);
  local_port_ = ntohs(local.sin_port);
  if (!listen_) {
    const sockaddr_in peer = to_sockaddr(a->host, a->port);
    std::memcpy(peer_, &peer, sizeof peer);
    has_peer_ = true;
  }
  static_assert(sizeof(sockaddr_in) <= sizeof(peer_));
}

UdpLink::~UdpLink() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpLink::send(const std::uint8_t* data, std::size_t n) {
  if (!has_peer_) return false;
  const ssize_t sent =
      ::sendto(fd_, data, n, 0, reinterpret_cast<const sockaddr*>(peer_), sizeof(sockaddr_in));
  return sent == static_cast<ssize_t>(n);
}

std::size_t UdpLink::receive(std::uint8_t* buffer, std::size_t capacity) {
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t got =
      ::recvfrom(fd_, buffer, capacity, 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (got <= 0) return 0;
  if (listen_ && !peer_heard_) {  // the first sender is the peer from now on
    std::memcpy(peer_, &from, sizeof from);
    has_peer_ = peer_heard_ = true;
  }
  return static_cast<std::size_t>(got);
}

void UdpLink::set_default_peer(const std::string& host, std::uint16_t port) {
  if (!listen_ || peer_heard_) return;
  const sockaddr_in peer = to_sockaddr(host, port);
  std::memcpy(peer_, &peer, sizeof peer);
  has_peer_ = true;
}

bool UdpLink::wait(double timeout_s) const { return wait_readable(fd_, timeout_s); }

}  // namespace flatflight::bridge
