#include "flatflight/bridge/serial_link.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <vector>

#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/core/errors.h"
#include "support/matchers.h"

namespace flatflight::bridge {
namespace {

TEST(SerialLink, AddressesParseAsMavsdkSpellsThem) {
  const auto a = parse_serial_address("serial:///dev/ttyACM0:921600");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->path, "/dev/ttyACM0");
  EXPECT_EQ(a->baud, 921600u);
  EXPECT_EQ(parse_serial_address("serial:///dev/ttyUSB1")->baud, 57600u);
  for (const char* bad : {"serial://dev/ttyS0", "serial:///dev/ttyS0:12345", "serial://",
                          "serial:///dev/ttyS0:", "udp://1.2.3.4:5"})
    EXPECT_FALSE(parse_serial_address(bad)) << bad;
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [] { SerialLink link("serial:///dev/ttyS0:12345"); }, "'serial:///dev/ttyS0:12345'"));
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<Error>(
      [] { SerialLink link("serial:///nonexistent/tty"); }, "/nonexistent/tty: cannot open"));
  EXPECT_TRUE(flatflight::testing::ThrowsWithMessage<ConfigError>(
      [] { open_link("tcp://1.2.3.4:5"); }, "serial:///PATH[:BAUD]"));
}

// A pseudo-terminal pair: the kernel's tty layer, as a USB autopilot's port would be.
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) return;
    slave = ptsname(master);
  }
  ~Pty() {
    if (master >= 0) ::close(master);
  }
};

TEST(SerialLink, MavlinkFramesCrossAPseudoTerminalBothWays) {
  Pty pty;
  ASSERT_FALSE(pty.slave.empty());
  SerialLink link("serial://" + pty.slave + ":921600");
  std::uint8_t rx[4096];
  EXPECT_EQ(link.receive(rx, sizeof rx), 0u);  // nothing waiting: no blocking

  // Three frames written at once by "the autopilot" on the master side, read as a stream.
  FrameWriter autopilot(1, 1);
  std::vector<std::uint8_t> bytes;
  std::uint8_t frame[kMaxFrameBytes];
  for (int i = 0; i < 3; ++i) {
    LocalPositionNed p;
    p.x_m = static_cast<float>(i);
    const std::size_t n = write(autopilot, pack(p), frame);
    bytes.insert(bytes.end(), frame, frame + n);
  }
  ASSERT_EQ(::write(pty.master, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  MavlinkParser parser;
  std::vector<MavlinkFrame> frames;
  for (int tries = 0; tries < 50 && frames.size() < 3; ++tries) {
    if (!link.wait(0.1)) continue;
    const std::size_t n = link.receive(rx, sizeof rx);
    parser.push(rx, n, frames);
  }
  ASSERT_EQ(frames.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(frames[i].sequence, i);
    EXPECT_EQ(unpack<LocalPositionNed>(frames[i])->x_m, static_cast<float>(i));
  }
  EXPECT_EQ(parser.stats().skipped_bytes, 0u);  // raw mode: no byte added or changed

  // And back: a heartbeat from the link reaches the master byte for byte.
  FrameWriter gcs(245, 191);
  Heartbeat hb;
  hb.type = 6;
  const std::size_t n = write(gcs, pack(hb), frame);
  ASSERT_TRUE(link.send(frame, n));
  std::vector<std::uint8_t> back;
  for (int tries = 0; tries < 50 && back.size() < n; ++tries) {
    pollfd p{pty.master, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t got = ::read(pty.master, rx, sizeof rx);
    if (got > 0) back.insert(back.end(), rx, rx + got);
  }
  ASSERT_EQ(back.size(), n);
  EXPECT_TRUE(std::equal(back.begin(), back.end(), frame));
}

}  // namespace
}  // namespace flatflight::bridge
