#include "flatflight/sitl/simulated_autopilot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <optional>

#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "support/mavlink_wire.h"

namespace flatflight::sitl {
namespace {

using namespace bridge;

struct Vehicle {
  explicit Vehicle(std::vector<std::string> overrides = {}) : c(config(std::move(overrides))) {}
  static io::Config config(std::vector<std::string> o) {
    o.insert(o.begin(), "scenario=ideal");
    return flight::parse_config("", o);
  }
  io::Config c;
  SimulatedAutopilot ap{c.vehicle, c.scenario, c.simulation, SitlParams{}};
  std::vector<Payload> out;
  // A command as a frame from the offboard side; the autopilot's ACK result.
  std::uint8_t command(const CommandLong& cmd) {
    out.clear();
    ap.on_frame(frame(pack(cmd)), out);
    for (const Payload& p : out)
      if (p.message_id == CommandAck::kId) return p.bytes[2];  // result after the command id
    ADD_FAILURE() << "no COMMAND_ACK";
    return 255;
  }
  MavlinkFrame frame(const Payload& p) { return wire.frame(p); }
  void setpoint(double throttle) {
    SetAttitudeTarget s;
    s.thrust = static_cast<float>(throttle);
    s.type_mask = kIgnoreRollRate | kIgnorePitchRate;
    send(s);
  }
  void send(const SetAttitudeTarget& s) {
    out.clear();
    ap.on_frame(frame(pack(s)), out);
  }
  void fly(double seconds, double throttle = -1.0) {
    const double end = ap.t_s() + seconds;
    while (ap.t_s() < end && !ap.done()) {
      if (throttle >= 0.0) setpoint(throttle);
      out.clear();
      ap.step(out);
    }
  }
  /// Offboard, armed, and 2 m up at the hover throttle.
  void take_off() {
    fly(0.6, 0.0);
    ASSERT_EQ(command(set_mode(Autopilot::kPx4, FlightMode::kOffboard)), kResultAccepted);
    ASSERT_EQ(command(arm_disarm(true)), kResultAccepted);
    fly(1.2, 1.3 * hover());
    fly(0.5, hover());
    ASSERT_FALSE(ap.session().on_ground());
  }
  double hover() const {
    return c.vehicle.body.mass_kg * c.vehicle.body.gravity_mps2 / c.vehicle.airframe.max_thrust_N();
  }
  flatflight::testing::MavlinkWire wire{245, 191};
};

TEST(SimulatedAutopilot, OffboardIsRefusedUntilSetpointsHaveStreamed) {
  Vehicle v;
  v.fly(0.1);
  EXPECT_EQ(v.command(set_mode(Autopilot::kPx4, FlightMode::kOffboard)),
            kResultTemporarilyRejected);
  EXPECT_EQ(v.ap.mode(), FlightMode::kHold);
  v.fly(0.2, 0.0);  // streaming, but not yet for stream_required_s = 0.5 s
  EXPECT_EQ(v.command(set_mode(Autopilot::kPx4, FlightMode::kOffboard)),
            kResultTemporarilyRejected);
  v.fly(0.4, 0.0);
  EXPECT_EQ(v.command(set_mode(Autopilot::kPx4, FlightMode::kOffboard)), kResultAccepted);
  EXPECT_EQ(v.ap.mode(), FlightMode::kOffboard);
  // Unknown commands and modes are answered, not ignored.
  CommandLong odd;
  odd.command = 12345;
  EXPECT_EQ(v.command(odd), kResultUnsupported);
}

TEST(SimulatedAutopilot, CommandParametersThatAreNotWholeNumbersInRangeAreDenied) {
  // NaN, infinity, fractions, negatives and values past the field's range in the parameters
  // that stand for integers (mode numbers, the force-disarm magic, a message id): denied, with
  // nothing changed (converting them to an integer would be undefined behaviour).
  Vehicle v;
  v.fly(0.1);
  const float bad[] = {std::nanf(""), INFINITY, -INFINITY, -1.0f, 2.5f, 1e30f, 256.0f};
  for (float b : bad) {
    for (int k = 0; k < 3; ++k) {
      CommandLong m = set_mode(Autopilot::kPx4, FlightMode::kLand);
      m.param[k] = b;
      EXPECT_EQ(v.command(m), kResultDenied) << "param " << k + 1 << " = " << b;
      EXPECT_EQ(v.ap.mode(), FlightMode::kHold);
    }
    if (b == 256.0f) continue;  // a message id that may exist
    CommandLong interval = set_message_interval(LocalPositionNed::kId, 1.0);
    interval.param[0] = b;
    EXPECT_EQ(v.command(interval), kResultDenied) << b;
  }
  // The same commands with whole numbers still work.
  EXPECT_EQ(v.command(set_mode(Autopilot::kPx4, FlightMode::kLand)), kResultAccepted);
  EXPECT_EQ(v.command(set_message_interval(LocalPositionNed::kId, 1.0)), kResultAccepted);
}

// PX4's land detector: an armed vehicle is landed only while its thrust is low; at a hover
// thrust on the ground it reads in air before it has moved (PX4 SITL did so, and offboard took
// the ground for the air: issue 21, 3 take-offs of 5 failed).
LandedState landed_state_sent(Vehicle& v, double seconds, double throttle) {
  LandedState last = LandedState::kUndefined;
  const double end = v.ap.t_s() + seconds;
  while (v.ap.t_s() < end) {
    v.setpoint(throttle);
    v.out.clear();
    v.ap.step(v.out);
    for (const Payload& p : v.out)
      if (p.message_id == ExtendedSysState::kId)
        last = unpack<ExtendedSysState>(v.frame(p))->landed_state;
  }
  return last;
}

TEST(SimulatedAutopilot, ItsLandDetectorReadsAHoverThrustOnTheGroundAsInAirAsPx4s) {
  Vehicle v;
  EXPECT_EQ(landed_state_sent(v, 0.6, 0.0), LandedState::kOnGround);
  ASSERT_EQ(v.command(set_mode(Autopilot::kPx4, FlightMode::kOffboard)), kResultAccepted);
  ASSERT_EQ(v.command(arm_disarm(true)), kResultAccepted);
  EXPECT_EQ(landed_state_sent(v, 0.5, 0.2 * v.hover()), LandedState::kOnGround);  // idle
  EXPECT_EQ(landed_state_sent(v, 0.5, 0.95 * v.hover()), LandedState::kInAir);
  EXPECT_TRUE(v.ap.session().on_ground());  // still standing
}

TEST(SimulatedAutopilot, ThrottleLiftsOnlyAnArmedVehicleAndASetpointTimeoutFailsSafe) {
  Vehicle v;
  v.fly(0.6, 0.0);
  ASSERT_EQ(v.command(set_mode(Autopilot::kPx4, FlightMode::kOffboard)), kResultAccepted);
  // Linear thrust curve: the hover throttle is the weight over the largest thrust.
  const double hover = v.c.vehicle.body.mass_kg * v.c.vehicle.body.gravity_mps2 /
                       v.c.vehicle.airframe.max_thrust_N();
  v.fly(1.0, 1.3 * hover);  // disarmed: it stays on the ground
  EXPECT_TRUE(v.ap.session().on_ground());
  ASSERT_EQ(v.command(arm_disarm(true)), kResultAccepted);
  v.fly(1.0, 1.3 * hover);  // up is -down: about 0.3 g for 1 s, 1.5 m
  EXPECT_LT(v.ap.session().true_p_ned_m().z(), -0.5);
  EXPECT_EQ(v.command(arm_disarm(false)), kResultDenied);  // not in the air
  // The stream stops: after setpoint_timeout_s (1 s) it holds where it was.
  v.fly(0.9);
  EXPECT_EQ(v.ap.mode(), FlightMode::kOffboard);
  v.fly(0.2);
  EXPECT_EQ(v.ap.mode(), FlightMode::kHold);
  const Vec3 p = v.ap.session().true_p_ned_m();
  v.fly(5.0);
  EXPECT_LT((v.ap.session().true_p_ned_m() - p).norm(), 1.5);  // braked from 3 m/s up
  EXPECT_TRUE(v.ap.armed());
  EXPECT_LT(v.ap.session().true_p_ned_m().z(), -0.5);
}

TEST(SimulatedAutopilot, Px4sYawRateIsAboutWorldDownAndFlownAsBodyRates) {
  // Rolled 30 deg right, psi' = 1 rad/s about world down: in the body frame that rate is
  // R^T e_z = (0, sin 30, cos 30) (PX4 turns yaw_sp_move_rate into body rates this way).
  Vehicle v;
  ASSERT_EQ(v.command(set_message_interval(AttitudeTargetReport::kId, 500.0)), kResultAccepted);
  SetAttitudeTarget s;
  const double roll = 30.0 * kDegToRad;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(roll, Vec3::UnitX()));
  s.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), 0.0f, 0.0f};
  s.body_yaw_rate_radps = 1.0f;
  s.thrust = 0.5f;
  s.type_mask = kIgnoreRollRate | kIgnorePitchRate;
  v.out.clear();
  v.ap.on_frame(v.frame(pack(s)), v.out);
  v.out.clear();
  v.ap.step(v.out);
  std::optional<AttitudeTargetReport> r;
  for (const Payload& p : v.out)
    if (p.message_id == AttitudeTargetReport::kId) r = unpack<AttitudeTargetReport>(v.frame(p));
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->body_roll_rate_radps, 0.0, 1e-6);
  EXPECT_NEAR(r->body_pitch_rate_radps, std::sin(roll), 1e-6);
  EXPECT_NEAR(r->body_yaw_rate_radps, std::cos(roll), 1e-6);
}

