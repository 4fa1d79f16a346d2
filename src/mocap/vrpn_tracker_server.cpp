#include "flatflight/mocap/vrpn_tracker_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>

#include "flatflight/core/errors.h"

namespace flatflight::mocap {
namespace {

constexpr std::int32_t kTrackerSender = 0;
constexpr std::int32_t kPosQuatTypeId = 0;

sockaddr_in ipv4(const std::string& host, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  return a;
}

[[noreturn]] void socket_error(const std::string& what, std::uint16_t port) {
  throw Error("VRPN server on port " + std::to_string(port) + ": " + what + ": " +
              std::strerror(errno));
}

}  // namespace

VrpnTrackerServer::VrpnTrackerServer(std::string tracker, const std::string& host,
                                     std::uint16_t port)
    : tracker_(std::move(tracker)) {
  in_addr probe{};
  if (inet_pton(AF_INET, host.c_str(), &probe) != 1)
    throw ConfigError("VRPN server host '" + host.substr(0, 80) +
                      "' is not allowed: give a dotted IPv4 address");
  tcp_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (tcp_fd_ < 0) socket_error("TCP socket", port);
  sockaddr_in a = ipv4(host, port);
  if (::bind(tcp_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(tcp_fd_, 8) != 0) {
    const int code = errno;
    ::close(tcp_fd_);
    errno = code;
    socket_error("cannot listen on TCP", port);
  }
  socklen_t len = sizeof a;
  ::getsockname(tcp_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  udp_fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  sockaddr_in u = ipv4(host, port_);
  if (udp_fd_ < 0 || ::bind(udp_fd_, reinterpret_cast<sockaddr*>(&u), sizeof u) != 0) {
    const int code = errno;
    ::close(tcp_fd_);
    if (udp_fd_ >= 0) ::close(udp_fd_);
    errno = code;
    socket_error("cannot bind UDP", port_);
  }
}

VrpnTrackerServer::~VrpnTrackerServer() {
  for (Client& c : clients_)
    if (c.fd >= 0) ::close(c.fd);
  if (tcp_fd_ >= 0) ::close(tcp_fd_);
  if (udp_fd_ >= 0) ::close(udp_fd_);
}

std::size_t VrpnTrackerServer::clients() const {
  return static_cast<std::size_t>(
      std::count_if(clients_.begin(), clients_.end(), [](const Client& c) { return c.greeted; }));
}

void VrpnTrackerServer::greet(Client& c) {
  const auto cookie = vrpn_cookie();
  c.queue.insert(c.queue.end(), cookie.begin(), cookie.end());
  append_vrpn_message(
      c.queue, {kTrackerSender, kSenderDescription, 0.0, vrpn_name_payload(tracker_)}, sequence_++);
  append_vrpn_message(c.queue,
                      {kPosQuatTypeId, kTypeDescription, 0.0, vrpn_name_payload(kPosQuatType)},
                      sequence_++);
  c.greeted = true;
  ++connections_;
}

void VrpnTrackerServer::drop(Client& c) {
  if (c.fd >= 0) ::close(c.fd);
  c.fd = -1;
  ++dropped_;
}

void VrpnTrackerServer::flush(Client& c) {
  while (c.fd >= 0 && !c.queue.empty()) {
    const ssize_t n = ::send(c.fd, c.queue.data(), c.queue.size(), MSG_NOSIGNAL);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) drop(c);
      return;
    }
    c.queue.erase(c.queue.begin(), c.queue.begin() + n);
  }
}

void VrpnTrackerServer::poll() {
  // TCP clients connecting to the port.
  for (;;) {
    const int fd = ::accept4(tcp_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) break;
    if (clients_.size() >= kMaxClients) {
      ::close(fd);
      ++dropped_;
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    Client c;
    c.fd = fd;
    greet(c);
    clients_.push_back(std::move(c));
  }
  // VRPN's connect-back request: "HOST PORT" (zero-terminated ASCII) by UDP; the server
  // connects to HOST:PORT by TCP (only to the address the datagram came from, as VRPN does).
  for (int i = 0; i < 16; ++i) {
    char msg[200];
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(udp_fd_, msg, sizeof msg - 1, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) break;
    msg[n] = '\0';
    std::istringstream in(msg);
    std::string host;
    long port = 0;
    if (!(in >> host >> port) || port < 1024 || port > 65535 || clients_.size() >= kMaxClients)
      continue;  // malformed, as VRPN's server ignores it
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    sockaddr_in to = from;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0 && errno != EINPROGRESS) {
      ::close(fd);
      continue;
    }
    Client c;
    c.fd = fd;
    c.connecting = true;
    clients_.push_back(std::move(c));
  }
  for (Client& c : clients_) {
    if (c.fd < 0) continue;
    if (c.connecting) {
      pollfd p{c.fd, POLLOUT, 0};
      if (::poll(&p, 1, 0) <= 0) continue;
      int err = 0;
      socklen_t len = sizeof err;
      ::getsockopt(c.fd, SOL_SOCKET, SO_ERROR, &err, &len);
      if (err != 0) {
        drop(c);
        continue;
      }
      c.connecting = false;
      greet(c);
    }
    std::uint8_t buffer[4096];
    for (int reads = 0; reads < 16 && c.fd >= 0; ++reads) {
      const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
        drop(c);
        break;
      }
      if (n < 0) break;
      c.decoder.push(buffer, static_cast<std::size_t>(n));
      while (c.decoder.next()) {
      }  // the client's own descriptions and pings: nothing to answer for a tracker
      if (c.decoder.failed()) drop(c);
    }
    flush(c);
  }
  std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
}

void VrpnTrackerServer::publish(double time_s, const TrackerPose& pose) {
  const VrpnMessage m{kTrackerSender, kPosQuatTypeId, time_s, pack_pos_quat(pose)};
  for (Client& c : clients_) {
    if (c.fd < 0 || !c.greeted) continue;
    append_vrpn_message(c.queue, m, sequence_);
    if (c.queue.size() > kMaxQueuedBytes)
      drop(c);
    else
      flush(c);
  }
  ++sequence_;
  std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
}

}  // namespace flatflight::mocap
