// The VRPN client and server over real loopback sockets.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "flatflight/core/errors.h"
#include "flatflight/mocap/vrpn_tracker_client.h"
#include "flatflight/mocap/vrpn_tracker_server.h"

namespace flatflight::mocap {
namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

TEST(VrpnAddress, TakesVrpnsOwnSpellingAndRefusesOthers) {
  auto a = parse_vrpn_address("vrpn://Tracker0@localhost");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->tracker, "Tracker0");
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 3883);
  a = parse_vrpn_address("vrpn://quad 1@10.0.0.2:3884");
  EXPECT_FALSE(a);  // a space is not in a VRPN name
  a = parse_vrpn_address("vrpn://quad_1@10.0.0.2:3884");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->port, 3884);
  EXPECT_TRUE(vrpn_name_allowed("Rigid_Body-1"));
  for (const std::string& bad :
       std::vector<std::string>{"", "my quad", "a@b", "t\x01", std::string(100, 'x')})
    EXPECT_FALSE(vrpn_name_allowed(bad)) << bad;
  for (const char* bad : {"Tracker0@localhost", "vrpn://@localhost", "vrpn://T@", "vrpn://T@h:0",
                          "vrpn://T@1.2.3.4:70000", "vrpn://T@vicon.local"})
    EXPECT_FALSE(parse_vrpn_address(bad)) << bad;
  try {
    VrpnTrackerClient c("vrpn://T@vicon.local", 0, "link.mocap.source");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("link.mocap.source = 'vrpn://T@vicon.local'"),
              std::string::npos);
  }
}

// Runs both sides until the client has `want` poses or two seconds pass.
std::vector<StampedPose> serve(VrpnTrackerServer& server, VrpnTrackerClient& client,
                               std::size_t want, const TrackerPose& pose) {
  std::vector<StampedPose> got;
  const double start = now_s();
  double t = 100.0;
  while (got.size() < want && now_s() - start < 2.0) {
    server.poll();
    client.poll(now_s(), got);
    if (client.connected() && server.clients() > 0) server.publish(t += 0.01, pose);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return got;
}

TEST(VrpnTracker, TheClientReadsTheServersPosesOverTcp) {
  VrpnTrackerServer server("quad", "127.0.0.1", 0);
  VrpnTrackerClient client("vrpn://quad@127.0.0.1:" + std::to_string(server.port()), 0, "k");
  TrackerPose pose;
  pose.position = Vec3(0.25, -1.5, 1.0);
  pose.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const auto got = serve(server, client, 20, pose);
  ASSERT_EQ(got.size(), 20u) << client.last_error();
  EXPECT_EQ(got.back().pose.position, pose.position);
  EXPECT_NEAR(got.back().pose.q_world_body.angularDistance(pose.q_world_body), 0.0, 1e-12);
  EXPECT_NEAR(got[1].time_s - got[0].time_s, 0.01, 1e-6);  // the server's stamps, not arrival
  EXPECT_EQ(client.connections(), 1u);
}

TEST(VrpnTracker, TheClientConnectsAgainAfterTheServerRestarts) {
  std::uint16_t port = 0;
  {
    VrpnTrackerServer first("quad", "127.0.0.1", 0);
    port = first.port();
    VrpnTrackerClient probe("vrpn://quad@127.0.0.1:" + std::to_string(port), 0, "k");
    ASSERT_EQ(serve(first, probe, 3, TrackerPose{}).size(), 3u);
  }
  VrpnTrackerClient client("vrpn://quad@127.0.0.1:" + std::to_string(port), 0, "k", 0.05);
  std::vector<StampedPose> got;
  client.poll(now_s(), got);  // nobody listens: refused
  for (int i = 0; i < 50 && client.last_error().empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    client.poll(now_s(), got);
  }
  EXPECT_NE(client.last_error().find("refused"), std::string::npos) << client.last_error();
  VrpnTrackerServer second("quad", "127.0.0.1", port);
  EXPECT_EQ(serve(second, client, 3, TrackerPose{}).size(), 3u) << client.last_error();
}

// VRPN's default connection: the client asks by UDP, "HOST PORT", and the server connects back
// over TCP. Done here by hand, as a stock VRPN client does it.
TEST(VrpnTracker, TheServerConnectsBackWhenAskedByUdpAsVrpnClientsDo) {
  VrpnTrackerServer server("quad", "127.0.0.1", 0);
  const int listen_fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(listen_fd, 1), 0);
  socklen_t len = sizeof a;
  ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&a), &len);
  const int udp = ::socket(AF_INET, SOCK_DGRAM, 0);
  const std::string request = "127.0.0.1 " + std::to_string(ntohs(a.sin_port));
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(server.port());
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_GT(::sendto(udp, request.c_str(), request.size() + 1, 0, reinterpret_cast<sockaddr*>(&to),
                     sizeof to),
            0);
  pollfd p{listen_fd, POLLIN, 0};
  for (int i = 0; i < 200 && ::poll(&p, 1, 5) == 0; ++i) server.poll();
  const int fd = ::accept(listen_fd, nullptr, nullptr);
  ASSERT_GE(fd, 0);
  const auto cookie = vrpn_cookie();
  ASSERT_EQ(::send(fd, cookie.data(), cookie.size(), 0), 24);
  VrpnTrackerReader reader("quad", 0);
  std::vector<StampedPose> got;
  TrackerPose pose;
  pose.position = Vec3(3.0, 2.0, 1.0);
  for (int i = 0; i < 400 && got.empty(); ++i) {
    server.poll();
    server.publish(1.0 + i, pose);
    std::uint8_t buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n > 0) {
      ASSERT_TRUE(reader.push(buf, static_cast<std::size_t>(n), got));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got[0].pose.position, pose.position);
  ::close(fd);
  ::close(udp);
  ::close(listen_fd);
}

TEST(VrpnTracker, AClientOfAnotherVersionIsClosed) {
  VrpnTrackerServer server("quad", "127.0.0.1", 0);
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(server.port());
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  char cookie[24] = "vrpn: ver. 06.01  0";
  ASSERT_EQ(::send(fd, cookie, sizeof cookie, 0), 24);
  for (int i = 0; i < 200 && server.dropped_clients() == 0; ++i) {
    server.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(server.dropped_clients(), 1u);
  EXPECT_EQ(server.clients(), 0u);
  ::close(fd);
}

}  // namespace
}  // namespace flatflight::mocap