// Read in PX4's mavlink_receiver.cpp, commander's control_mode.cpp and mc_att_control: a
// SET_ATTITUDE_TARGET with both the attitude and the body rates (type_mask 0) publishes both,
// but the attitude makes the offboard mode an attitude mode, whose attitude loop writes the rate
// setpoint at every estimate: the roll and pitch rates are not a feed-forward there. Only with
// the attitude ignored (0x80) are the body rates flown. The double had flown all three as a
// feed-forward, and the link's attitude_rates flights were 16x better on it than PX4 allows.
TEST(SimulatedAutopilot, Px4FliesTheAttitudeNotTheBodyRatesWhenGivenBoth) {
  for (const std::uint8_t mask : {std::uint8_t{0}, std::uint8_t{kIgnoreAttitude}}) {
    SCOPED_TRACE(int{mask});
    Vehicle v({"vehicle.attitude.type=quaternion"});
    v.take_off();
    SetAttitudeTarget s;  // level, and a roll rate of 3 rad/s
    s.thrust = static_cast<float>(v.hover());
    s.body_roll_rate_radps = 3.0f;
    s.type_mask = mask;
    const double end = v.ap.t_s() + 0.3;
    double largest_roll = 0.0;
    while (v.ap.t_s() < end) {
      if (std::fmod(v.ap.t_s() + 1e-9, 0.01) < 0.002) v.send(s);  // at 100 Hz
      v.out.clear();
      v.ap.step(v.out);
      const EulerAngles e = euler_from_rotation(v.ap.session().true_q_ib().toRotationMatrix());
      largest_roll = std::max(largest_roll, std::abs(e.roll_rad));
    }
    std::cout << "largest roll " << largest_roll / kDegToRad << " deg\n";
    if (mask == 0)
      EXPECT_LT(largest_roll, 7.0 * kDegToRad);  // held level but for each setpoint's one tick
    else
      EXPECT_GT(largest_roll, 30.0 * kDegToRad);  // 3 rad/s for 0.3 s, after the rate loop's lag
  }
}

