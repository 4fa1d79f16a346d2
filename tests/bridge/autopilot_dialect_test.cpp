#include "flatflight/bridge/autopilot_dialect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "flatflight/core/rotation.h"

namespace flatflight::bridge {
namespace {

ThrustCurve curve() {
  ThrustCurveParams p;
  p.hover_throttle = 0.4;
  p.curve_factor = 0.3;
  return ThrustCurve(p, 1.5, 9.81);
}

TEST(AutopilotDialect, Px4GetsTheHeadingRateAndArduPilotItsBodyRates) {
  // At 33 deg of roll a heading rate of 1 rad/s is a body yaw rate r = psi' cos(phi) of 0.84:
  // PX4 wants psi' itself (it turns its yaw setpoint about world z); ArduPilot all three body
  // rates of that turn, (0, psi' sin phi, psi' cos phi), with no rate masked (4.6 refuses a
  // partial mask).
  Command c{1.5 * 9.81, 33.0 * kDegToRad, 0.0, std::cos(33.0 * kDegToRad)};
  const Setpoint px4 = attitude_setpoint(Autopilot::kPx4, c, 0.5, 1.0, curve(), 7);
  EXPECT_EQ(px4.message.type_mask, kIgnoreRollRate | kIgnorePitchRate);
  EXPECT_FLOAT_EQ(px4.message.body_yaw_rate_radps, 1.0f);
  EXPECT_NEAR(px4.message.thrust, 0.4, 1e-6);  // the weight at the hover throttle
  const Setpoint ardu = attitude_setpoint(Autopilot::kArduPilot, c, 0.5, 1.0, curve(), 7);
  EXPECT_EQ(ardu.message.type_mask, 0);
  EXPECT_NEAR(ardu.message.body_roll_rate_radps, 0.0, 1e-6);
  EXPECT_NEAR(ardu.message.body_pitch_rate_radps, std::sin(33.0 * kDegToRad), 1e-6);
  EXPECT_NEAR(ardu.message.body_yaw_rate_radps, std::cos(33.0 * kDegToRad), 1e-6);
  EXPECT_EQ(ardu.message.q, px4.message.q);
  // The attitude carries roll, pitch and the heading in both.
  const auto& q = px4.message.q;
  const EulerAngles e =
      euler_from_rotation(Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix());
  EXPECT_NEAR(e.roll_rad, 33.0 * kDegToRad, 1e-6);
  EXPECT_NEAR(e.yaw_rad, 0.5, 1e-6);
}

TEST(AutopilotDialect, TheHeadingRateOfABankedTurnIsTheWorldRateItsBodyRatesCome) {
  // A body at roll phi and pitch theta turning about world z at psi' has body rates R^T (0, 0,
  // psi'); from its r alone the heading rate PX4 wants is that psi', at any bank and either way.
  for (double psi_dot : {0.8, -1.3})
    for (double roll : {0.0, 0.5, -0.7})
      for (double pitch : {0.0, 0.3, -0.4}) {
        const Mat3 R = rotation_ib({roll, pitch, 0.2});
        const Vec3 w_b = R.transpose() * Vec3(0.0, 0.0, psi_dot);
        EXPECT_NEAR(heading_rate_from_yaw_rate(w_b.z(), roll, pitch), psi_dot, 1e-12)
            << roll << " " << pitch;
      }
  // Tilted beyond 84 deg the division is not made.
  EXPECT_EQ(heading_rate_from_yaw_rate(0.5, 1.5, 0.0), 0.5);
}

TEST(AutopilotDialect, TheAttitudeModesSendTheirRates) {
  Command c;
  c.thrust_N = 20.0;
  c.mode = CommandMode::kAttitudeRates;
  c.q_ib = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vec3::UnitX()));
  c.omega_b_radps = Vec3(0.1, -0.2, 0.3);
  for (Autopilot a : {Autopilot::kPx4, Autopilot::kArduPilot}) {
    const Setpoint s = attitude_setpoint(a, c, 0.0, 0.0, curve(), 1);
    EXPECT_EQ(s.message.type_mask, 0);
    EXPECT_FLOAT_EQ(s.message.body_pitch_rate_radps, -0.2f);
  }
  c.mode = CommandMode::kRates;
  EXPECT_EQ(attitude_setpoint(Autopilot::kPx4, c, 0.0, 0.0, curve(), 1).message.type_mask,
            kIgnoreAttitude);
}

TEST(AutopilotDialect, NanNeverReachesTheWire) {
  Command c{std::numeric_limits<double>::quiet_NaN(), 0.1, std::numeric_limits<double>::infinity(),
            0.0};
  const Setpoint s = attitude_setpoint(Autopilot::kPx4, c, 0.0, 0.0, curve(), 1);
  EXPECT_TRUE(s.thrust_flags & kThrottleInvalid);
  EXPECT_TRUE(std::isfinite(s.message.thrust));
  for (float v : s.message.q) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(s.message.q[0], 1.0f);  // level
}

