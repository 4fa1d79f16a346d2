// The simulated autopilot with ArduPilot Copter 4.5's semantics (SitlParams::ardupilot()), each
// rule as read in ArduPilot's sources (simulated_autopilot.h lists them), checked by what the
// vehicle does: heights, speeds, tilts and headings, not only the replies.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>

#include "flatflight/core/rotation.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/io/config.h"
#include "flatflight/sitl/simulated_autopilot.h"
#include "support/mavlink_wire.h"

namespace flatflight::sitl {
namespace {

using namespace bridge;

SitlParams ardupilot(std::uint32_t guid_options = 8) {
  SitlParams p = SitlParams::ardupilot();
  p.guid_options = guid_options;
  return p;
}

struct Copter {
  explicit Copter(const SitlParams& p = ardupilot(), std::vector<std::string> overrides = {})
      : c(config(std::move(overrides))), ap(c.vehicle, c.scenario, c.simulation, p) {}
  static io::Config config(std::vector<std::string> o) {
    o.insert(o.begin(), "scenario=ideal");
    return flight::parse_config("", o);
  }
  io::Config c;
  SimulatedAutopilot ap;
  std::vector<Payload> out;
  std::map<std::uint32_t, int> sent;  // message id -> count, over the ticks flown
  std::optional<Heartbeat> heartbeat;
  std::optional<ExtendedSysState> landed;
  flatflight::testing::MavlinkWire wire{245, 191};