// Read in PX4's EKF2 (PublishOdometry) and the ODOMETRY stream: time_usec is the IMU sample's
// time and the state is the output predictor's at that sample, published a few ms later. The
// double had put the state at publication under the sample's older stamp, so a client on its
// clock flew the reference odometry_age_s late (at 12 m/s, 5 cm behind).
TEST(SimulatedAutopilot, OdometryIsTheStateOfItsStamp) {
  Vehicle v;
  ASSERT_EQ(v.command(set_message_interval(Odometry::kId, 500.0)), kResultAccepted);
  v.take_off();
  SetAttitudeTarget s;  // tilted 20 deg: accelerating north
  const Eigen::Quaterniond q(Eigen::AngleAxisd(-20.0 * kDegToRad, Vec3::UnitY()));
  s.q = {static_cast<float>(q.w()), 0.0f, static_cast<float>(q.y()), 0.0f};
  s.thrust = static_cast<float>(v.hover() / std::cos(20.0 * kDegToRad));
  s.type_mask = kIgnoreRollRate | kIgnorePitchRate | kIgnoreYawRate;
  std::map<std::uint64_t, Vec3> truth;  // the true position at each tick, by its time in us
  std::vector<Odometry> odometry;
  std::vector<std::uint64_t> published_us;
  for (int i = 0; i < 500; ++i) {
    v.send(s);
    const auto now_us = static_cast<std::uint64_t>(std::llround(v.ap.t_s() * 1e6));
    truth[now_us] = v.ap.session().true_p_ned_m();
    v.out.clear();
    v.ap.step(v.out);
    for (const Payload& p : v.out)
      if (p.message_id == Odometry::kId) {
        odometry.push_back(*unpack<Odometry>(v.frame(p)));
        published_us.push_back(now_us);
      }
  }
  ASSERT_GT(odometry.size(), 400u);
  double worst = 0.0;
  for (const Odometry& o : odometry) {
    if (o.time_usec < truth.begin()->first) continue;  // sampled before the record began
    const auto it = truth.find(o.time_usec);
    ASSERT_NE(it, truth.end()) << o.time_usec;  // stamped at a tick the state was taken at
    worst = std::max(worst, (Vec3(o.x_m, o.y_m, o.z_m) - it->second).norm());
  }
  EXPECT_LT(worst, 1e-4);  // floats of a few metres
  // Published odometry_age_s (4 ms, 2 ticks) after its sample, while moving (a state of the
  // publication under that stamp would be v x 4 ms off).
  for (std::size_t i = 0; i < odometry.size(); ++i)
    EXPECT_EQ(published_us[i] - odometry[i].time_usec, 4000u);
  EXPECT_GT(v.ap.session().true_v_ned_mps().x(), 2.0);
}

