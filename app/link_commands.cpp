#include "link_commands.h"

#include <fmt/format.h>
#include <signal.h>

#include <chrono>
#include <csignal>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "flatflight/bridge/link.h"
#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/message_link.h"
#include "flatflight/bridge/udp_link.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/rotation.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "flatflight/io/flight_report.h"
#include "flatflight/io/output_file.h"
#include "flatflight/mocap/vrpn_tracker_client.h"
#include "flatflight/mocap/vrpn_tracker_server.h"
#include "flatflight/offboard/offboard_client.h"
#include "flatflight/sitl/simulated_autopilot.h"

namespace flatflight::app {
namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

// SIGINT and SIGTERM set a flag for the loop instead of ending the program (restored after).
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &previous_[0]);
    ::sigaction(SIGTERM, &sa, &previous_[1]);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &previous_[0], nullptr);
    ::sigaction(SIGTERM, &previous_[1], nullptr);
  }
  bool stopped() const { return g_stop != 0; }

 private:
  struct sigaction previous_[2];
};

double wall_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// --spawn N,E,D: the three numbers through the configuration's reader.
Vec3 parse_spawn(const std::string& s) {
  try {
    return io::parse_vec3_value("[" + s + "]", "--spawn");
  } catch (const ConfigError&) {
    throw ConfigError("--spawn = '" + s.substr(0, 80) +
                      "' is not allowed: give N,E,D in metres, e.g. 0,0,0");
  }
}

}  // namespace