TEST(AutopilotDialect, ModeArmAndIntervalCommands) {
  EXPECT_EQ(set_mode(Autopilot::kPx4, FlightMode::kOffboard).param[1], 6.0f);
  EXPECT_EQ(set_mode(Autopilot::kArduPilot, FlightMode::kOffboard).param[1], 4.0f);
  EXPECT_EQ(set_mode(Autopilot::kPx4, FlightMode::kOffboard).command, 176);
  EXPECT_EQ(set_mode(Autopilot::kPx4, FlightMode::kOffboard).param[0], 1.0f);  // custom mode
  // PX4 AUTO (4) with its sub mode LOITER (3) or LAND (6); ArduPilot LOITER 5, LAND 9.
  EXPECT_EQ(set_mode(Autopilot::kPx4, FlightMode::kHold).param[1], 4.0f);
  EXPECT_EQ(set_mode(Autopilot::kPx4, FlightMode::kHold).param[2], 3.0f);
  EXPECT_EQ(set_mode(Autopilot::kPx4, FlightMode::kLand).param[2], 6.0f);
  EXPECT_EQ(set_mode(Autopilot::kArduPilot, FlightMode::kHold).param[1], 5.0f);
  EXPECT_EQ(set_mode(Autopilot::kArduPilot, FlightMode::kLand).param[1], 9.0f);
  EXPECT_EQ(arm_disarm(true).param[0], 1.0f);
  EXPECT_EQ(arm_disarm(false).command, 400);
  const CommandLong i = set_message_interval(32, 50.0);
  EXPECT_EQ(i.command, 511);
  EXPECT_EQ(i.param[0], 32.0f);
  EXPECT_EQ(i.param[1], 20000.0f);  // microseconds
  EXPECT_FALSE(parse_autopilot("betaflight"));
}

}  // namespace
}  // namespace flatflight::bridge

namespace flatflight::bridge {
namespace {

TEST(AutopilotDialect, HeartbeatModesDecodeAsEachAutopilotPacksThem) {
  // PX4's heartbeat in OFFBOARD carries custom_mode 6 << 16 = 393216 (px4_custom_mode.h's
  // union: main mode in the third byte, sub mode in the fourth).
  Heartbeat hb;
  hb.custom_mode = 393216;
  EXPECT_EQ(flight_mode(Autopilot::kPx4, hb), FlightMode::kOffboard);
  hb.custom_mode = (4u << 16) | (3u << 24);
  EXPECT_EQ(flight_mode(Autopilot::kPx4, hb), FlightMode::kHold);
  hb.custom_mode = (4u << 16) | (6u << 24);
  EXPECT_EQ(flight_mode(Autopilot::kPx4, hb), FlightMode::kLand);
  hb.custom_mode = 3u << 16;  // POSCTL
  EXPECT_EQ(flight_mode(Autopilot::kPx4, hb), FlightMode::kOther);
  hb.custom_mode = 4;  // GUIDED on ArduPilot, nothing on PX4
  EXPECT_EQ(flight_mode(Autopilot::kArduPilot, hb), FlightMode::kOffboard);
  EXPECT_EQ(flight_mode(Autopilot::kPx4, hb), FlightMode::kOther);
  for (Autopilot a : {Autopilot::kPx4, Autopilot::kArduPilot})
    for (FlightMode m : {FlightMode::kOffboard, FlightMode::kHold, FlightMode::kLand}) {
      hb.custom_mode = custom_mode(a, m);
      EXPECT_EQ(flight_mode(a, hb), m) << to_string(a) << " " << to_string(m);
    }
  hb.base_mode = kModeFlagArmed | kModeFlagCustomModeEnabled;
  EXPECT_TRUE(is_armed(hb));
  hb.base_mode = kModeFlagCustomModeEnabled;
  EXPECT_FALSE(is_armed(hb));
}

}  // namespace
}  // namespace flatflight::bridge

namespace flatflight::bridge {
namespace {

// The traits table is the one description of a dialect: every autopilot has a row whose name
// parses back to it, and each of its modes survives the HEARTBEAT round trip under its numbers.
TEST(DialectTraits, EveryRowNamesItsAutopilotAndItsModesRoundTrip) {
  ASSERT_EQ(dialect_traits().size(), 2u);
  for (const DialectTraits& d : dialect_traits()) {
    EXPECT_EQ(&dialect(d.autopilot), &d);
    EXPECT_EQ(parse_autopilot(d.name), d.autopilot);
    std::set<std::uint32_t> seen;
    for (FlightMode m : {FlightMode::kOffboard, FlightMode::kHold, FlightMode::kLand}) {
      Heartbeat hb;
      hb.custom_mode = custom_mode(d.autopilot, m);
      EXPECT_EQ(flight_mode(d.autopilot, hb), m) << d.name << " " << to_string(m);
      EXPECT_TRUE(seen.insert(hb.custom_mode).second) << d.name;
      const CommandLong c = set_mode(d.autopilot, m);
      EXPECT_EQ(c.param[1], static_cast<float>(m == FlightMode::kOffboard ? d.offboard.main
                                               : m == FlightMode::kHold   ? d.hold.main
                                                                          : d.land.main));
    }
  }
  // PX4 packs main << 16 | sub << 24 (AUTO.LOITER = 4, 3); ArduPilot sends LOITER's 5.
  EXPECT_EQ(custom_mode(Autopilot::kPx4, FlightMode::kHold), (4u << 16) | (3u << 24));
  EXPECT_EQ(custom_mode(Autopilot::kArduPilot, FlightMode::kHold), 5u);
}

}  // namespace
}  // namespace flatflight::bridge
