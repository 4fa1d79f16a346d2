#include "flatflight/bridge/mavlink_attitude_target.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "flatflight/core/rotation.h"
#include "support/matchers.h"

namespace flatflight::bridge {
namespace {

constexpr double kFloatTol = 1e-6;  // the message carries single-precision floats

TEST(Mavlink, ChecksumIsCrc16Mcrf4xx) {
  // The catalogued check value of CRC-16/MCRF4XX for "123456789".
  const std::uint8_t text[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16_mcrf4xx(text, sizeof text), 0x6F91);
}

TEST(Mavlink, FrameLayout) {
  AttitudeTarget t;
  t.time_boot_ms = 0x01020304;
  t.thrust = 0.5f;
  t.type_mask = kIgnoreRollPitchRates;
  const Frame f = encode(t, 7, 42, 191);
  EXPECT_EQ(f.bytes[0], 0xFD);
  EXPECT_EQ(f.bytes[4], 7);
  EXPECT_EQ(f.bytes[5], 42);
  EXPECT_EQ(f.bytes[6], 191);
  EXPECT_EQ(f.bytes[7], 82);
  EXPECT_EQ(f.bytes[8], 0);
  EXPECT_EQ(f.bytes[9], 0);
  EXPECT_EQ(f.bytes[10], 0x04);  // time_boot_ms, little endian, first in the payload
  EXPECT_EQ(f.bytes[13], 0x01);
  // type_mask (byte 38) is the last non-zero byte: the zero thrust_body extension is truncated.
  EXPECT_EQ(f.bytes[1], 39);
  EXPECT_EQ(f.size, 12u + 39u);
  EXPECT_EQ(f.bytes[10 + 38], kIgnoreRollPitchRates);
  // Trailing zeros are dropped (MAVLink 2): zero mask and targets.
  t.type_mask = 0;
  t.target_component = 0;
  t.target_system = 0;
  const Frame g = encode(t, 0, 1, 1);
  EXPECT_EQ(g.bytes[1], 36);
  ASSERT_TRUE(decode(g.bytes.data(), g.size).has_value());
  EXPECT_EQ(decode(g.bytes.data(), g.size)->type_mask, 0);
}

TEST(Mavlink, CommandRoundTripsThroughTheWire) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> tilt(-0.6, 0.6), yaw(-3.1, 3.1), thrust(0.0, 50.0);
  for (int i = 0; i < 500; ++i) {
    const Command c{thrust(rng), tilt(rng), tilt(rng), tilt(rng)};
    const double psi = yaw(rng);
    const AttitudeTarget t = attitude_target(c, psi, 42.0, 1000u + static_cast<std::uint32_t>(i));
    const Frame f = encode(t, static_cast<std::uint8_t>(i), 255, 190);
    const auto back = decode(f.bytes.data(), f.size);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->time_boot_ms, t.time_boot_ms);
    EXPECT_EQ(back->q, t.q);
    EXPECT_EQ(back->thrust, t.thrust);
    // The quaternion is the commanded attitude (ZYX, body to NED) at the given heading.
    const Eigen::Quaterniond q(back->q[0], back->q[1], back->q[2], back->q[3]);
    const EulerAngles e = euler_from_rotation(q.toRotationMatrix());
    EXPECT_NEAR(e.roll_rad, c.roll_rad, kFloatTol);
    EXPECT_NEAR(e.pitch_rad, c.pitch_rad, kFloatTol);
    EXPECT_NEAR(wrap_angle(e.yaw_rad - psi), 0.0, kFloatTol);
    EXPECT_NEAR(back->body_yaw_rate_radps, c.yaw_rate_radps, kFloatTol);
    EXPECT_NEAR(back->thrust, std::min(c.thrust_N / 42.0, 1.0), kFloatTol);
    EXPECT_EQ(back->type_mask, kIgnoreRollPitchRates);
  }
}

TEST(Mavlink, CorruptFramesAreRejected) {
  const Frame f = encode(attitude_target({15.0, 0.1, -0.1, 0.2}, 0.5, 42.0, 5), 1, 1, 1);
  for (std::size_t i = 1; i < f.size; ++i) {
    Frame bad = f;
    bad.bytes[i] ^= 0x10;
    EXPECT_FALSE(decode(bad.bytes.data(), bad.size).has_value()) << "byte " << i;
  }
  EXPECT_FALSE(decode(f.bytes.data(), f.size - 1).has_value());
  EXPECT_TRUE(decode(f.bytes.data(), f.size).has_value());
}

}  // namespace
}  // namespace flatflight::bridge