// Finding 7 of issue 21: PX4 streams its "onboard" mode's telemetry unasked; a double that
// streamed only what was asked hid the client's mixing of two state sources.
TEST(SimulatedAutopilot, StreamsPx4sOnboardTelemetryFromBootAndChangesRatesWhenAsked) {
  Vehicle v;
  std::map<std::uint32_t, std::size_t> n;
  std::vector<Odometry> odometry;
  std::vector<LocalPositionNed> local;
  const auto count = [&](double seconds) {
    n.clear();
    odometry.clear();
    local.clear();
    const double end = v.ap.t_s() + seconds;
    while (v.ap.t_s() < end - 1e-9 && !v.ap.done()) {
      v.out.clear();
      v.ap.step(v.out);
      for (const Payload& p : v.out) {
        ++n[p.message_id];
        const bridge::MavlinkFrame f = v.wire.frame(p);
        if (auto o = unpack<Odometry>(f)) odometry.push_back(*o);
        if (auto l = unpack<LocalPositionNed>(f)) local.push_back(*l);
      }
    }
  };
  count(2.0);
  EXPECT_EQ(n[Heartbeat::kId], 2u);
  EXPECT_EQ(n[Odometry::kId], 60u);  // 30 Hz
  EXPECT_EQ(n[LocalPositionNed::kId], 60u);
  EXPECT_EQ(n[AttitudeQuaternion::kId], 100u);  // 50 Hz
  EXPECT_EQ(n[Attitude::kId], 200u);            // 100 Hz
  EXPECT_EQ(n[ExtendedSysState::kId], 10u);     // 5 Hz
  EXPECT_EQ(n[Timesync::kId], 20u);             // 10 Hz requests
  // EKF2's odometry: velocity in NED, stamped with the sample time (us), older than the
  // publication time LOCAL_POSITION_NED carries (ms).
  ASSERT_FALSE(odometry.empty());
  EXPECT_EQ(odometry.back().child_frame_id, 1);
  EXPECT_EQ(odometry.back().frame_id, 1);
  ASSERT_EQ(odometry.size(), local.size());
  for (std::size_t i = 1; i < local.size(); ++i)  // (at t = 0 both are 0)
    EXPECT_LT(static_cast<double>(odometry[i].time_usec) * 1e-6, local[i].time_boot_ms * 1e-3) << i;
  ASSERT_EQ(v.command(set_message_interval(Odometry::kId, 100.0)), kResultAccepted);
  ASSERT_EQ(v.command(set_message_interval(LocalPositionNed::kId, -1.0)), kResultAccepted);
  count(2.0);
  EXPECT_EQ(n[Odometry::kId], 200u);
  EXPECT_EQ(n[LocalPositionNed::kId], 0u);
  CommandLong restore = set_message_interval(LocalPositionNed::kId, 1.0);
  restore.param[1] = 0.0f;  // 0: the default rate
  ASSERT_EQ(v.command(restore), kResultAccepted);
  count(2.0);
  EXPECT_EQ(n[LocalPositionNed::kId], 60u);  // its default again
  EXPECT_EQ(v.command(set_message_interval(999, 50.0)), kResultUnsupported);
}

// The land detector: on the ground at boot and after landing, in the air in between.
TEST(SimulatedAutopilot, ReportsTheLandedStateAsPx4sLandDetector) {
  Vehicle v;
  const auto landed = [&] {
    std::optional<LandedState> last;
    for (int i = 0; i < 200 && !last; ++i) {
      v.out.clear();
      v.ap.step(v.out);
      for (const Payload& p : v.out)
        if (auto e = unpack<ExtendedSysState>(v.wire.frame(p))) last = e->landed_state;
    }
    return last;
  };
  EXPECT_EQ(landed(), LandedState::kOnGround);
  v.fly(0.6, 0.7);
  ASSERT_EQ(v.command(set_mode(Autopilot::kPx4, FlightMode::kOffboard)), kResultAccepted);
  ASSERT_EQ(v.command(arm_disarm(true)), kResultAccepted);
  v.fly(1.0, 0.7);  // 0.7 of the largest thrust: up
  ASSERT_LT(v.ap.session().true_p_ned_m().z(), -0.1);
  EXPECT_EQ(landed(), LandedState::kInAir);
}

}  // namespace
}  // namespace flatflight::sitl