  std::uint8_t command(const CommandLong& cmd) {
    out.clear();
    ap.on_frame(wire.frame(pack(cmd)), out);
    for (const Payload& p : out)
      if (p.message_id == CommandAck::kId) return unpack<CommandAck>(wire.frame(p))->result;
    ADD_FAILURE() << "no COMMAND_ACK";
    return 255;
  }
  CommandLong mode(std::uint32_t number) {
    CommandLong m = set_mode(Autopilot::kArduPilot, FlightMode::kOffboard);
    m.param[1] = static_cast<float>(number);
    return m;
  }
  static SetAttitudeTarget target(const Eigen::Quaterniond& q, double thrust,
                                  std::uint8_t mask = kIgnoreRollRate | kIgnorePitchRate |
                                                      kIgnoreYawRate) {
    SetAttitudeTarget s;
    s.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
           static_cast<float>(q.z())};
    s.thrust = static_cast<float>(thrust);
    s.type_mask = mask;
    return s;
  }
  void send(const SetAttitudeTarget& s) {
    out.clear();
    ap.on_frame(wire.frame(pack(s)), out);
  }
  /// Flies for seconds, sending s every tick when given.
  void fly(double seconds, const std::optional<SetAttitudeTarget>& s = std::nullopt) {
    const double end = ap.t_s() + seconds;
    while (ap.t_s() < end - 1e-9 && !ap.done()) {
      if (s) send(*s);
      out.clear();
      ap.step(out);
      for (const Payload& p : out) {
        ++sent[p.message_id];
        if (p.message_id == Heartbeat::kId) heartbeat = unpack<Heartbeat>(wire.frame(p));
        if (p.message_id == ExtendedSysState::kId) landed = unpack<ExtendedSysState>(wire.frame(p));
      }
    }
  }
  double hover() const {
    return c.vehicle.body.mass_kg * c.vehicle.body.gravity_mps2 / c.vehicle.airframe.max_thrust_N();
  }
  Vec3 p() const { return ap.session().true_p_ned_m(); }
  Vec3 v() const { return ap.session().true_v_ned_mps(); }
  /// GUIDED, armed, and about 1.5 m up, level at the hover thrust, nearly at rest.
  void take_off() {
    ASSERT_EQ(command(mode(kArduCopterModeGuided)), kResultAccepted);
    ASSERT_EQ(command(arm_disarm(true)), kResultAccepted);
    const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
    fly(0.5, target(level, 0.2 * hover()));  // spooled up at an idle thrust, as offboard does
    fly(1.0, target(level, 1.3 * hover()));  // up at about 0.3 g
    fly(1.0, target(level, 0.7 * hover()));  // and braked
    fly(0.5, target(level, hover()));
    ASSERT_FALSE(ap.session().on_ground());
    ASSERT_LT(std::abs(v().z()), 0.3);
  }
  bool saw(const std::string& text) {
    for (const SitlEvent& e : ap.events())
      if (e.text.find(text) != std::string::npos) return true;
    return false;
  }
};

TEST(SimulatedArduPilot, StreamsNothingUnaskedAndHasNoOdometry) {
  Copter a;
  a.fly(2.0);
  // SRx_* default to 0: a heartbeat at 1 Hz and a TIMESYNC request every 10 s, nothing else.
  EXPECT_EQ(a.sent[Heartbeat::kId], 2);
  EXPECT_EQ(a.sent[Timesync::kId], 1);
  EXPECT_EQ(a.sent.size(), 2u);
  ASSERT_TRUE(a.heartbeat);
  EXPECT_EQ(a.heartbeat->autopilot, 3);                           // MAV_AUTOPILOT_ARDUPILOTMEGA
  EXPECT_EQ(a.heartbeat->custom_mode, kArduCopterModeStabilize);  // INITIAL_MODE
  EXPECT_EQ(a.heartbeat->base_mode, 1 | 16 | 64);
  EXPECT_EQ(a.heartbeat->system_status, 3);  // STANDBY: landed
  EXPECT_EQ(flight_mode(Autopilot::kArduPilot, *a.heartbeat), FlightMode::kOther);
  // It has no message for ODOMETRY: DENIED ("No ap_message for mavlink id (331)").
  EXPECT_EQ(a.command(set_message_interval(Odometry::kId, 50.0)), kResultDenied);
  EXPECT_EQ(a.command(set_message_interval(999, 50.0)), kResultDenied);
  ASSERT_EQ(a.command(set_message_interval(LocalPositionNed::kId, 100.0)), kResultAccepted);
  ASSERT_EQ(a.command(set_message_interval(AttitudeQuaternion::kId, 50.0)), kResultAccepted);
  a.sent.clear();
  a.fly(1.0);
  EXPECT_EQ(a.sent[LocalPositionNed::kId], 100);
  EXPECT_EQ(a.sent[AttitudeQuaternion::kId], 50);
  EXPECT_EQ(a.sent[Odometry::kId], 0);
  // -1 stops a stream.
  ASSERT_EQ(a.command(set_message_interval(LocalPositionNed::kId, 0.0)), kResultAccepted);
  a.sent.clear();
  a.fly(0.5);
  EXPECT_EQ(a.sent[LocalPositionNed::kId], 0);
}

TEST(SimulatedArduPilot, ModesAndArmingAsArduCopterAnswersThem) {
  Copter a;
  a.fly(0.1);
  CommandLong no_custom = a.mode(kArduCopterModeGuided);
  no_custom.param[0] = 0.0f;
  EXPECT_EQ(a.command(no_custom), kResultDenied);  // the custom-mode bit is needed
  EXPECT_EQ(a.command(a.mode(3)), kResultFailed);  // AUTO: not flown by this double
  // GUIDED is taken at once, with no setpoint stream before it (PX4 refuses offboard so).
  EXPECT_EQ(a.command(a.mode(kArduCopterModeGuided)), kResultAccepted);
  EXPECT_EQ(a.ap.mode(), FlightMode::kOffboard);
  a.fly(1.0);
  ASSERT_TRUE(a.heartbeat);
  EXPECT_EQ(a.heartbeat->custom_mode, kArduCopterModeGuided);
  EXPECT_EQ(a.heartbeat->base_mode, 1 | 8 | 16 | 64);  // guided enabled
  // LAND does not allow arming.
  ASSERT_EQ(a.command(a.mode(kArduCopterModeLand)), kResultAccepted);
  EXPECT_EQ(a.command(arm_disarm(true)), kResultFailed);
  EXPECT_FALSE(a.ap.armed());
  a.take_off();
  a.fly(1.0, Copter::target(Eigen::Quaterniond::Identity(), a.hover()));
  EXPECT_EQ(a.heartbeat->base_mode, 1 | 8 | 16 | 64 | 128);
  EXPECT_EQ(a.heartbeat->system_status, 4);                // ACTIVE: in the air
  EXPECT_EQ(a.command(arm_disarm(false)), kResultFailed);  // in the air
  EXPECT_TRUE(a.ap.armed());
  CommandLong force = arm_disarm(false);
  force.param[1] = 21196.0f;
  EXPECT_EQ(a.command(force), kResultAccepted);
  EXPECT_FALSE(a.ap.armed());
}

TEST(SimulatedArduPilot, TakesSetpointsOnlyInGuidedAndDropsThrottleIgnoredOrNonUnitOnes) {
  Copter a;
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  a.send(Copter::target(level, 0.5));  // STABILIZE: dropped without a word
  EXPECT_EQ(a.ap.setpoints_received(), 0u);
  EXPECT_EQ(a.ap.setpoints_rejected(), 0u);
  ASSERT_EQ(a.command(a.mode(kArduCopterModeGuided)), kResultAccepted);
  a.send(Copter::target(level, 0.5));  // kept while disarmed
  EXPECT_EQ(a.ap.setpoints_received(), 1u);
  a.send(Copter::target(level, 0.5, kIgnoreRollRate | kIgnorePitchRate | kIgnoreYawRate | 0x40));
  EXPECT_EQ(a.ap.setpoints_rejected(), 1u);
  SetAttitudeTarget off = Copter::target(level, 0.5);
  off.q[0] = 1.001f;  // |q|^2 - 1 = 2e-3
  a.send(off);
  EXPECT_EQ(a.ap.setpoints_rejected(), 2u);
  off.q[0] = 1.0004f;  // within 1e-3: taken, normalised
  a.send(off);
  EXPECT_EQ(a.ap.setpoints_received(), 2u);
}

TEST(SimulatedArduPilot, WithoutGuidOptionsBit3TheThrustIsAClimbRate) {
  // The same numbers, two meanings. With bit 3 a thrust of hover + 10% accelerates upwards at
  // about 0.1 g; without it 0.7 is a climb of (0.7 - 0.5) 2 WPNAV_SPEED_UP = 1 m/s and 0.5 none.
  Copter climb(ardupilot(0));
  ASSERT_EQ(climb.command(climb.mode(kArduCopterModeGuided)), kResultAccepted);
  ASSERT_EQ(climb.command(arm_disarm(true)), kResultAccepted);
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  climb.fly(3.0, Copter::target(level, 0.7));
  EXPECT_NEAR(-climb.v().z(), 1.0, 0.05);  // up at 1 m/s
  const double z = climb.p().z();
  climb.fly(3.0, Copter::target(level, 0.5));
  EXPECT_NEAR(climb.v().z(), 0.0, 0.05);
  EXPECT_NEAR(climb.p().z(), z, 0.5);          // it stopped within half a metre
  climb.fly(1.0, Copter::target(level, 0.3));  // down at (0.5 - 0.3) 2 1.5 = 0.6 m/s
  EXPECT_NEAR(climb.v().z(), 0.6, 0.08);

  Copter thrust(ardupilot(8));
  thrust.take_off();
  const double vz0 = thrust.v().z();
  thrust.fly(1.0, Copter::target(level, 1.1 * thrust.hover()));
  // 0.1 g up for 1 s, less the motors' lag: about 0.9 m/s faster upwards.
  EXPECT_NEAR(vz0 - thrust.v().z(), 0.1 * 9.81, 0.2);
}

TEST(SimulatedArduPilot, FromGroundIdleTheMotorsSpoolUpBeforeTheyLift) {
  // MOT_SPOOL_TIME (0.5 s): asked for 1.3 times the hover thrust straight from ground idle, the
  // largest thrust ramps from 0 and passes the weight only after hover x 0.5 s; a vehicle first
  // spooled up at an idle thrust lifts at once.
  for (const bool spooled : {false, true}) {
    SCOPED_TRACE(spooled);
    Copter a;
    ASSERT_EQ(a.command(a.mode(kArduCopterModeGuided)), kResultAccepted);
    ASSERT_EQ(a.command(arm_disarm(true)), kResultAccepted);
    const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
    if (spooled) a.fly(0.5, Copter::target(level, 0.2 * a.hover()));
    a.fly(0.9 * 0.5 * a.hover(), Copter::target(level, 1.3 * a.hover()));
    EXPECT_EQ(a.ap.session().on_ground(), !spooled);
    a.fly(0.5, Copter::target(level, 1.3 * a.hover()));
    EXPECT_FALSE(a.ap.session().on_ground());
  }
}

TEST(SimulatedArduPilot, ItsAngleBoostDividesTheThrustByTheTiltsCosine) {
  // Rolled 30 deg at the hover thrust: with ATC_ANGLE_BOOST ArduPilot sends hover / cos 30 to
  // the motors and the height holds while the vehicle accelerates sideways; without it the
  // vertical part is short by 1 - cos 30 of the weight and it sinks at about 1.3 m/s^2.
  const Eigen::Quaterniond rolled(Eigen::AngleAxisd(30.0 * kDegToRad, Vec3::UnitX()));
  for (bool boost : {true, false}) {
    SCOPED_TRACE(boost);
    SitlParams p = ardupilot(8);
    p.angle_boost = boost;
    Copter a(p);
    a.take_off();
    const double vz0 = a.v().z();
    a.fly(1.0, Copter::target(rolled, a.hover()));
    const double sink_mps = a.v().z() - vz0;  // down is +z
    EXPECT_GT(a.v().y(), 3.0);                // accelerating east (a right roll)
    if (boost)
      EXPECT_NEAR(sink_mps, 0.0, 0.15);
    else
      EXPECT_GT(sink_mps, 0.8);
  }
  EXPECT_NEAR(thrust_boost(Autopilot::kArduPilot, std::cos(30.0 * kDegToRad)),
              1.0 / std::cos(30.0 * kDegToRad), 1e-12);
  EXPECT_EQ(thrust_boost(Autopilot::kPx4, 0.5), 1.0);
  EXPECT_NEAR(thrust_boost(Autopilot::kArduPilot, 0.05), 0.5 / 0.1, 1e-12);  // faded near 90 deg
}

TEST(SimulatedArduPilot, TheAttitudeTargetTurnsByItsBodyRatesUntilTheNextMessage) {
  // One target, level with a yaw rate of 0.5 rad/s (type_mask 0), then nothing for 1.5 s (less
  // than GUID_TIMEOUT): input_quaternion turns the target by the rates every loop, so the
  // heading turns clockwise (seen from above, NED) by about 0.75 rad.
  Copter a;
  a.take_off();
  SetAttitudeTarget s = Copter::target(Eigen::Quaterniond::Identity(), a.hover(), 0);
  s.body_yaw_rate_radps = 0.5f;
  a.send(s);
  a.fly(1.5);
  const double psi = euler_from_rotation(a.ap.session().true_q_ib().toRotationMatrix()).yaw_rad;
  EXPECT_NEAR(psi, 0.75, 0.1);
  EXPECT_FALSE(a.saw("guided timeout"));
}

TEST(SimulatedArduPilot, AGuidedTimeoutLevelsAndHoldsTheHeightInGuided) {
  // GUID_TIMEOUT (3 s) without a target: level at the heading and a climb rate of 0; no mode
  // change, no failsafe (the vehicle drifts on at the speed it had).
  Copter a;
  a.take_off();
  const Eigen::Quaterniond rolled(Eigen::AngleAxisd(10.0 * kDegToRad, Vec3::UnitX()));
  a.fly(0.5, Copter::target(rolled, a.hover()));  // the angle boost keeps the height
  a.fly(2.9);
  EXPECT_FALSE(a.saw("guided timeout"));
  const double z = a.p().z();
  a.fly(1.6);
  EXPECT_TRUE(a.saw("guided timeout"));
  EXPECT_EQ(a.ap.mode(), FlightMode::kOffboard);
  EXPECT_TRUE(a.ap.armed());
  const EulerAngles e = euler_from_rotation(a.ap.session().true_q_ib().toRotationMatrix());
  EXPECT_NEAR(e.roll_rad, 0.0, 0.02);
  EXPECT_NEAR(a.p().z(), z, 0.3);
  EXPECT_GT(a.v().y(), 0.5);  // still drifting east: nothing brakes it
}

TEST(SimulatedArduPilot, IdleOnTheGroundDisarmsAfterDisarmDelayAndLandDisarmsOnceLanded) {
  Copter a;
  ASSERT_EQ(a.command(set_message_interval(ExtendedSysState::kId, 5.0)), kResultAccepted);
  ASSERT_EQ(a.command(a.mode(kArduCopterModeGuided)), kResultAccepted);
  ASSERT_EQ(a.command(arm_disarm(true)), kResultAccepted);
  a.fly(9.5);  // no target: GUIDED holds its position, on the ground the motors idle
  EXPECT_TRUE(a.ap.armed());
  a.fly(1.0);
  EXPECT_FALSE(a.ap.armed());  // DISARM_DELAY, 10 s
  EXPECT_TRUE(a.saw("idle on the ground"));
  // Armed again, a positive thrust takes off (no NAV_TAKEOFF in GUIDED's angle mode).
  a.take_off();
  a.fly(0.5, Copter::target(Eigen::Quaterniond::Identity(), a.hover()));
  ASSERT_TRUE(a.landed);
  EXPECT_EQ(a.landed->landed_state, LandedState::kInAir);
  EXPECT_LT(a.p().z(), -1.0);
  ASSERT_EQ(a.command(a.mode(kArduCopterModeLand)), kResultAccepted);
  a.fly(2.0);
  EXPECT_EQ(a.landed->landed_state, LandedState::kLanding);
  a.fly(8.0);  // down from about 2 m at LAND_SPEED 0.5 m/s, then a second to be sure
  EXPECT_TRUE(a.ap.session().on_ground());
  EXPECT_FALSE(a.ap.armed());
  EXPECT_TRUE(a.saw("landed: disarmed"));
  EXPECT_EQ(a.landed->landed_state, LandedState::kOnGround);
}

TEST(SimulatedArduPilot, VisionOnAnyClockIsPlacedByItsArrivalsAndOdometryOnlyInLocalFrd) {
  // ArduPilot's JitterCorrection maps a pose's stamp by the least offset of recent arrivals, so
  // a motion capture on the UNIX clock works without TIMESYNC; ODOMETRY is taken only in
  // LOCAL_FRD with child BODY_FRD. Fused, the estimate's 0.5 m bias goes.
  for (const bool odometry : {false, true}) {
    SCOPED_TRACE(odometry);
    SitlParams p = ardupilot();
    p.ev_ctrl = 3;
    p.estimate.initial_bias_m = Vec3(0.5, 0.0, 0.0);
    p.estimate.bias_correlation_s = 1e4;  // it would not leak away by itself
    Copter a(p);
    for (int i = 0; i < 300; ++i) {
      a.fly(0.01);
      const double stamp_s = 1.7e9 + a.ap.t_s() - 0.02;
      const Vec3 x = a.ap.mocap_measurement().x.head<3>();
      a.out.clear();
      if (odometry) {
        Odometry o;
        o.time_usec = static_cast<std::uint64_t>(stamp_s * 1e6);
        o.x_m = static_cast<float>(x.x()), o.y_m = static_cast<float>(x.y()),
        o.z_m = static_cast<float>(x.z());
        o.frame_id = i < 100 ? kFrameLocalNed : kFrameLocalFrd;  // LOCAL_NED: ignored
        o.child_frame_id = kFrameBodyFrd;
        a.ap.on_frame(a.wire.frame(pack(o)), a.out);
      } else {
        VisionSample v;
        v.time_usec = static_cast<std::uint64_t>(stamp_s * 1e6);
        v.p_ned_m = x;
        a.ap.on_frame(a.wire.frame(vision_estimate(Autopilot::kArduPilot, v)), a.out);
      }
    }
    EXPECT_EQ(a.ap.vision_ignored(), odometry ? 100u : 0u);
    EXPECT_EQ(a.ap.vision_fused(), odometry ? 200u : 300u);
    EXPECT_LT(a.ap.estimate_bias_m().norm(), 0.01);
  }
}

TEST(SimulatedArduPilot, AVisionPoseIsTakenAsVisoDelayOlderThanItsArrival) {
  // Poses 0.1 s old on arrival while the vehicle drifts east: ArduPilot places each at its
  // arrival less VISO_DELAY_MS, whatever its stamp says. Set to the latency, the estimate stays
  // on the truth; left at 10 ms it is pulled back by the speed times the 90 ms between.
  for (const double delay_s : {0.1, 0.01}) {
    SCOPED_TRACE(delay_s);
    SitlParams p = ardupilot();
    p.ev_ctrl = 3;
    p.vision_delay_s = delay_s;
    Copter a(p);
    a.take_off();
    const Eigen::Quaterniond rolled(Eigen::AngleAxisd(10.0 * kDegToRad, Vec3::UnitX()));
    a.fly(1.0, Copter::target(rolled, a.hover()));
    const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
    std::vector<std::pair<double, Vec3>> measured;
    for (int i = 0; i < 150; ++i) {
      a.fly(0.01, Copter::target(level, a.hover()));
      measured.emplace_back(a.ap.t_s(), a.ap.mocap_measurement().x.head<3>());
      if (measured.size() <= 10) continue;
      const auto& [t_capture, x] = measured[measured.size() - 11];  // 0.1 s ago
      VisionSample v;
      v.time_usec = static_cast<std::uint64_t>((1.7e9 + t_capture) * 1e6);
      v.p_ned_m = x;
      a.out.clear();
      a.ap.on_frame(a.wire.frame(vision_estimate(Autopilot::kArduPilot, v)), a.out);
    }
    const double v_east = a.v().y();
    ASSERT_GT(v_east, 1.0);
    const double expected = -v_east * (0.1 - delay_s);
    EXPECT_NEAR(a.ap.estimate_bias_m().y(), expected, 0.02);
  }
}

}  // namespace
}  // namespace flatflight::sitl