int run_offboard(const CommonOptions& o, const OffboardOptions& opt) {
  // A real vehicle: the controller and the planner believe the vehicle as described; the
  // simulation's scenario (its mismatch) is not theirs.
  io::Config c = io::load_config(o.config_paths, o.overrides);
  const flight::Belief belief = flight::real_vehicle_belief(c);
  if (c.link.autopilot == bridge::Autopilot::kPx4 &&
      c.controller.lqr.output == CommandMode::kAttitudeRates)
    std::cerr << "offboard: warning: PX4 flies an attitude setpoint without its roll and pitch "
                 "rates (its attitude loop writes the rate setpoint), so attitude_rates flies "
                 "there as an attitude alone; controller.output=rates sends rates it flies "
                 "(docs/offboard.md)\n";
  flight::plan(c, belief);
  { io::RunDirectory probe(opt.out_dir); }  // refuses a directory it may not replace, first
  const auto trajectory = io::make_trajectory(c.trajectory);
  offboard::OffboardClient client(
      c.link, belief.vehicle,
      [&](const Trajectory& t) { return flight::make_controller(c, belief, t); }, *trajectory,
      c.simulation.duration_s, opt.arm);
  // Motion capture: a VRPN server, or a MAVLink bridge's ODOMETRY on a link of its own (its
  // address checked before the autopilot's link is opened).
  const offboard::MocapParams& mc = c.link.mocap;
  std::unique_ptr<mocap::VrpnTrackerClient> vrpn;
  std::unique_ptr<bridge::Link> mocap_link;
  std::unique_ptr<bridge::MessageReceiver> mocap_receiver;
  if (mc.vrpn()) {
    vrpn = std::make_unique<mocap::VrpnTrackerClient>(
        mc.source, static_cast<std::int32_t>(mc.sensor), "link.mocap.source");
  } else if (mc.enabled()) {
    mocap_link = bridge::open_link(mc.source, "link.mocap.source");
    mocap_receiver = std::make_unique<bridge::MessageReceiver>(*mocap_link);
  }
  const std::string connect = opt.connect.value_or(c.link.autopilot == bridge::Autopilot::kArduPilot
                                                       ? "udpin://0.0.0.0:14550"
                                                       : "udpin://0.0.0.0:14540");
  auto link = bridge::open_link(connect);
  bridge::MessageSender sender(*link, c.link.system_id, c.link.component_id);
  bridge::MessageReceiver receiver(*link);
  std::vector<mocap::StampedPose> poses;
  std::vector<bridge::Payload> out;
  StopSignals signals;
  const double wall_start = wall_s();
  offboard::Phase shown = client.phase();
  std::cout << "offboard: " << connect << ", " << bridge::to_string(c.link.autopilot)
            << (opt.arm ? ", arming" : ", the pilot arms")
            << (mc.enabled() ? ", motion capture " + mc.source : std::string()) << "\n"
            << std::flush;
  std::string mocap_error;
  while (!client.finished()) {
    const double now = wall_s();
    if (signals.stopped()) client.interrupt(out);
    client.on_tick(now, out);
    const int mocap_fd = vrpn ? vrpn->fd() : mocap_link ? mocap_link->native_handle() : -1;
    if (bridge::wait_any({link->native_handle(), mocap_fd}, 0.002)) {
      receiver.receive([&](const bridge::MavlinkFrame& f) { client.on_frame(f, wall_s(), out); });
      if (mocap_receiver)
        mocap_receiver->receive(
            [&](const bridge::MavlinkFrame& f) { client.on_mocap_frame(f, wall_s(), out); });
    }
    if (vrpn) {
      poses.clear();
      vrpn->poll(wall_s(), poses);
      for (const mocap::StampedPose& p : poses) client.on_mocap(p, wall_s(), out);
      if (vrpn->last_error() != mocap_error) {
        mocap_error = vrpn->last_error();
        std::cerr << "offboard: motion capture: " << mocap_error << "\n";
      }
    }
    sender.send(out);
    if (client.phase() != shown) {
      shown = client.phase();
      std::cout << "offboard: " << offboard::to_string(shown) << "\n" << std::flush;
    }
  }
  sender.send(out);
  const int code = client.exit_code();
  (code == 0 ? std::cout : std::cerr) << "offboard: " << client.message() << "\n";
  if (!client.mission()) return code;  // nothing flown, nothing written
  io::RunDirectory dir(opt.out_dir);
  const offboard::Mission& m = *client.mission();
  FlightSummary s =
      client.trajectory_summary(c.simulation.metrics_start_s, c.simulation.metrics_end_s);
  s.flown_s = client.log().empty() ? 0.0 : client.log().back().t_s;
  s.wall_time_s = wall_s() - wall_start;
  s.realtime_factor = s.flown_s / std::max(s.wall_time_s, 1e-9);
  dir.write("log.csv", io::flight_log_csv(client.log()));
  auto j = io::summary_json(s, "offboard " + connect, io::to_string(c.controller.type),
                            to_string(c.trajectory.heading().mode), code != 0, client.message());
  const offboard::ClientStats& st = client.stats();
  j["offboard"] = {{"exit_code", code},
                   {"vehicle_t0_s", client.vehicle_t0_s()},
                   {"mission_clock", mc.enabled() ? "mocap" : "autopilot"},
                   {"ramp_s", m.ramp_s()},
                   {"trajectory_start_s", m.trajectory_start_s()},
                   {"trajectory_end_s", m.trajectory_end_s()},
                   {"brake_s", m.brake_s()},
                   {"states", st.states},
                   {"setpoints", st.setpoints},
                   {"throttle_clamped", st.throttle_clamped},
                   {"throttle_invalid", st.throttle_invalid},
                   {"timesync_replies", st.timesync_replies},
                   {"max_rtt_s", st.max_rtt_s},
                   {"hover_throttle", st.hover_throttle},
                   {"telemetry_rate_hz", st.telemetry_rate_hz},
                   {"interval_acked", st.interval_acked},
                   {"ramp_slowdown", st.ramp_slowdown},
                   {"stale_states", st.stale_states},
                   {"clock_jumps", st.clock_jumps},
                   {"rejected_states", st.rejected_states},
                   {"clock_offset_s", st.clock_offset_s},
                   {"clock_rate", st.clock_rate},
                   {"clock_resyncs", st.clock_resyncs},
                   {"state_age_mean_s", st.state_age_mean_s},
                   {"state_age_max_s", st.state_age_max_s},
                   {"airborne_at_s", st.airborne_at_s},
                   {"mocap_source", mc.source},
                   {"mocap_poses", st.mocap_poses},
                   {"mocap_dropped", st.mocap_dropped},
                   {"mocap_restarts", st.mocap_restarts},
                   {"mocap_forwarded", st.mocap_forwarded},
                   {"estimate_offset_mean_m", st.estimate_offset_mean_m},
                   {"estimate_offset_max_m", st.estimate_offset_max_m},
                   {"parser_bad_checksum", receiver.stats().bad_checksum},
                   {"parser_false_starts", receiver.stats().false_starts}};
  dir.write("summary.json", j.dump(2) + "\n");
  dir.write("config.yaml", io::dump_config(c));
  dir.commit();
  std::cout << io::summary_table(
      s,
      fmt::format("offboard flight: errors against the reported state, trajectory from {:.2f} "
                  "s on the mission's clock (errors from {:.2f} s)",
                  m.trajectory_start_s(), m.trajectory_start_s() + c.simulation.metrics_start_s));
  std::cout << "wrote " << opt.out_dir << "/log.csv, summary.json, config.yaml\n";
  return code;
}

