// The offboard client against the simulated autopilot in one process, in lockstep (frames
// framed and parsed as on the wire, no sockets): deterministic, fast, every phase reachable.

#include "flatflight/offboard/offboard_client.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <set>

#include "flatflight/core/rotation.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "flatflight/offboard/mission.h"
#include "flatflight/offboard/telemetry.h"
#include "flatflight/sitl/simulated_autopilot.h"
#include "support/mavlink_wire.h"
#include "support/source_file.h"

namespace flatflight::offboard {
namespace {

using bridge::FlightMode;

using Wire = flatflight::testing::MavlinkWire;

struct Rig {
  io::Config config;
  std::unique_ptr<Trajectory> trajectory;
  std::unique_ptr<sitl::SimulatedAutopilot> autopilot;
  std::unique_ptr<OffboardClient> client;
  Wire to_client{1, 1}, to_autopilot{245, 191};
  std::vector<std::string> events;
  std::vector<std::pair<double, Vec3>> truth;  // (autopilot clock, true position) per tick
  /// Frames from the client the link loses (none unless set).
  std::function<bool(const bridge::MavlinkFrame&)> lose_to_autopilot;
  /// The autopilot's seconds per second of the client's clock (a simulator faster than real
  /// time: 2).
  double vehicle_clock_rate = 1.0;
  /// Motion capture for the client (link.mocap.source set): every mocap_every ticks, the
  /// sitl's measurement in mocap_frame, stamped on a lab's UNIX clock.
  int mocap_every = 0;
  bridge::WorldFrame mocap_frame = bridge::WorldFrame::kZUp;
  static constexpr double kMocapEpoch_s = 1.7e9;
  // The sitl's (simulated) time doubles as the client's wall clock: lockstep.
  explicit Rig(const std::vector<std::string>& overrides, bool arm = true,
               const sitl::SitlParams& sp = {}, const std::string& yaml = "") {
    config = flight::parse_config(yaml, overrides);
    trajectory = io::make_trajectory(config.trajectory);
    sim::SimulationParams simulation = config.simulation;
    simulation.duration_s = 300.0;  // the autopilot runs beyond the mission
    autopilot =
        std::make_unique<sitl::SimulatedAutopilot>(config.vehicle, config.scenario, simulation, sp);
    const io::Config& c = config;
    client = std::make_unique<OffboardClient>(
        c.link, c.vehicle.controller_view(c.scenario.mismatch),
        [&c](const Trajectory& t) { return flight::make_controller(c, t); }, *trajectory,
        c.simulation.duration_s, arm);
  }
  // Runs until the client finishes or max_s of simulated time; true when it finished.
  bool run(double max_s, const std::function<void()>& each_tick = {}) {
    std::vector<bridge::Payload> a, b;
    while (!client->finished() && autopilot->t_s() < max_s && !autopilot->done()) {
      truth.emplace_back(autopilot->t_s(), autopilot->session().true_p_ned_m());
      const auto deliver = [&] {
        for (const auto& f : to_autopilot.carry(b))
          if (!lose_to_autopilot || !lose_to_autopilot(f)) autopilot->on_frame(f, a);
      };
      client->on_tick(autopilot->t_s() / vehicle_clock_rate, b);
      deliver();
      if (mocap_every > 0 && ticks_++ % mocap_every == 0) {
        const bridge::FrameAdapter f = bridge::frame_adapter(mocap_frame);
        const sim::Measurement m = autopilot->mocap_measurement();
        mocap::StampedPose pose;
        pose.time_s = kMocapEpoch_s + autopilot->t_s();
        pose.pose.position = bridge::position_world_m(f, m.x.head<3>());
        pose.pose.q_world_body =
            bridge::q_world_body(f, Eigen::Quaterniond(rotation_ib(m.attitude)));
        client->on_mocap(pose, autopilot->t_s() / vehicle_clock_rate, b);
        deliver();
      }
      autopilot->step(a);
      for (const auto& f : to_client.carry(a))
        client->on_frame(f, autopilot->t_s() / vehicle_clock_rate, b);
      deliver();
      for (auto& e : autopilot->events()) events.push_back(e.text);
      autopilot->events().clear();
      if (each_tick) each_tick();
    }
    return client->finished();
  }
  long ticks_ = 0;
  /// The mission's clock's offset from the autopilot's (the motion capture's epoch with it).
  double mission_clock_offset_s() const { return mocap_every > 0 ? kMocapEpoch_s : 0.0; }
  /// The true position at a time of the autopilot's clock (linear between ticks).
  Vec3 true_p_at(double t_s) const {
    auto it = std::lower_bound(truth.begin(), truth.end(), t_s,
                               [](const auto& e, double t) { return e.first < t; });
    if (it == truth.begin()) return it->second;
    if (it == truth.end()) return truth.back().second;
    const auto& [t1, p1] = *it;
    const auto& [t0, p0] = *(it - 1);
    return p0 + (p1 - p0) * ((t_s - t0) / (t1 - t0));
  }
  /// The true state against the client's reference over the trajectory (past settle_s), as
  /// the e2e test and `fly` count it: each log row's reference against the truth at the time
  /// of the state it was computed from (the row's time on the autopilot's clock).
  struct Errors {
    double rms_m = 0.0, max_m = 0.0;
    std::size_t n = 0;
  };
  // Over the metrics' window (simulation.metrics_start_s, metrics_end_s) of the trajectory.
  Errors trajectory_errors(double settle_s,
                           double end_s = std::numeric_limits<double>::quiet_NaN()) const {
    Errors e;
    const Mission* m = client->mission();
    if (!m) return e;
    const double end =
        std::isnan(end_s) ? m->trajectory_end_s() : m->trajectory_start_s() + end_s + 1e-9;
    double sum = 0.0;
    for (const LogRow& r : client->log()) {
      if (r.t_s < m->trajectory_start_s() + settle_s || r.t_s > end) continue;
      const double d =
          (true_p_at(r.t_s + client->vehicle_t0_s() - mission_clock_offset_s()) - r.x_ref.head<3>())
              .norm();
      sum += d * d;
      e.max_m = std::max(e.max_m, d);
      ++e.n;
    }
    if (e.n > 0) e.rms_m = std::sqrt(sum / static_cast<double>(e.n));
    return e;
  }
  bool saw(const std::string& text) const {
    for (const auto& e : events)
      if (e.find(text) != std::string::npos) return true;
    return false;
  }
};

TEST(OffboardClient, FliesThePapersEightOnTheSimulatedAutopilotAndHandsOverToHold) {
  Rig rig({});
  ASSERT_TRUE(rig.run(80.0));
  EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  EXPECT_EQ(rig.autopilot->mode(), FlightMode::kHold);
  EXPECT_TRUE(rig.autopilot->armed());
  const Rig::Errors err = rig.trajectory_errors(rig.config.simulation.metrics_start_s);
  std::cout << "lockstep: rms " << err.rms_m << " m, max " << err.max_m << " m over " << err.n
            << "\n";
  // Measured 0.0126 m rms, 0.0234 m max, within fly's bounds (1.3 x 0.0173 / 0.0280). Before
  // the truth was taken at the time of the state each reference is for, and the odometry held
  // the state of its stamp, 0.0117 / 0.0216: the truth one tick after, and a state 4 ms newer
  // than its stamp, hid the 4 ms the state is old.
  EXPECT_EQ(err.n, 2500u);  // 25 s at 100 Hz
  EXPECT_LT(err.rms_m, 1.3 * 0.0126);
  EXPECT_LT(err.max_m, 1.3 * 0.0234);
  // The order PX4 needs: setpoints before the mode, the mode before arming.
  const auto at = [&](const std::string& s) {
    return std::find_if(rig.events.begin(), rig.events.end(),
                        [&](const std::string& e) { return e.find(s) != std::string::npos; });
  };
  EXPECT_LT(at("mode offboard"), at("armed"));
  EXPECT_FALSE(rig.saw("refused"));
  EXPECT_FALSE(rig.saw("failsafe"));
  const ClientStats& st = rig.client->stats();
  EXPECT_EQ(st.throttle_invalid, 0u);
  EXPECT_GT(st.timesync_replies, 30u);
}

// TIMESYNC maps the vehicle's clock to ours: each state's age on arrival, which the vehicle's
// stamps alone cannot show, follows the estimator's output delay the autopilot has (PX4's EKF2
// publishes a sample some ms old; here odometry_age_s).
TEST(OffboardClient, TimesyncShowsHowOldEachStateIsWhenItArrives) {
  std::vector<double> mean, max;
  for (const auto& [age, rate] : {std::pair{0.004, 1.0}, {0.030, 1.0}, {0.030, 2.0}}) {
    sitl::SitlParams sp;
    sp.odometry_age_s = age;
    Rig rig({"simulation.duration_s=5"}, true, sp);
    rig.vehicle_clock_rate = rate;
    // The autopilot booted 30 s before offboard starts: the two clocks differ by that much.
    std::vector<bridge::Payload> unheard;
    while (rig.autopilot->t_s() < 30.0) rig.autopilot->step(unheard), unheard.clear();
    ASSERT_TRUE(rig.run(80.0));
    const ClientStats& st = rig.client->stats();
    EXPECT_NEAR(st.clock_rate, rate, 1e-6);
    if (rate == 1.0) {
      EXPECT_NEAR(st.clock_offset_s, 30.0, 0.002);  // the autopilot's head start
    }
    ASSERT_GT(st.aged_states, 500u);
    mean.push_back(st.state_age_mean_s);
    max.push_back(st.state_age_max_s);
    std::cout << "odometry_age_s " << age << ", clock rate " << rate << ", offset "
              << st.clock_offset_s << " s: state age mean " << st.state_age_mean_s << " s, max "
              << st.state_age_max_s << " s over " << st.aged_states << "\n";
  }
  // Measured 0.005 and 0.031 s (mean and max alike): the estimator's age and 1 ms of the
  // lockstep's link (the offset is taken at the middle of a 10 ms round trip it carries one way
  // in a tick); with the offset added rather than taken off, 60 s off.
  EXPECT_NEAR(mean[1] - mean[0], 0.026, 0.001);
  EXPECT_GT(mean[0], 0.004);
  EXPECT_LT(mean[0], 0.0065);
  EXPECT_LT(max[1], 0.0325);
  // The vehicle's clock twice as fast as ours: the same age, half as long in our clock.
  EXPECT_NEAR(mean[2], mean[1] / 2.0, 0.001);
}

// A TIMESYNC reply from a clock that jumped (a rebooted autopilot, a forged reply) cannot bend
// the mapping: it starts again from there; a slow one is not used; the ages stay the sitl's.
TEST(OffboardClient, ATimesyncReplyFromAJumpedClockStartsTheMappingAgain) {
  Rig rig({"simulation.duration_s=5"});
  int forged = 0;
  const auto inject = [&](double sent_ago_s, double vehicle_s) {
    bridge::Timesync reply;
    reply.ts1_ns = static_cast<std::int64_t>((rig.autopilot->t_s() - sent_ago_s) * 1e9);
    reply.tc1_ns = static_cast<std::int64_t>(vehicle_s * 1e9);
    Outbox in{pack(reply)}, out;
    for (const auto& f : rig.to_client.carry(in))
      rig.client->on_frame(f, rig.autopilot->t_s(), out);
    ++forged;
  };
  std::size_t replies = 0;
  ASSERT_TRUE(rig.run(80.0, [&] {
    const double t = rig.autopilot->t_s();
    const bool replied = rig.client->stats().timesync_replies != replies;
    replies = rig.client->stats().timesync_replies;
    // An answer to a request of 1 ms ago, from a clock 1000 s ahead.
    if (forged == 0 && t >= 5.0) inject(0.001, t + 1000.0);
    // Just after a true reply (so that the states of the next second would be aged by it), a
    // true answer that took 200 ms (the vehicle's clock read as the request left): its middle
    // would place the clock 100 ms off.
    if (forged == 1 && t >= 9.0 && replied) inject(0.2, t - 0.2);
  }));
  ASSERT_EQ(forged, 2);
  const ClientStats& st = rig.client->stats();
  EXPECT_GE(st.clock_resyncs, 1u);
  EXPECT_NEAR(st.clock_rate, 1.0, 1e-6);
  EXPECT_NEAR(st.clock_offset_s, 0.0, 0.01);  // the true replies after it map the clocks again
  EXPECT_GT(st.state_age_max_s, 0.0);
  EXPECT_LT(st.state_age_max_s, 0.0065);  // as without it (the test above: 5 ms)
  EXPECT_GT(st.state_age_mean_s, 0.004);
}

// Issue 22: a user's course at race speed through offboard + the simulated PX4 within 1.5 x of
// the same configuration flown by `fly`. config/racer_course.yaml: 12 m/s, scenario fast,
// estimating the drag, the rates interface. Measured over the path whole (the metrics' window):
// fly 0.0047 m rms / 0.0126 max, the link 0.0047 / 0.0113 (from a quarter of the flight to its
// end, hover included, 0.0038 / 0.0090 and 0.0044 / 0.0113; before: 0.35 m, the observer's
// 20 rad/s had no margin for the link's 4 ms more delay; attitude_rates, which PX4 flies without
// the roll and pitch rates, 0.40 m).
TEST(OffboardClient, AUsersCourseAtRaceSpeedFliesOverTheLinkAsInOneProcess) {
  const std::string course = flatflight::testing::source_file("config/racer_course.yaml");
  ASSERT_FALSE(course.empty());
  Rig rig({}, true, {}, course);
  ASSERT_TRUE(rig.run(60.0));
  EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  const double settle = rig.config.simulation.metrics_start_s;
  const Rig::Errors link = rig.trajectory_errors(settle, rig.config.simulation.metrics_end_s);
  const FlightSummary fly = flight::fly(flight::parse_config(course, {})).summary;
  std::cout << "race: link rms " << link.rms_m << " max " << link.max_m << ", fly rms "
            << fly.rms_error_m.norm3d << " max " << fly.max_abs_error_m.norm3d << "\n";
  EXPECT_GT(link.n, 900u);
  EXPECT_LE(link.rms_m, 1.5 * fly.rms_error_m.norm3d);  // the bound
  EXPECT_LE(link.rms_m, 1.3 * 0.0047);
  EXPECT_LE(link.max_m, 1.3 * 0.0113);
  EXPECT_LE(fly.rms_error_m.norm3d, 1.3 * 0.0047);
  EXPECT_EQ(rig.client->stats().throttle_invalid, 0u);
}

// The suite's figure eight at 11.2 m/s (scenario fast, told the drag, with thrust adaptation)
// in the rates interface: the lead for the torque MAVLink cannot carry makes it fly as
// attitude_rates does in one process, and the hover estimator, given the motors' lag and the
// state's latency, keeps its estimate within 3% at race speed. Measured: the link 0.0172 m rms
// (fly 0.0175; without the lead 0.0251 / 0.0232); the estimate 0.1956-0.2009 over the
// trajectory, 0.1957-0.2040 without the lag and latency (0.0199 m rms).
TEST(OffboardClient, TheRacersEightInTheRatesInterfaceWithItsLeadAndTheHoverEstimate) {
  const std::vector<std::string> eight = {
      "vehicle.preset=racer_5in",
      "vehicle.attitude.type=quaternion",
      "controller.thrust_lead_s=0.025",
      "controller.rates_tilt_gain_per_s=15",
      "trajectory.type=figure_eight",
      "trajectory.alpha_m=5",
      "trajectory.beta_m=5",
      "trajectory.gamma_m=0",
      "trajectory.lap_s=6.2832",
      "scenario=fast",
      "controller.drag_compensation_b_per_s=[0.1875, 0.1875, 0.0625]",
      "controller.drag_compensation_quadratic_per_m=0.00765625",
      "controller.thrust_adaptation_gain=10",
      "controller.output=rates",
      "controller.rates_lead_s=auto",
      "link.max_start_distance_m=6"};
  const auto flown = [&](const std::vector<std::string>& extra, double* spread) {
    std::vector<std::string> o = eight;
    o.insert(o.end(), extra.begin(), extra.end());
    Rig rig(o);
    double lo = 1.0, hi = 0.0;
    rig.run(60.0, [&] {
      const Mission* m = rig.client->mission();
      if (!m || rig.client->log().empty()) return;
      const double t = rig.client->log().back().t_s;
      if (t < m->trajectory_start_s() || t > m->trajectory_end_s()) return;
      lo = std::min(lo, rig.client->stats().hover_throttle);
      hi = std::max(hi, rig.client->stats().hover_throttle);
    });
    EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
    if (spread) *spread = hi - lo;
    return rig.trajectory_errors(rig.config.simulation.metrics_start_s).rms_m;
  };
  double spread = 0.0, spread_unaligned = 0.0;
  const double led = flown({}, &spread);
  const double unled = flown({"controller.rates_lead_s=0"}, nullptr);
  const double unaligned =
      flown({"link.thrust.lag_s=0", "link.state_delay_s=0"}, &spread_unaligned);
  std::cout << "eight: led " << led << ", unled " << unled << ", estimator unaligned " << unaligned
            << "; spread " << spread << " against " << spread_unaligned << "\n";
  EXPECT_LE(led, 1.3 * 0.0172);
  EXPECT_LE(led, 0.8 * unled);
  EXPECT_LE(spread, 1.3 * 0.0053);
  EXPECT_LE(spread, 0.8 * spread_unaligned);
}

// Finding 2 of issue 21: PX4 streams ODOMETRY at 30 Hz unasked, so the first state ended the
// connecting phase before the 100 Hz request went out (8 of 9 flights on 60 Hz of states).
// Here the first two requests are lost: the client asks until the rate is acknowledged and
// observed, then flies every step at 100 Hz, on one clock that never steps back (finding 3:
// LOCAL_POSITION_NED's states beside ODOMETRY's).
TEST(OffboardClient, AsksForTheStateRateUntilItComesAndFliesOnOneSource) {
  Rig rig({});
  int lost = 0;
  rig.lose_to_autopilot = [&](const bridge::MavlinkFrame& f) {
    const auto c = bridge::unpack<bridge::CommandLong>(f);
    return c && c->command == bridge::kCmdSetMessageInterval && lost++ < 2;
  };
  ASSERT_TRUE(rig.run(80.0));
  ASSERT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  EXPECT_GE(lost, 3);  // two lost, then asked again
  const ClientStats& st = rig.client->stats();
  EXPECT_TRUE(st.interval_acked);
  EXPECT_GE(st.telemetry_rate_hz, 80.0);  // the rule: 80% of the rate asked
  EXPECT_LE(st.telemetry_rate_hz, 101.0);
  EXPECT_EQ(st.stale_states, 0u);
  const auto& log = rig.client->log();
  ASSERT_GT(log.size(), 2500u);
  double worst_step = 0.0;
  for (std::size_t i = 1; i < log.size(); ++i) {
    ASSERT_GT(log[i].t_s, log[i - 1].t_s) << i;
    worst_step = std::max(worst_step, log[i].t_s - log[i - 1].t_s);
  }
  EXPECT_LT(worst_step, 0.0125);  // 100 Hz, never 30
}

// Finding 6 of issue 21: the ramp refused any start faster than link.ramp_speed_mps ("thrust
// needs 717.8 N at t = 5905 s"): a figure eight with a 6 s lap starts at 1.9 m/s from where the
// vehicle stands. It is joined by a run-up and flown.
TEST(OffboardClient, JoinsATrajectoryStartingFasterThanTheRampLimitsByARunUp) {
  // 1.5 m up: the run-up to the eight's climbing start comes from 0.82 m below it (at the
  // default 1 m, 0.18 m above the ground: refused, the next test).
  Rig rig({"trajectory.lap_s=6", "simulation.duration_s=12", "trajectory.eta_m=1.5"});
  ASSERT_TRUE(rig.run(60.0));
  EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  const Mission* m = rig.client->mission();
  ASSERT_NE(m, nullptr);
  EXPECT_GT(rig.trajectory->sample(0.0).v_ned_mps.norm(), rig.config.link.ramp.max_speed_mps);
  EXPECT_TRUE(m->has_run_up());
  // Continuous at the join to the trajectory, and within the raised limits on the way.
  const FlatOutput before = m->sample(m->ramp_s() - 1e-9), after = m->sample(m->ramp_s() + 1e-9);
  EXPECT_LT((before.p_ned_m - after.p_ned_m).norm(), 1e-6);
  EXPECT_LT((before.v_ned_mps - after.v_ned_mps).norm(), 1e-5);
  for (double t = 0.0; t < m->ramp_s(); t += 0.01)
    EXPECT_LE(m->sample(t).v_ned_mps.norm(), m->ramp_limits().max_speed_mps + 1e-9) << t;
  const FlightSummary s = rig.client->trajectory_summary(rig.config.simulation.metrics_start_s);
  std::cout << "lap 6 s by a run-up: ramp " << m->ramp_s() << " s, rms " << s.rms_error_m.norm3d
            << " m, max " << s.max_abs_error_m.norm3d << " m (reported state)\n";
  // Measured 0.0725 m rms, 0.111 m max at 1.5 m (0.0703 / 0.106 at 1 m before the ground
  // check; the table: 0.070 / 0.108 against this sitl).
  EXPECT_LT(s.rms_error_m.norm3d, 1.15 * 0.0725);
  EXPECT_LT(s.max_abs_error_m.norm3d, 1.15 * 0.111);
}

// The ramp's join times come from its speed, acceleration and yaw-rate limits; against the
// sitl with PX4 SIH's quad (a weak yaw: 0.1 N m per rotor) the rectangle from the ground was
// refused ("rotor (fastest) needs 1050 rad/s at t = 4.65 s, beyond 910", the join's snap at its
// end; here link.ramp_speed_mps 4 and ramp_accel_mps2 8 make it so: 1 kg climbing at 8 m/s^2 on
// 20 N). The ramp is slowed until the rotors can fly it (measured: at 0.7), and flown.
TEST(OffboardClient, ARampTheRotorsCannotFlyIsSlowedUntilTheyCan) {
  // config/px4_sih.yaml with config/rectangle.yaml's course (its only section, trajectory).
  const std::string px4_sih = flatflight::testing::source_file("config/px4_sih.yaml");
  const std::string rectangle = flatflight::testing::source_file("config/rectangle.yaml");
  ASSERT_FALSE(px4_sih.empty() || rectangle.empty());
  sitl::SitlParams turned;
  turned.spawn_heading_rad = 2.0;  // the ramp turns it to the course's heading, 0
  Rig rig({"link.ramp_speed_mps=4", "link.ramp_accel_mps2=8"}, true, turned,
          px4_sih + "\n" + rectangle);
  ASSERT_TRUE(rig.run(60.0));
  EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  const double slow = rig.client->stats().ramp_slowdown;
  std::cout << "the rectangle's ramp from the ground at " << slow << " of link.ramp_*\n";
  EXPECT_LT(slow, 1.0);
  EXPECT_GE(slow, 0.25);
}

// Against PX4 SIH on GPS the run-up of the eight at lap 6 s came to 0.23 m above the estimated
// ground, the vehicle on it in truth, and failed safe mid-air. From the ground a ramp that comes
// back within 0.3 m of it is refused before anything flies, naming the keys to change.
TEST(OffboardClient, ARunUpThatComesBackNearTheGroundIsRefused) {
  Rig rig({"trajectory.lap_s=6", "simulation.duration_s=12"});
  ASSERT_TRUE(rig.run(30.0));
  EXPECT_EQ(rig.client->exit_code(), 1);
  const std::string why = rig.client->message();
  EXPECT_NE(why.find("comes down to 0.18 m above the ground the vehicle stands on"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("trajectory.eta_m"), std::string::npos) << why;
  EXPECT_FALSE(rig.autopilot->armed());
}

// Finding 4 of issue 21, the integrators: against PX4 the hold controller integrated on the
// ground while disarmed (35 deg of tilt commanded there). Armed, the autopilot flies those
// setpoints until its 1 Hz heartbeat tells the client so. Here the autopilot's estimate drifts
// as PX4's on GPS does while the vehicle stands disarmed for 20 s; what reaches the armed
// vehicle on the ground must be level, and it must lift off and fly the eight.
TEST(OffboardClient, OnTheGroundNothingIntegratesAndItTakesOffAfterALongWait) {
  sitl::SitlParams sp;
  sp.estimate.drift_sigma_mps = 0.05;
  Rig rig({"link.arm_wait_s=40", "link.max_position_error_m=0.5"}, false, sp);
  bool armed = false;
  double worst_tilt = 0.0;  // of the setpoints the armed vehicle takes on the ground
  std::size_t on_ground_armed = 0;
  double idle_throttle = 0.0;  // the most sent armed on the ground before the mission
  rig.lose_to_autopilot = [&](const bridge::MavlinkFrame& f) {
    const auto set = bridge::unpack<bridge::SetAttitudeTarget>(f);
    const Phase ph = rig.client->phase();
    if (set && rig.autopilot->armed() && (ph == Phase::kStreaming || ph == Phase::kArming))
      idle_throttle = std::max(idle_throttle, double(set->thrust));
    if (set && rig.autopilot->armed() && rig.autopilot->session().on_ground()) {
      const double xy = double(set->q[1]) * set->q[1] + double(set->q[2]) * set->q[2];
      worst_tilt = std::max(worst_tilt, std::acos(std::clamp(1.0 - 2.0 * xy, -1.0, 1.0)));
      ++on_ground_armed;
    }
    return false;
  };
  ASSERT_TRUE(rig.run(90.0, [&] {
    if (!armed && rig.autopilot->t_s() > 20.0 && rig.client->phase() == Phase::kArming) {
      std::vector<bridge::Payload> a;
      rig.autopilot->on_frame(rig.to_autopilot.frame(bridge::pack(bridge::arm_disarm(true))), a);
      armed = true;
    }
  }));
  ASSERT_TRUE(armed);
  EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  EXPECT_GT(rig.client->stats().airborne_at_s, 20.0);
  EXPECT_GT(on_ground_armed, 20u);
  const FlightSummary f = rig.client->trajectory_summary(rig.config.simulation.metrics_start_s);
  std::cout << "take-off after 20 s on the ground with a drifting estimate: tilt sent to the "
            << "armed vehicle on the ground " << worst_tilt << " rad over " << on_ground_armed
            << " setpoints, hover throttle " << rig.client->stats().hover_throttle << ", rms "
            << f.rms_error_m.norm3d << " m\n";
  EXPECT_LT(worst_tilt, 0.06);
  EXPECT_LT(f.rms_error_m.norm3d, 0.05);  // against the reported (drifting) state
  // Until the mission starts it idles below PX4's land detector's low thrust (0.3 of hover): a
  // hover thrust there lifted the vehicle off before the mission began, now and then.
  EXPECT_GT(idle_throttle, 0.0);
  EXPECT_LT(idle_throttle, 0.3 * rig.client->stats().hover_throttle);
}

// Finding 4 of issue 21, the hover estimator: right after boot PX4's height estimate is still
// settling; the vehicle on the ground seems to rise, the controller sends less than hover, and
// an estimator fed there learns the little it sends (0.49 -> 0.318 against PX4): thrust stays
// below the weight. Here the estimate starts 0.5 m low and settles with 5 s; armed at once.
TEST(OffboardClient, TakesOffRightAfterBootWhileTheHeightEstimateSettles) {
  sitl::SitlParams sp;
  sp.estimate.initial_bias_m = Vec3(0.0, 0.0, 0.5);
  sp.estimate.bias_correlation_s = 5.0;
  Rig rig({}, true, sp);
  const double hover = rig.client->stats().hover_throttle;
  double lowest = hover;
  ASSERT_TRUE(
      rig.run(80.0, [&] { lowest = std::min(lowest, rig.client->stats().hover_throttle); }));
  std::cout << "take-off right after boot, height estimate settling: hover throttle " << hover
            << " -> lowest " << lowest << ", airborne at " << rig.client->stats().airborne_at_s
            << " s; " << rig.client->message() << "\n";
  EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  // Measured: it never moves from 0.317 before lift-off; fed on the ground it fell to 0.281.
  EXPECT_GT(lowest, hover - 0.005);
}

TEST(OffboardClient, RefusesAStartFartherThanAllowedBeforeAskingForAnyMode) {
  sitl::SitlParams sp;
  sp.spawn_ned_m = Vec3(10.0, 0.0, 0.0);
  Rig rig({}, true, sp);
  ASSERT_TRUE(rig.run(20.0));
  EXPECT_EQ(rig.client->exit_code(), 1);
  EXPECT_NE(rig.client->message().find("link.max_start_distance_m = 3.00"), std::string::npos)
      << rig.client->message();
  EXPECT_FALSE(rig.saw("offboard"));
  EXPECT_FALSE(rig.autopilot->armed());
  EXPECT_EQ(rig.client->mission(), nullptr);
}

TEST(OffboardClient, WithAThrustCurveTheHoverEstimateStartsAtTheHoverThrottle) {
  // On a curved thrust (factor 0.6, the autopilot's and the link's) the hover throttle and its
  // thrust fraction differ (0.466 of throttle gives 0.34 of full thrust): the estimator starts
  // at the fraction, so the throttle it gives back moves on from the configured one as it learns
  // (the vehicle is heavier than believed), without the jump of a start at the wrong value.
  sitl::SitlParams sp;
  sp.thrust_curve_factor = 0.6;  // PX4's THR_MDL_FAC, told to the link
  Rig rig({"link.thrust.curve_factor=0.6"}, true, sp);
  double last = rig.client->stats().hover_throttle, largest_step = 0.0;
  ASSERT_TRUE(rig.run(80.0, [&] {
    const double h = rig.client->stats().hover_throttle;
    largest_step = std::max(largest_step, std::abs(h - last));
    last = h;
  }));
  EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  // Measured: 0.018 at most (its first updates, learning the heavier vehicle); started at the
  // throttle taken for a fraction, 0.050.
  EXPECT_LT(largest_step, 0.025);
}

TEST(OffboardClient, RefusesAStartFarBelowOrAboveTheTrajectoryToo) {
  // 5 m below the start on the same vertical (the ground there): the distance is 3-D.
  const Vec3 start = Rig({}).trajectory->sample(0.0).p_ned_m;
  sitl::SitlParams sp;
  sp.spawn_ned_m = start + Vec3(0.0, 0.0, 5.0);
  Rig rig({}, true, sp);
  ASSERT_TRUE(rig.run(20.0));
  EXPECT_EQ(rig.client->exit_code(), 1);
  EXPECT_NE(rig.client->message().find("5.00 m from the trajectory's start"), std::string::npos)
      << rig.client->message();
  EXPECT_FALSE(rig.autopilot->armed());
}

TEST(OffboardClient, APositionErrorBeyondTheLimitIsAFailsafeToHold) {
  // A 20% heavier vehicle than believed, without the hover estimator, sags beyond 3 cm.
  Rig rig({"link.max_position_error_m=0.03", "link.hover_estimator=false",
           "environment.mismatch.mass_fraction=-0.2"});
  ASSERT_TRUE(rig.run(60.0));
  EXPECT_EQ(rig.client->exit_code(), kExitFailsafe);
  EXPECT_NE(rig.client->message().find("exceeds link.max_position_error_m = 0.03"),
            std::string::npos)
      << rig.client->message();
  rig.run(rig.autopilot->t_s() + 0.1);
  EXPECT_EQ(rig.autopilot->mode(), FlightMode::kHold);
  EXPECT_TRUE(rig.saw("mode hold (commanded)"));
}

TEST(OffboardClient, WithoutArmItWaitsForThePilotAndGivesUp) {
  Rig rig({"link.arm_wait_s=2"}, false);
  ASSERT_TRUE(rig.run(30.0));
  EXPECT_EQ(rig.client->exit_code(), 1);
  EXPECT_NE(rig.client->message().find("link.arm_wait_s = 2.0"), std::string::npos);
  const double gave_up_s = rig.autopilot->t_s();
  // Its own wait, not the commands' timeout (5 s): a pilot given 12 s is waited for 12 s.
  Rig patient({"link.arm_wait_s=12"}, false);
  ASSERT_TRUE(patient.run(60.0));
  EXPECT_NEAR(patient.autopilot->t_s() - gave_up_s, 10.0, 0.5);
  EXPECT_FALSE(rig.autopilot->armed());
  EXPECT_TRUE(rig.saw("mode offboard"));
}

TEST(OffboardClient, InterruptMidFlightAsksForTheFailsafeModeAndStopsTheSetpoints) {
  Rig rig({"link.failsafe=land"});
  bool interrupted = false;
  rig.run(60.0, [&] {
    if (!interrupted && rig.client->phase() == Phase::kFlying && rig.client->log().size() > 500) {
      std::vector<bridge::Payload> b;
      rig.client->interrupt(b);
      std::vector<bridge::Payload> a;
      for (const auto& f : rig.to_autopilot.carry(b)) rig.autopilot->on_frame(f, a);
      interrupted = true;
    }
  });
  ASSERT_TRUE(interrupted);
  EXPECT_EQ(rig.client->exit_code(), kExitFailsafe);
  EXPECT_NE(rig.client->message().find("interrupted"), std::string::npos);
  EXPECT_EQ(rig.autopilot->mode(), FlightMode::kLand);
  // The autopilot lands it on its own: down at its land speed, then disarmed on the ground.
  std::vector<bridge::Payload> a;
  while (rig.autopilot->armed() && rig.autopilot->t_s() < 120.0 && !rig.autopilot->done())
    rig.autopilot->step(a);
  EXPECT_FALSE(rig.autopilot->armed());
  EXPECT_NEAR(rig.autopilot->session().true_p_ned_m().z(), 0.0, 1e-9);
}

TEST(OffboardClient, TelemetryStoppingMidFlightIsAFailsafe) {
  Rig mid({"link.telemetry_timeout_s=0.3"});
  mid.run(15.0);  // flying by now
  ASSERT_EQ(mid.client->phase(), Phase::kFlying);
  std::vector<bridge::Payload> b;
  const double now = mid.autopilot->t_s();
  mid.client->on_tick(now + 0.29, b);
  EXPECT_FALSE(mid.client->finished());
  mid.client->on_tick(now + 0.31, b);
  ASSERT_TRUE(mid.client->finished());
  EXPECT_EQ(mid.client->exit_code(), kExitFailsafe);
  EXPECT_NE(mid.client->message().find("telemetry lost"), std::string::npos);
  // The hold request goes out (to a link that may be gone: three times).
  int hold_requests = 0;
  for (const auto& p : b) hold_requests += p.message_id == bridge::CommandLong::kId;
  EXPECT_EQ(hold_requests, 3);
}

TEST(Mission, RampsFromRestJoinsTheTrajectoryAndStopsAtRest) {
  const FigureEight eight({});
  FlatOutput start;
  start.p_ned_m = Vec3(0.5, -0.5, 0.0);
  start.psi_rad = 5.0;  // the short way to the eight's heading 0 is +1.28 rad, through 2 pi
  const Mission m(eight, 20.0, start, {1.0, 1.0, 1.0}, 2.0);
  const FlatOutput a = m.sample(0.0);
  EXPECT_LT((a.p_ned_m - start.p_ned_m).norm(), 1e-12);
  EXPECT_LT(a.v_ned_mps.norm(), 1e-12);
  // Continuous where the ramp meets the trajectory (its heading by whole turns).
  const FlatOutput before = m.sample(m.ramp_s() - 1e-9), after = m.sample(m.ramp_s() + 1e-9);
  EXPECT_LT((before.p_ned_m - after.p_ned_m).norm(), 1e-6);
  EXPECT_LT((before.v_ned_mps - after.v_ned_mps).norm(), 1e-6);
  EXPECT_LT((before.a_ned_mps2 - after.a_ned_mps2).norm(), 1e-5);
  EXPECT_NEAR(before.psi_rad, after.psi_rad, 1e-6);
  EXPECT_NEAR(std::remainder(after.psi_rad - eight.sample(0.0).psi_rad, 2 * std::numbers::pi), 0.0,
              1e-9);
  const FlatOutput end = m.sample(m.end_s());
  EXPECT_LT(end.v_ned_mps.norm(), 1e-12);
  EXPECT_LT((m.sample(m.trajectory_end_s() - 1e-9).p_ned_m -
             m.sample(m.trajectory_end_s() + 1e-9).p_ned_m)
                .norm(),
            1e-6);
  // The ramp within its limits.
  for (double t = 0.0; t < m.ramp_s(); t += 0.01) {
    EXPECT_LE(m.sample(t).v_ned_mps.norm(), 1.0 + 1e-9) << t;
    EXPECT_LE(m.sample(t).a_ned_mps2.norm(), 1.0 + 1e-9) << t;
  }
}

// Against PX4 SIH on GPS (lap 7.5 s) the run-up to the eight's climbing start came from a rest
// point 0.95 m below the start, 5 cm above the ground the vehicle took off from; with the
// estimate's error the vehicle was on the ground and failed safe. The run-up now puts its
// rest point as high as a join within the limits allows (at the start's height first, then
// nearer the velocity's line): measured 0.585 m below the start (0.949 m before).
TEST(Mission, TheRunUpToAClimbingStartStaysNearTheStartsHeight) {
  FigureEightParams p;
  p.lap_s = 7.5;
  const FigureEight eight(p);
  const FlatOutput first = eight.sample(0.0);
  ASSERT_LT(first.v_ned_mps.z(), -0.1);  // climbing at the start
  FlatOutput start;
  start.p_ned_m = Vec3(0.0, 0.0, -1.0);
  const io::Config c = flight::parse_config("", {});
  const Mission m(eight, 20.0, start, c.link.ramp, 0.0);
  ASSERT_TRUE(m.has_run_up());
  double lowest_down_m = -1e9;
  for (double t = 0.0; t < m.ramp_s(); t += 0.01)
    lowest_down_m = std::max(lowest_down_m, m.sample(t).p_ned_m.z());
  std::cout << "the run-up's lowest point " << lowest_down_m - first.p_ned_m.z()
            << " m below the start\n";
  EXPECT_LT(lowest_down_m - first.p_ned_m.z(), 1.15 * 0.585);
}

TEST(Telemetry, OdometryVelocityInTheBodyFrameIsTurnedIntoNed) {
  // Heading east (psi = +90 deg about down): forward (body x) is east in NED.
  bridge::Odometry o;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));
  o.q = {static_cast<float>(q.w()), 0.0f, 0.0f, static_cast<float>(q.z())};
  o.vx_mps = 2.0f;
  o.x_m = 1.0f;
  o.child_frame_id = 12;
  o.time_usec = 1500000;
  Wire w(1, 1);
  std::vector<bridge::MavlinkFrame> frames = {w.frame(bridge::pack(o))};
  o.child_frame_id = 1;  // LOCAL_NED (as EKF2 sends it): as it is
  o.time_usec += 10000;
  frames.push_back(w.frame(bridge::pack(o)));
  o.frame_id = 20;  // LOCAL_FRD: unknown heading, not decoded
  o.time_usec += 10000;
  frames.push_back(w.frame(bridge::pack(o)));
  TelemetryDecoder d;
  const auto body = d.push(frames[0], 0.0);
  ASSERT_TRUE(body);
  EXPECT_NEAR(body->x(3), 0.0, 1e-6);
  EXPECT_NEAR(body->x(4), 2.0, 1e-6);  // east
  EXPECT_NEAR(body->x(6), std::numbers::pi / 2, 1e-6);
  EXPECT_NEAR(body->time_s, 1.5, 1e-12);
  const auto ned = d.push(frames[1], 0.01);
  ASSERT_TRUE(ned);
  EXPECT_NEAR(ned->x(3), 2.0, 1e-6);
  EXPECT_FALSE(d.push(frames[2], 0.02));
  EXPECT_EQ(d.rejected(), 1u);
  // A NaN position is not a state.
  o.frame_id = 1;
  o.x_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(d.push(w.frame(bridge::pack(o)), 0.03));
  EXPECT_EQ(d.rejected(), 2u);
}

// Finding 3 of issue 21: PX4 streams ODOMETRY (estimator sample time, us) and
// LOCAL_POSITION_NED (publication time, ms); taking both stepped the controller's clock back.
TEST(Telemetry, OneSourcePerDialectAndNoStateOlderThanTheLast) {
  Wire w(1, 1);
  bridge::Odometry o;
  o.child_frame_id = 1;
  o.time_usec = 2'000'000;
  bridge::LocalPositionNed lp;
  lp.time_boot_ms = 2'003;  // published 3 ms after the odometry's sample
  bridge::AttitudeQuaternion aq;
  aq.time_boot_ms = 2'003;
  TelemetryDecoder px4(StateSource::kOdometry);
  ASSERT_TRUE(px4.push(w.frame(bridge::pack(o)), 0.0));
  EXPECT_FALSE(px4.push(w.frame(bridge::pack(aq)), 0.001));
  EXPECT_FALSE(px4.push(w.frame(bridge::pack(lp)), 0.002));  // ignored: not PX4's source
  o.time_usec = 2'000'000;                                   // the same sample again
  EXPECT_FALSE(px4.push(w.frame(bridge::pack(o)), 0.003));
  o.time_usec = 1'990'000;  // older
  EXPECT_FALSE(px4.push(w.frame(bridge::pack(o)), 0.004));
  EXPECT_EQ(px4.stale(), 2u);
  o.time_usec = 2'010'000;
  ASSERT_TRUE(px4.push(w.frame(bridge::pack(o)), 0.01));
  // ArduPilot's source: LOCAL_POSITION_NED with the latest attitude; ODOMETRY ignored.
  TelemetryDecoder ardupilot(StateSource::kLocalPositionAndAttitude);
  EXPECT_FALSE(ardupilot.push(w.frame(bridge::pack(aq)), 0.0));
  ASSERT_TRUE(ardupilot.push(w.frame(bridge::pack(lp)), 0.0));
  o.time_usec = 3'000'000;
  EXPECT_FALSE(ardupilot.push(w.frame(bridge::pack(o)), 0.01));
  EXPECT_EQ(ardupilot.stale() + ardupilot.rejected(), 0u);
}

// Finding 8 of issue 21: one ODOMETRY with a UNIX-epoch stamp ended the mission as if flown.
TEST(Telemetry, AClockJumpingAheadOfTheWallClockIsDroppedNotTaken) {
  Wire w(1, 1);
  bridge::Odometry o;
  o.child_frame_id = 1;
  o.time_usec = 20'000'000;
  TelemetryDecoder d;
  ASSERT_TRUE(d.push(w.frame(bridge::pack(o)), 100.0));
  o.time_usec = 1'765'000'000'000'000ull;  // 2025 as UNIX time in us
  EXPECT_FALSE(d.push(w.frame(bridge::pack(o)), 100.01));
  EXPECT_EQ(d.clock_jumps(), 1u);
  o.time_usec = 20'010'000;  // and the next true one is taken (the jump was not)
  EXPECT_TRUE(d.push(w.frame(bridge::pack(o)), 100.02));
  // A gap in the telemetry is not a jump: 2 s of wall clock, 2 s of the vehicle's.
  o.time_usec = 22'010'000;
  EXPECT_TRUE(d.push(w.frame(bridge::pack(o)), 102.02));
  // But 0.6 s ahead of the wall clock is.
  o.time_usec = 22'620'000;
  EXPECT_FALSE(d.push(w.frame(bridge::pack(o)), 102.03));
  EXPECT_EQ(d.clock_jumps(), 2u);
}

TEST(OffboardParams, ConfigErrorsNameTheKey) {
  EXPECT_THROW(flight::parse_config("", {"link.telemetry_rate_hz=1"}), ConfigError);
  try {
    flight::parse_config("", {"link.end=rtl"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("link.end = 'rtl' is not allowed: use hold or land"),
              std::string::npos)
        << e.what();
  }
  try {
    flight::parse_config("", {"link.thrust.hover_throttle=1.5"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("link.thrust.hover_throttle"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(flight::parse_config("", {"link.autopilot=betaflight"}), ConfigError);
  EXPECT_THROW(flight::parse_config("", {"link.nonsense=1"}), ConfigError);
  EXPECT_FALSE(
      flight::parse_config("", {"link.thrust.hover_throttle=0.4"}).link.hover_throttle_auto);
}

// PX4 SITL's estimate on GPS and a barometer (issue 21: off by up to 1 m), and a lab's motion
// capture: flown on the autopilot's estimate the vehicle is where the estimate is not; flown on
// the motion capture (VRPN in z_up, as Vicon streams it), where it should be, and the forwarded
// poses pull the autopilot's own estimate there when EKF2_EV_CTRL asks for them.
sitl::SitlParams gps_estimate(std::uint32_t ev_ctrl) {
  sitl::SitlParams sp;
  sp.estimate.drift_sigma_mps = 0.05;
  sp.estimate.initial_bias_m = Vec3(0.0, 0.0, 0.3);
  sp.estimate.seed = 3;
  sp.ev_ctrl = ev_ctrl;
  return sp;
}

TEST(OffboardMocap, MotionCaptureFliesTheVehicleWhereTheGpsEstimateCannot) {
  Rig on_gps({}, true, gps_estimate(0));
  ASSERT_TRUE(on_gps.run(80.0));
  ASSERT_EQ(on_gps.client->exit_code(), 0) << on_gps.client->message();
  const Rig::Errors gps = on_gps.trajectory_errors(on_gps.config.simulation.metrics_start_s);

  Rig on_mocap({"link.mocap.source=vrpn://quad@127.0.0.1"}, true, gps_estimate(3));
  on_mocap.mocap_every = 5;  // 100 Hz of the 500 Hz ticks
  ASSERT_TRUE(on_mocap.run(80.0));
  ASSERT_EQ(on_mocap.client->exit_code(), 0) << on_mocap.client->message();
  const Rig::Errors mc = on_mocap.trajectory_errors(on_mocap.config.simulation.metrics_start_s);
  const ClientStats& st = on_mocap.client->stats();
  std::cout << "true error on the GPS estimate: rms " << gps.rms_m << " m, on motion capture "
            << mc.rms_m << " m (max " << mc.max_m << "); the autopilot's estimate "
            << st.estimate_offset_mean_m << " m from the motion capture (max "
            << st.estimate_offset_max_m << "), forwarded " << st.mocap_forwarded << "\n";
  // Measured: 1.07 m rms on the GPS estimate; 0.0132 m rms, 0.0239 m max on motion capture
  // (fly's bounds 1.3 x 0.0173 / 0.0280).
  EXPECT_GT(gps.rms_m, 0.2);
  EXPECT_EQ(mc.n, 2500u);
  EXPECT_LT(mc.rms_m, 1.3 * 0.0173);
  EXPECT_LT(mc.max_m, 1.3 * 0.0280);
  // The poses went to EKF2 (50 Hz) and its estimate followed them: measured 4 mm mean.
  EXPECT_GT(st.mocap_forwarded, 40u * 50u * 9u / 10u);
  EXPECT_GT(on_mocap.autopilot->vision_fused(), 1500u);
  EXPECT_LT(st.estimate_offset_mean_m, 0.01);
  EXPECT_LT(on_mocap.autopilot->estimate_bias_m().norm(), 0.01);
}

TEST(OffboardMocap, WithoutEkf2EvCtrlTheForwardedPosesChangeNothingAsOnPx4) {
  Rig rig({"link.mocap.source=vrpn://quad@127.0.0.1"}, true, gps_estimate(0));
  rig.mocap_every = 5;
  ASSERT_TRUE(rig.run(80.0));
  const ClientStats& st = rig.client->stats();
  EXPECT_GT(st.mocap_forwarded, 1800u);
  EXPECT_EQ(rig.autopilot->vision_fused(), 0u);
  // The vehicle flew well on motion capture, but the autopilot's own estimate (its hold and
  // land modes, its failsafes) is still the GPS's: measured 0.56 m from the motion capture.
  EXPECT_GT(st.estimate_offset_mean_m, 0.1);
  EXPECT_LT(rig.trajectory_errors(rig.config.simulation.metrics_start_s).rms_m, 1.3 * 0.0173);
}

// What PX4 and ArduPilot read: PX4's EKF2 fuses an ODOMETRY of estimator_type VISION (an
// ODOMETRY of type MOCAP goes to vehicle_mocap_odometry, which EKF2 does not read); ArduPilot
// takes VISION_POSITION_ESTIMATE. Both stamped on the clock our TIMESYNC answers give, the
// pose's latency before it came.
TEST(OffboardMocap, EachPoseGoesToTheEstimatorInTheMessageItsAutopilotReads) {
  for (const char* autopilot : {"px4", "ardupilot"}) {
    SCOPED_TRACE(autopilot);
    io::Config c = flight::parse_config(
        "", {std::string("link.autopilot=") + autopilot, "link.mocap.source=vrpn://q@127.0.0.1",
             "link.mocap.latency_s=0.004", "link.mocap.frame=y_up"});
    const auto t = io::make_trajectory(c.trajectory);
    OffboardClient client(
        c.link, c.vehicle.controller_view(c.scenario.mismatch),
        [&](const Trajectory& tr) { return flight::make_controller(c, tr); }, *t, 10.0, true);
    Outbox out;
    client.on_tick(100.0, out);  // our clock starts at 100 s of the wall clock
    bridge::Heartbeat hb;
    hb.autopilot = 12;
    hb.type = 2;
    Wire wire(1, 1);
    const auto frame_of = [&](const bridge::Payload& p) { return wire.frame(p); };
    client.on_frame(frame_of(bridge::pack(hb)), 100.5, out);
    out.clear();
    // Motive's Y-up: 1 m north (+x), 2 m east (+z), 3 m up (+y), heading east.
    mocap::StampedPose pose;
    pose.time_s = 1.7e9;
    pose.pose.position = Vec3(1.0, 3.0, 2.0);
    pose.pose.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitY()));
    client.on_mocap(pose, 101.0, out);
    ASSERT_EQ(out.size(), 1u);
    const bridge::MavlinkFrame f = frame_of(out[0]);
    if (std::string(autopilot) == "px4") {
      const auto o = bridge::unpack<bridge::Odometry>(f);
      ASSERT_TRUE(o);
      EXPECT_EQ(o->frame_id, 1);         // MAV_FRAME_LOCAL_NED: a heading EKF2 can align to
      EXPECT_EQ(o->child_frame_id, 12);  // MAV_FRAME_BODY_FRD
      EXPECT_EQ(o->estimator_type, 2);   // MAV_ESTIMATOR_TYPE_VISION, not MOCAP (6)
      EXPECT_EQ(o->quality, 100);
      EXPECT_EQ(o->time_usec, 996000u);  // 1 s on our clock, less the 4 ms latency
      EXPECT_NEAR(o->x_m, 1.0, 1e-6);
      EXPECT_NEAR(o->y_m, 2.0, 1e-6);
      EXPECT_NEAR(o->z_m, -3.0, 1e-6);
      const Eigen::Quaterniond q(o->q[0], o->q[1], o->q[2], o->q[3]);
      EXPECT_NEAR(euler_from_rotation(q.toRotationMatrix()).yaw_rad, M_PI / 2, 1e-6);
      EXPECT_TRUE(std::isnan(o->vx_mps));  // velocity unknown
      EXPECT_NEAR(o->position_variance_m2, 0.0005 * 0.0005, 1e-12);
    } else {
      const auto v = bridge::unpack<bridge::VisionPositionEstimate>(f);
      ASSERT_TRUE(v);
      EXPECT_EQ(v->usec, 996000u);
      EXPECT_NEAR(v->y_m, 2.0, 1e-6);
      EXPECT_NEAR(v->z_m, -3.0, 1e-6);
      EXPECT_NEAR(v->yaw_rad, M_PI / 2, 1e-6);
    }
    EXPECT_EQ(client.stats().mocap_forwarded, 1u);
    // The next pose 5 ms later is not forwarded (50 Hz), but counted.
    pose.time_s += 0.005;
    client.on_mocap(pose, 101.005, out);
    EXPECT_EQ(out.size(), 1u);
    EXPECT_EQ(client.stats().mocap_poses, 2u);
  }
}

TEST(OffboardMocap, TheSitlFusesOnlyWhatEkf2Reads) {
  io::Config c = flight::parse_config("", {});
  sim::SimulationParams simulation = c.simulation;
  simulation.duration_s = 10.0;
  sitl::SimulatedAutopilot ap(c.vehicle, c.scenario, simulation, gps_estimate(3));
  std::vector<bridge::Payload> out;
  for (int i = 0; i < 10; ++i) ap.step(out);
  const Vec3 bias0 = ap.estimate_bias_m();
  Wire wire(245, 191);
  const auto deliver = [&](const bridge::Payload& p) { ap.on_frame(wire.frame(p), out); };
  bridge::VisionSample v;
  v.p_ned_m = ap.mocap_measurement().x.head<3>();
  bridge::Odometry mocap_type;  // as a bridge sending estimator_type MOCAP would
  mocap_type.frame_id = 20;
  mocap_type.estimator_type = 6;
  mocap_type.x_m = static_cast<float>(v.p_ned_m.x());
  mocap_type.y_m = static_cast<float>(v.p_ned_m.y());
  mocap_type.z_m = static_cast<float>(v.p_ned_m.z());
  for (int i = 0; i < 50; ++i) {
    deliver(bridge::pack(mocap_type));
    ap.step(out);
  }
  EXPECT_EQ(ap.vision_fused(), 0u);
  EXPECT_EQ(ap.vision_ignored(), 50u);
  EXPECT_NEAR((ap.estimate_bias_m() - bias0).norm(), 0.0, 0.01);  // still 0.3 m down
  for (int i = 0; i < 500; ++i) {  // 1 s of vision at 500 Hz, as PX4's ODOMETRY
    v.p_ned_m = ap.mocap_measurement().x.head<3>();
    deliver(bridge::vision_estimate(bridge::Autopilot::kPx4, v));
    ap.step(out);
  }
  EXPECT_EQ(ap.vision_fused(), 500u);
  EXPECT_LT(ap.estimate_bias_m().norm(), 0.3 * std::exp(-1.0 / 0.25) + 0.01);
  // Vertical only (EKF2_EV_CTRL bit 1): the horizontal drift is left.
  EXPECT_THROW(sitl::SimulatedAutopilot(c.vehicle, c.scenario, simulation,
                                        [] {
                                          sitl::SitlParams p;
                                          p.ev_ctrl = 16;
                                          return p;
                                        }()),
               ConfigError);
}

// A vision pose stamped when it arrived, not when it was captured, is placed too late by the
// estimator: the estimate then lags the vehicle by its speed times the latency. Stamped with
// link.mocap.latency_s (the motion capture's 20 ms in scenario paper) it does not.
TEST(OffboardMocap, TheForwardedStampCarriesTheLatencySoTheEstimateDoesNotLag) {
  double lag_error[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    Rig rig({"link.mocap.source=vrpn://quad@127.0.0.1",
             k == 0 ? "link.mocap.latency_s=0" : "link.mocap.latency_s=0.02"},
            true, gps_estimate(3));
    rig.mocap_every = 5;
    double sum = 0.0;
    int n = 0;
    ASSERT_TRUE(rig.run(80.0, [&] {
      if (rig.client->phase() != Phase::kFlying || !rig.client->mission()) return;
      const Vec3 estimate =
          rig.autopilot->mocap_measurement().x.head<3>() + rig.autopilot->estimate_bias_m();
      const double e = (estimate - rig.autopilot->session().true_p_ned_m()).norm();
      sum += e * e;
      ++n;
    }));
    lag_error[k] = std::sqrt(sum / n);
  }
  std::cout << "the autopilot's estimate against the truth: " << lag_error[0]
            << " m rms stamped at arrival, " << lag_error[1] << " m with the latency\n";
  // Measured: 0.0109 m (0.9 m/s times 20 ms at most, and the noise) against 0.0042 m.
  EXPECT_GT(lag_error[0], 2.0 * lag_error[1]);
  EXPECT_LT(lag_error[1], 0.0055);
}

TEST(OffboardMocap, PosesOutOfOrderOrAheadOfTheClockAreDroppedAndLostMotionCaptureFailsSafe) {
  Rig rig({"link.mocap.source=vrpn://quad@127.0.0.1"}, true);
  rig.mocap_every = 5;
  ASSERT_FALSE(rig.run(12.0));
  ASSERT_EQ(rig.client->phase(), Phase::kFlying);
  Outbox out;
  const double now = rig.autopilot->t_s();
  mocap::StampedPose old;
  old.time_s = Rig::kMocapEpoch_s + now - 1.0;  // a second old: no newer than the last
  rig.client->on_mocap(old, now, out);
  mocap::StampedPose ahead;
  ahead.time_s = Rig::kMocapEpoch_s + now + 5.0;  // a clock jump
  rig.client->on_mocap(ahead, now, out);
  EXPECT_EQ(rig.client->stats().mocap_dropped, 2u);
  // The motion capture stops; the autopilot's ODOMETRY still comes: not a state to fly on.
  rig.mocap_every = 0;
  EXPECT_TRUE(rig.run(20.0));
  EXPECT_EQ(rig.client->exit_code(), kExitFailsafe);
  EXPECT_NE(rig.client->message().find("motion capture lost: no pose for"), std::string::npos)
      << rig.client->message();
}

}  // namespace
}  // namespace flatflight::offboard

namespace flatflight::offboard {
namespace {

// PX4's EKF2 on SIH's GPS reports a velocity 0.3 m/s away from the rate of its own position
// (the sitl's EstimateDrift::px4_gps has that error): flown on the reported velocity, the
// LQR's velocity gain turns it into acceleration and the reported position wanders from the
// reference (PX4: 0.19 m rms; the sitl 0.135 over loopback); link.velocity_from_position
// flies on the positions' own rate (PX4: 0.058 m rms, the sitl 0.0136). Measured here (lockstep):
// 0.188 and 0.0142 m.
TEST(OffboardClient, OnPx4sGpsEstimateTheVelocityOfThePositionsFliesCloser) {
  const std::string px4_sih = flatflight::testing::source_file("config/px4_sih.yaml");
  ASSERT_FALSE(px4_sih.empty());
  sitl::SitlParams sp;
  sp.estimate = sitl::EstimateDrift::px4_gps(3);
  double rms[2] = {0.0, 0.0};
  for (int from_position = 0; from_position < 2; ++from_position) {
    Rig rig({"link.velocity_from_position=" + std::string(from_position ? "true" : "false")}, true,
            sp, px4_sih);
    ASSERT_TRUE(rig.run(80.0));
    ASSERT_EQ(rig.client->exit_code(), 0) << rig.client->message();
    rms[from_position] =
        rig.client->trajectory_summary(rig.config.simulation.metrics_start_s).rms_error_m.norm3d;
  }
  std::cout << "on PX4's GPS estimate, reported-state rms: on its velocity " << rms[0]
            << " m, on its positions' " << rms[1] << " m\n";
  EXPECT_GT(rms[0], 0.12);
  EXPECT_LT(rms[1], 1.3 * 0.0142);
}

}  // namespace
}  // namespace flatflight::offboard

namespace flatflight::offboard {
namespace {

// ArduPilot Copter in GUIDED (the sitl's ardupilot semantics, GUID_OPTIONS 8 as docs/offboard.md
// says to set): the same mission, through its other rules. What differs from PX4 and would fail
// without the client's handling: it streams nothing unasked (the state, and the landed state,
// are asked for), takes GUIDED with no stream before it, and divides the thrust by the cosine of
// its tilt (angle boost) before the motors, which the client's thrust leaves out again.
sitl::SitlParams ardupilot_params(std::uint32_t guid_options = 8, bool angle_boost = true) {
  sitl::SitlParams sp = sitl::SitlParams::ardupilot();
  sp.guid_options = guid_options;
  sp.angle_boost = angle_boost;
  return sp;
}

TEST(OffboardArduPilot, FliesThePapersEightInGuidedAndHandsOverToLoiter) {
  Rig rig({"link.autopilot=ardupilot"}, true, ardupilot_params());
  std::set<std::uint32_t> asked;  // the message ids the client asked intervals for
  rig.lose_to_autopilot = [&](const bridge::MavlinkFrame& f) {
    if (auto c = bridge::unpack<bridge::CommandLong>(f))
      if (c->command == bridge::kCmdSetMessageInterval)
        asked.insert(static_cast<std::uint32_t>(c->param[0]));
    return false;
  };
  ASSERT_TRUE(rig.run(80.0));
  EXPECT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  EXPECT_EQ(rig.autopilot->mode(), FlightMode::kHold);  // LOITER
  // The state in two messages, and the landed state ArduPilot would not send unasked.
  EXPECT_EQ(asked,
            (std::set<std::uint32_t>{bridge::AttitudeQuaternion::kId, bridge::LocalPositionNed::kId,
                                     bridge::ExtendedSysState::kId}));
  EXPECT_TRUE(rig.autopilot->armed());
  const Rig::Errors err = rig.trajectory_errors(rig.config.simulation.metrics_start_s);
  double heading_sum = 0.0;
  std::size_t heading_n = 0;
  for (const LogRow& row : rig.client->log())
    if (row.t_s >= rig.client->mission()->trajectory_start_s())
      heading_sum += row.error(3) * row.error(3), ++heading_n;
  const double heading_rms = std::sqrt(heading_sum / static_cast<double>(heading_n));
  std::cout << "ardupilot lockstep: rms " << err.rms_m << " m, max " << err.max_m << " m, heading "
            << heading_rms << " rad rms\n";
  // The heading turned by the body rates of psi' (type_mask 0): with the attitude alone
  // (0x07, as sent before) the paper's turning heading trailed by 0.152 rad rms (over UDP).
  EXPECT_LT(heading_rms, 1.3 * 0.0098);
  EXPECT_EQ(err.n, 2500u);
  // Measured 0.0127 m rms, 0.0223 m max: as on PX4's semantics (0.0126 / 0.0234).
  EXPECT_LT(err.rms_m, 1.3 * 0.0127);
  EXPECT_LT(err.max_m, 1.3 * 0.0223);
  EXPECT_FALSE(rig.saw("rejected"));
  EXPECT_FALSE(rig.saw("guided timeout"));
  EXPECT_GT(rig.client->stats().timesync_replies, 30u);
}

TEST(OffboardArduPilot, WithoutGuidOptionsBit3ItsClimbRateReadingOfTheThrustFailsTheFlight) {
  // ArduPilot's default GUID_OPTIONS (0) reads the hover throttle as a slow descent: what a user
  // who skips the parameter sees. The double must fail so, not fly.
  Rig rig({"link.autopilot=ardupilot"}, true, ardupilot_params(0));
  rig.run(80.0);
  const Rig::Errors err = rig.trajectory_errors(rig.config.simulation.metrics_start_s);
  std::cout << "ardupilot without GUID_OPTIONS 8: exit " << rig.client->exit_code() << ", rms "
            << err.rms_m << " m, " << rig.client->message() << "\n";
  // Measured: exit 0, 0.187 m rms, 15 times the flight with it set.
  EXPECT_TRUE(rig.client->exit_code() != 0 || err.rms_m > 10.0 * 0.0127);
}

TEST(OffboardArduPilot, TheThrustIsSentLessArduPilotsAngleBoost) {
  // The client divides the thrust by the boost ArduPilot will multiply it by: against a vehicle
  // without the boost (ATC_ANGLE_BOOST 0) the same client flies short of thrust in every bank.
  Rig boosted({"link.autopilot=ardupilot", "trajectory.lap_s=6", "simulation.duration_s=12",
               "trajectory.eta_m=1.5"},
              true, ardupilot_params());
  Rig plain({"link.autopilot=ardupilot", "trajectory.lap_s=6", "simulation.duration_s=12",
             "trajectory.eta_m=1.5"},
            true, ardupilot_params(8, false));
  ASSERT_TRUE(boosted.run(80.0));
  ASSERT_TRUE(plain.run(80.0));
  ASSERT_EQ(boosted.client->exit_code(), 0) << boosted.client->message();
  ASSERT_EQ(plain.client->exit_code(), 0) << plain.client->message();
  // The height error over the trajectory: where a thrust short in the banks shows.
  const auto down_rms = [](const Rig& r) {
    double sum = 0.0;
    std::size_t n = 0;
    for (const LogRow& row : r.client->log())
      if (row.t_s >= r.client->mission()->trajectory_start_s())
        sum += row.error(2) * row.error(2), ++n;
    return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(n, 1)));
  };
  const double matched = down_rms(boosted), unmatched = down_rms(plain);
  std::cout << "angle boost matched " << matched << " m rms down, unmatched " << unmatched << "\n";
  // Measured 0.0141 against 0.0189 m (lap 6 s).
  EXPECT_LT(matched, 1.15 * 0.0141);
  EXPECT_GT(unmatched, 1.25 * matched);
}

TEST(OffboardArduPilot, MotionCaptureGoesToEkf3AsVisionPositionEstimates) {
  // On ArduPilot's drifting GPS estimate (the sitl's PX4-measured drift) the vehicle flies on
  // the motion capture, and the forwarded VISION_POSITION_ESTIMATEs, placed by ArduPilot's
  // jitter correction at their arrival less VISO_DELAY_MS, pull its estimate there
  // (EK3_SRC1_POSXY / POSZ = 6: ev_ctrl 3).
  sitl::SitlParams sp = ardupilot_params();
  sp.estimate = gps_estimate(3).estimate;
  sp.ev_ctrl = 3;
  Rig rig({"link.autopilot=ardupilot", "link.mocap.source=vrpn://quad@127.0.0.1"}, true, sp);
  rig.mocap_every = 5;  // 100 Hz
  ASSERT_TRUE(rig.run(80.0));
  ASSERT_EQ(rig.client->exit_code(), 0) << rig.client->message();
  const Rig::Errors mc = rig.trajectory_errors(rig.config.simulation.metrics_start_s);
  const ClientStats& st = rig.client->stats();
  std::cout << "ardupilot on motion capture: rms " << mc.rms_m << " m (max " << mc.max_m
            << "); its estimate " << st.estimate_offset_mean_m << " m from the motion capture, "
            << rig.autopilot->vision_fused() << " fused\n";
  EXPECT_LT(mc.rms_m, 1.3 * 0.0173);
  EXPECT_GT(rig.autopilot->vision_fused(), 1500u);
  EXPECT_EQ(rig.autopilot->vision_ignored(), 0u);
  EXPECT_LT(st.estimate_offset_mean_m, 0.01);
}

TEST(OffboardArduPilot, ACurveFactorIsRefusedForArduPilot) {
  try {
    flight::parse_config("", {"link.autopilot=ardupilot", "link.thrust.curve_factor=0.65"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("link.thrust.curve_factor = 0.65 is not allowed: must "
                                         "be 0 with autopilot = ardupilot"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(flight::parse_config("", {"link.thrust.curve_factor=0.65"}));  // PX4
}

}  // namespace
}  // namespace flatflight::offboard
