#pragma once
// A VRPN tracker server (POSIX sockets, non-blocking) for `flatflight sitl`: the simulated
// motion capture served as Vicon Tracker or Motive serve theirs (vrpn_protocol.h). It takes a
// client both ways a VRPN 07.x server does: a TCP connection to its port (a "tcp://" client),
// and VRPN's default, a UDP datagram to the same port number, "HOST PORT" in ASCII, asking the
// server to connect back over TCP to that port. Each connection gets the cookie, the
// description of the tracker's sender and of the Pos_Quat type, then every pose published. A
// client whose cookie is of another version, who breaks the protocol, or who cannot keep up
// (more than kMaxQueuedBytes unsent) is closed.

#include <cstdint>
#include <string>
#include <vector>

#include "flatflight/mocap/vrpn_protocol.h"

namespace flatflight::mocap {

class VrpnTrackerServer {
 public:
  static constexpr std::size_t kMaxClients = 8;
  static constexpr std::size_t kMaxQueuedBytes = 1 << 20;
  /// Listens on host:port (TCP and UDP; port 0: a free TCP port, UDP on the same number).
  /// Throws flatflight::Error when the sockets cannot be opened (and why).
  VrpnTrackerServer(std::string tracker, const std::string& host, std::uint16_t port);
  ~VrpnTrackerServer();
  VrpnTrackerServer(const VrpnTrackerServer&) = delete;
  VrpnTrackerServer& operator=(const VrpnTrackerServer&) = delete;

  /// Accepts connections and requests, reads clients' bytes; never blocks.
  void poll();
  /// Sends a pose captured at time_s (the server's clock) to every connected client.
  void publish(double time_s, const TrackerPose& pose);
  std::uint16_t port() const { return port_; }
  std::size_t clients() const;
  std::size_t connections() const { return connections_; }
  std::size_t dropped_clients() const { return dropped_; }
  const std::string& tracker() const { return tracker_; }

 private:
  struct Client {
    int fd = -1;
    bool connecting = false;  // a connect-back not yet established
    bool greeted = false;     // cookie and descriptions queued
    VrpnStreamDecoder decoder;
    std::vector<std::uint8_t> queue;
  };
  void greet(Client& c);
  void flush(Client& c);
  void drop(Client& c);
  std::string tracker_;
  int tcp_fd_ = -1, udp_fd_ = -1;
  std::uint16_t port_ = 0;
  std::vector<Client> clients_;
  std::uint32_t sequence_ = 0;
  std::size_t connections_ = 0, dropped_ = 0;
};

}  // namespace flatflight::mocap