int run_sitl(const CommonOptions& o, const SitlOptions& opt) {
  const io::Config c = flight::load_config(o.config_paths, o.overrides);
  if (!(opt.speed > 0.0 && opt.speed <= 100.0))
    throw ConfigError(fmt::format("--speed = {} is not allowed: must be in (0, 100]", opt.speed));
  if (!(opt.drop_fraction >= 0.0 && opt.drop_fraction < 1.0))
    throw ConfigError(
        fmt::format("--drop = {} is not allowed: must be in [0, 1)", opt.drop_fraction));
  if (!(opt.duration_s > 0.0 && opt.duration_s <= 1800.0))
    throw ConfigError(
        fmt::format("--duration = {} is not allowed: must be in (0, 1800] s", opt.duration_s));
  const auto autopilot_kind = bridge::parse_autopilot(opt.autopilot);
  if (!autopilot_kind)
    throw ConfigError("--autopilot = '" + opt.autopilot.substr(0, 40) + "' is not allowed: use " +
                      enum_choices<bridge::Autopilot>());
  const bool ardupilot = *autopilot_kind == bridge::Autopilot::kArduPilot;
  sitl::SitlParams p = ardupilot ? sitl::SitlParams::ardupilot() : sitl::SitlParams{};
  if (ardupilot && (opt.failsafe || opt.thrust_curve_factor))
    throw ConfigError(std::string(opt.failsafe ? "--failsafe" : "--thrust-curve") +
                      " is not allowed with --autopilot ardupilot: ArduPilot's GUIDED has no "
                      "setpoint-loss failsafe and linearises its motors itself (MOT_THST_EXPO)");
  if (!ardupilot && opt.guid_options != 0)
    throw ConfigError("--guid-options is not allowed with --autopilot px4: it is ArduPilot's");
  p.spawn_ned_m = parse_spawn(opt.spawn);
  if (opt.setpoint_timeout_s) p.setpoint_timeout_s = *opt.setpoint_timeout_s;
  p.thrust_curve_factor = opt.thrust_curve_factor.value_or(0.0);
  p.guid_options = opt.guid_options;
  const std::string failsafe = opt.failsafe.value_or("hold");
  if (failsafe == "hold")
    p.failsafe_mode = bridge::FlightMode::kHold;
  else if (failsafe == "land")
    p.failsafe_mode = bridge::FlightMode::kLand;
  else
    throw ConfigError("--failsafe = '" + failsafe.substr(0, 40) +
                      "' is not allowed: use hold or land");
  p.ev_ctrl = opt.ev_ctrl;
  if (opt.estimate == "gps") {
    p.estimate = sitl::EstimateDrift::px4_gps(c.simulation.seed);
  } else if (opt.estimate != "exact") {
    throw ConfigError("--estimate = '" + opt.estimate.substr(0, 40) +
                      "' is not allowed: use exact or gps");
  }
  const auto vrpn_frame = parse_enum<bridge::WorldFrame>(opt.vrpn_frame);
  if (!vrpn_frame)
    throw ConfigError("--vrpn-frame = '" + opt.vrpn_frame.substr(0, 40) + "' is not allowed: use " +
                      enum_choices<bridge::WorldFrame>());
  if (opt.vrpn_port < -1 || opt.vrpn_port > 65535)
    throw ConfigError(
        fmt::format("--vrpn = {} is not allowed: use a port in [0, 65535] or -1", opt.vrpn_port));
  if (!(opt.vrpn_rate_hz >= 1.0 && opt.vrpn_rate_hz <= 1000.0))
    throw ConfigError(
        fmt::format("--vrpn-rate = {} is not allowed: must be in [1, 1000] Hz", opt.vrpn_rate_hz));
  if (!mocap::vrpn_name_allowed(opt.vrpn_tracker))
    throw ConfigError("--vrpn-tracker = '" + opt.vrpn_tracker.substr(0, 40) +
                      "' is not allowed: a name of 1 to 99 printable ASCII characters without "
                      "spaces or @");
  sim::SimulationParams simulation = c.simulation;
  simulation.duration_s = opt.duration_s;
  if (opt.out_dir) {
    io::RunDirectory probe(*opt.out_dir);  // refuses a directory it may not replace, first
  }
  sitl::SimulatedAutopilot autopilot(c.vehicle, c.scenario, simulation, p);
  const std::string listen =
      opt.listen.value_or(ardupilot ? "udpin://127.0.0.1:0" : "udpin://127.0.0.1:14580");
  const std::string partner_url =
      opt.partner.value_or(ardupilot ? "udpout://127.0.0.1:14550" : "udpout://127.0.0.1:14540");
  std::optional<bridge::UdpAddress> partner;
  if (partner_url != "none") {
    partner = bridge::parse_udp_address(partner_url);
    if (!partner || partner->listen)
      throw ConfigError("--partner = '" + partner_url.substr(0, 80) +
                        "' is not allowed: use udpout://HOST:PORT (IPv4) or none");
  }
  auto link = bridge::open_link(listen, "--listen");
  std::string where = listen;
  if (auto* udp = dynamic_cast<bridge::UdpLink*>(link.get())) {
    if (partner) udp->set_default_peer(partner->host, partner->port);
    where = fmt::format("udp port {}{}", udp->local_port(),
                        partner ? ", streaming to " + partner_url + " until a peer speaks" : "");
  }
  std::cout << fmt::format(
                   "sitl: {} semantics, listening on {} ({}); vehicle {}, scenario {}, speed x{}, "
                   "drop {}",
                   opt.autopilot, where, listen, c.vehicle.preset, c.scenario.name, opt.speed,
                   opt.drop_fraction)
            << "\n"
            << std::flush;
  std::unique_ptr<mocap::VrpnTrackerServer> vrpn;
  const bridge::FrameAdapter vrpn_adapter = bridge::frame_adapter(*vrpn_frame);
  if (opt.vrpn_port >= 0) {
    vrpn = std::make_unique<mocap::VrpnTrackerServer>(opt.vrpn_tracker, "127.0.0.1",
                                                      static_cast<std::uint16_t>(opt.vrpn_port));
    std::cout << fmt::format("sitl: VRPN tracker {} on port {} ({}, {} Hz): vrpn://{}@127.0.0.1:{}",
                             opt.vrpn_tracker, vrpn->port(), opt.vrpn_frame, opt.vrpn_rate_hz,
                             opt.vrpn_tracker, vrpn->port())
              << "\n"
              << std::flush;
  }
  // The stamps of a lab's VRPN server: its UNIX clock, here at the simulation's rate.
  const double vrpn_epoch_s = std::floor(
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count());
  if (vrpn)
    std::cout << fmt::format("sitl: VRPN stamps: {:.0f} s (UNIX time at boot) + the simulated time",
                             vrpn_epoch_s)
              << "\n"
              << std::flush;
  const long vrpn_every = std::max(1L, std::lround(1.0 / (opt.vrpn_rate_hz * autopilot.tick_s())));
  bridge::MessageSender sender(*link, p.system_id, p.component_id);
  std::mt19937_64 rng(c.simulation.seed ^ 0xD1B54A32D192ED03ull);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto drop = [&] { return opt.drop_fraction > 0.0 && uniform(rng) < opt.drop_fraction; };
  bridge::MessageReceiver receiver(*link);
  std::vector<bridge::Payload> out;
  StopSignals signals;
  const double start = wall_s();
  std::string truth =
      "t_s,p_n_m,p_e_m,p_d_m,v_n_mps,v_e_mps,v_d_mps,roll_rad,pitch_rad,yaw_rad,armed,mode\n";
  std::string events;
  const long truth_every = std::max(1L, std::lround(0.01 / autopilot.tick_s()));
  long ticks = 0;
  while (!signals.stopped() && !autopilot.done()) {
    // Take in what arrived until this tick is due in wall time, then fly the tick.
    const double due = start + autopilot.t_s() / opt.speed;
    for (;;) {
      const double wait = due - wall_s();
      if (!link->wait(std::max(0.0, wait))) {
        if (wall_s() >= due) break;
        continue;
      }
      autopilot.set_steady_clock_s((wall_s() - start) * opt.speed);
      receiver.receive([&](const bridge::MavlinkFrame& f) { autopilot.on_frame(f, out); }, drop);
      if (wall_s() >= due) break;
    }
    if (opt.out_dir && ticks % truth_every == 0) {
      const auto& ss = autopilot.session();
      const EulerAngles e = euler_from_rotation(ss.true_q_ib().toRotationMatrix());
      const Vec3& pt = ss.true_p_ned_m();
      const Vec3& vt = ss.true_v_ned_mps();
      truth += fmt::format(
          "{:.4f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{},{}\n",
          autopilot.t_s(), pt.x(), pt.y(), pt.z(), vt.x(), vt.y(), vt.z(), e.roll_rad, e.pitch_rad,
          e.yaw_rad, autopilot.armed() ? 1 : 0, bridge::to_string(autopilot.mode()));
    }
    if (vrpn) {
      vrpn->poll();
      if (ticks % vrpn_every == 0) {
        const sim::Measurement m = autopilot.mocap_measurement();
        mocap::TrackerPose pose;
        pose.position = bridge::position_world_m(vrpn_adapter, m.x.head<3>());
        pose.q_world_body =
            bridge::q_world_body(vrpn_adapter, Eigen::Quaterniond(rotation_ib(m.attitude)));
        vrpn->publish(vrpn_epoch_s + autopilot.t_s(), pose);
      }
    }
    ++ticks;
    autopilot.step(out);
    sender.send(out, drop);
    for (const sitl::SitlEvent& e : autopilot.events()) {
      const std::string line = fmt::format("sitl: t={:.3f} s: {}", e.t_s, e.text);
      std::cout << line << "\n";
      events += line + "\n";
    }
    if (!autopilot.events().empty()) std::cout << std::flush;
    autopilot.events().clear();
  }
  const auto& s = autopilot.session();
  std::cout << fmt::format(
                   "sitl: stopped at t={:.3f} s; setpoints received {}, rejected {}, datagrams "
                   "dropped in {}; vision fused {}, not fused {}; vehicle at ({:.3f}, {:.3f}, "
                   "{:.3f}) NED, {}, {}",
                   autopilot.t_s(), autopilot.setpoints_received(), autopilot.setpoints_rejected(),
                   receiver.dropped(), autopilot.vision_fused(), autopilot.vision_ignored(),
                   s.true_p_ned_m().x(), s.true_p_ned_m().y(), s.true_p_ned_m().z(),
                   autopilot.armed() ? "armed" : "disarmed", bridge::to_string(autopilot.mode()))
            << "\n";
  if (opt.out_dir) {
    io::RunDirectory dir(*opt.out_dir);
    dir.write("truth.csv", truth);
    dir.write("events.txt", events);
    dir.commit();
  }
  return 0;
}

}  // namespace flatflight::app