namespace flatflight::sitl {
namespace {

// PX4's EKF2 on SIH's GPS reported a velocity 0.30 m/s rms away from the rate of its own
// position (0.08 down), correlated over about 4 s: a controller differencing or trusting both
// sees them disagree. `--estimate gps` must show the same on a vehicle standing still, and the
// exact estimate none of it.
std::vector<bridge::LocalPositionNed> standing(const SitlParams& sp, double seconds) {
  const io::Config c = flight::parse_config(
      "", {"scenario=ideal", "simulation.duration_s=" + std::to_string(seconds + 1.0)});
  SimulatedAutopilot ap(c.vehicle, c.scenario, c.simulation, sp);
  flatflight::testing::MavlinkWire wire{245, 191};
  std::vector<bridge::LocalPositionNed> states;
  std::vector<bridge::Payload> out;
  while (ap.t_s() < seconds && !ap.done()) {
    out.clear();
    ap.step(out);
    for (const bridge::Payload& p : out)
      if (auto l = bridge::unpack<bridge::LocalPositionNed>(wire.frame(p))) states.push_back(*l);
  }
  return states;
}

// rms over the axes' 1 s windows of (mean reported velocity - position change per second).
Vec3 velocity_against_position(const std::vector<bridge::LocalPositionNed>& s) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (std::size_t i = 0, j = 0; i < s.size(); i = j) {
    Vec3 v = Vec3::Zero();
    for (j = i; j < s.size() && s[j].time_boot_ms < s[i].time_boot_ms + 1000; ++j)
      v += Vec3(s[j].vx_mps, s[j].vy_mps, s[j].vz_mps);
    if (j >= s.size()) break;
    const double dt = (s[j].time_boot_ms - s[i].time_boot_ms) * 1e-3;
    const Vec3 dp(s[j].x_m - s[i].x_m, s[j].y_m - s[i].y_m, s[j].z_m - s[i].z_m);
    sum += (v / double(j - i) - dp / dt).cwiseAbs2();
    ++n;
  }
  return (sum / n).cwiseSqrt();
}

TEST(SimulatedAutopilot, ItsGpsEstimatesVelocityDisagreesWithItsPositionAsPx4s) {
  SitlParams gps;
  gps.estimate = EstimateDrift::px4_gps(5);
  const Vec3 e = velocity_against_position(standing(gps, 300.0));
  const Vec3 exact = velocity_against_position(standing(SitlParams{}, 30.0));
  std::cout << "reported velocity against the position's rate, 1 s windows: gps " << e.transpose()
            << " m/s rms, exact " << exact.transpose() << "\n";
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(e(i), 0.2);
    EXPECT_LT(e(i), 0.4);
  }
  EXPECT_GT(e(2), 0.04);
  EXPECT_LT(e(2), 0.12);
  EXPECT_LT(exact.maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace flatflight::sitl

namespace flatflight::sitl {
namespace {

TEST(SimulatedAutopilot, TimesyncIsAnsweredWithTheSteadyClockWhenTheSimulationLags) {
  // A flight controller's clock runs on under load; the simulation, 2 s behind its schedule,
  // answers with the time it stands for (else the peer maps its clock onto the stall and takes
  // later states for states from the future), never with less than its own time.
  Vehicle v;
  v.fly(1.0);
  const auto answer = [&](double steady_s) {
    v.ap.set_steady_clock_s(steady_s);
    bridge::Timesync request;
    request.ts1_ns = 123;
    v.out.clear();
    v.ap.on_frame(v.frame(pack(request)), v.out);
    for (const Payload& p : v.out)
      if (auto t = unpack<Timesync>(v.frame(p))) return static_cast<double>(t->tc1_ns) * 1e-9;
    ADD_FAILURE() << "no answer";
    return 0.0;
  };
  EXPECT_NEAR(answer(3.0), 3.0, 1e-9);
  EXPECT_NEAR(answer(0.0), v.ap.t_s(), 1e-9);  // lockstep: the simulated time
}

}  // namespace
}  // namespace flatflight::sitl
