#include "flatflight/bridge/udp_link.h"

#include <gtest/gtest.h>

#include <vector>

#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/core/errors.h"
#include "support/matchers.h"

namespace flatflight::bridge {
namespace {

TEST(UdpLink, AddressesParseAsMavsdkSpellsThem) {
  const auto in = parse_udp_address("udpin://0.0.0.0:14540");
  ASSERT_TRUE(in);
  EXPECT_TRUE(in->listen);
  EXPECT_EQ(in->port, 14540);
  const auto out = parse_udp_address("udpout://127.0.0.1:14580");
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->listen);
  // Finding 1 of issue 21: MAVSDK's udp:// binds (its older spelling of udpin://), so the
  // README's command listens where PX4 SITL sends.
  EXPECT_TRUE(parse_udp_address("udp://:14540")->listen);
  EXPECT_TRUE(parse_udp_address("udp://127.0.0.1:14540")->listen);
  EXPECT_TRUE(parse_udp_address("udp://localhost:14540"));
  for (const char* bad : {"tcp://1.2.3.4:5", "udp://1.2.3.4", "udp://1.2.3.4:99999",
                          "udp://host.example:14540", "udpout://127.0.0.1:0", "udp://1.2.3.4:x"})
    EXPECT_FALSE(parse_udp_address(bad)) << bad;
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [] { UdpLink link("serial:///dev/ttyS0"); }, "--connect = 'serial:///dev/ttyS0'"));
}

TEST(UdpLink, MavlinkFramesCrossRealSocketsBothWays) {
  // The autopilot's side listens on a free port; the offboard side sends to it; the listener
  // answers whoever spoke.
  UdpLink autopilot("udpin://127.0.0.1:0");
  ASSERT_GT(autopilot.local_port(), 0);
  UdpLink offboard("udpout://127.0.0.1:" + std::to_string(autopilot.local_port()));
  std::vector<std::uint8_t> buf(kMaxFrameBytes);
  EXPECT_FALSE(autopilot.send(buf.data(), 1));  // no peer yet
  std::uint8_t rx[2048];
  EXPECT_EQ(autopilot.receive(rx, sizeof rx), 0u);  // nothing waiting: no blocking

  FrameWriter gcs(255, 190);
  Heartbeat hb;
  hb.type = 6;
  const std::size_t n = write(gcs, pack(hb), buf.data());
  ASSERT_TRUE(offboard.send(buf.data(), n));
  ASSERT_TRUE(autopilot.wait(2.0));
  const std::size_t got = autopilot.receive(rx, sizeof rx);
  ASSERT_EQ(got, n);
  MavlinkParser parser;
  std::vector<MavlinkFrame> frames;
  parser.push(rx, got, frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(unpack<Heartbeat>(frames[0])->type, 6);

  FrameWriter vehicle(1, 1);
  CommandAck ack;
  ack.command = 176;
  const std::size_t m = write(vehicle, pack(ack), buf.data());
  ASSERT_TRUE(autopilot.send(buf.data(), m));
  ASSERT_TRUE(offboard.wait(2.0));
  const std::size_t back = offboard.receive(rx, sizeof rx);
  MavlinkParser p2;
  frames.clear();
  p2.push(rx, back, frames);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(unpack<CommandAck>(frames[0])->command, 176);
  EXPECT_FALSE(offboard.wait(0.01));  // and nothing more
}

// Finding 8 of issue 21: the sitl answered whoever sent the last datagram, so one program
// sending from another port diverted its telemetry; and two programs could bind one port.
TEST(UdpLink, AListenerKeepsItsFirstPeerAndAPortIsBoundOnce) {
  UdpLink vehicle("udpin://127.0.0.1:0");
  UdpLink first("udpin://127.0.0.1:0");
  UdpLink other("udpout://127.0.0.1:" + std::to_string(vehicle.local_port()));
  // Before anyone speaks: the default peer (PX4 SITL streams to 14540 from boot).
  vehicle.set_default_peer("127.0.0.1", first.local_port());
  const std::uint8_t hello[] = {1, 2, 3};
  ASSERT_TRUE(vehicle.send(hello, sizeof hello));
  ASSERT_TRUE(first.wait(2.0));
  std::uint8_t rx[64];
  ASSERT_EQ(first.receive(rx, sizeof rx), 3u);  // first now answers the vehicle
  ASSERT_TRUE(first.send(hello, 1));
  ASSERT_TRUE(vehicle.wait(2.0));
  EXPECT_EQ(vehicle.receive(rx, sizeof rx), 1u);
  // Another program speaks from its own port: read, but the answers still go to the first.
  ASSERT_TRUE(other.send(hello, 2));
  ASSERT_TRUE(vehicle.wait(2.0));
  EXPECT_EQ(vehicle.receive(rx, sizeof rx), 2u);
  ASSERT_TRUE(vehicle.send(hello, 3));
  ASSERT_TRUE(first.wait(2.0));
  EXPECT_EQ(first.receive(rx, sizeof rx), 3u);
  EXPECT_FALSE(other.wait(0.05));
  // The port is the vehicle's alone.
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<Error>(
      [&] { UdpLink again("udpin://127.0.0.1:" + std::to_string(vehicle.local_port())); },
      "Address already in use"));
}

}  // namespace
}  // namespace flatflight::bridge
