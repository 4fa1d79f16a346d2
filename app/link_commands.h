#pragma once
// `flatflight offboard` and `flatflight sitl`: the MAVLink link to an autopilot and the
// simulated autopilot on the other end (docs/offboard.md).

#include <cstdint>
#include <optional>
#include <string>

#include "commands.h"

namespace flatflight::app {

struct OffboardOptions {
  /// Unset: where the autopilot's SITL sends (link.autopilot): PX4's offboard link from 14580
  /// to 14540 (MAVSDK's default), ArduPilot's (MAVProxy's --out) to 14550.
  std::optional<std::string> connect;
  bool arm = false;
  std::string out_dir = "out/offboard";
};
/// Flies the configured trajectory on the autopilot at `connect`; writes log.csv,
/// summary.json and config.yaml. Exit 0 done, 1 refused or bad input, 4 failsafe.
int run_offboard(const CommonOptions& o, const OffboardOptions& opt);

struct SitlOptions {
  /// px4 or ardupilot: whose semantics (sitl/simulated_autopilot.h).
  std::string autopilot = "px4";
  /// Unset: as PX4 SITL's offboard link, bound to 14580 and streaming to 127.0.0.1:14540 from
  /// boot until a peer speaks; with ardupilot as ArduPilot SITL behind MAVProxy's --out, from a
  /// free port to 127.0.0.1:14550. The first peer is kept ("none": wait for a peer).
  std::optional<std::string> listen, partner;
  double speed = 1.0;          ///< simulated seconds per wall second
  double duration_s = 600.0;   ///< simulated time after which it stops
  double drop_fraction = 0.0;  ///< of datagrams, in and out
  /// PX4 COM_OF_LOSS_T (1 s) or ArduPilot GUID_TIMEOUT (3 s) when unset.
  std::optional<double> setpoint_timeout_s;
  std::optional<std::string> failsafe;        ///< PX4 only; hold when unset
  std::optional<double> thrust_curve_factor;  ///< PX4 only; 0 when unset
  std::uint32_t guid_options = 0;             ///< ArduPilot only
  std::string spawn = "0,0,0";                ///< N,E,D [m], on the ground
  /// PX4 EKF2_EV_CTRL: the external vision fused into the estimate (0: none, PX4's default).
  std::uint32_t ev_ctrl = 0;
  /// The estimate: "gps" (PX4 SITL's GPS and barometer: a bias wandering by up to about a
  /// metre, and settling after boot) or "exact" (the motion capture's measurement).
  std::string estimate = "exact";
  /// Serve the simulated motion capture over VRPN on this TCP (and UDP) port (-1: not).
  int vrpn_port = -1;
  std::string vrpn_tracker = "flatflight";
  std::string vrpn_frame = "z_up";
  double vrpn_rate_hz = 100.0;
  /// Where truth.csv (the true state at 100 Hz, its clock the telemetry's) and events.txt go.
  std::optional<std::string> out_dir;
};
/// Runs the simulated autopilot until SIGINT/SIGTERM or duration_s; prints its events.
int run_sitl(const CommonOptions& o, const SitlOptions& opt);

}  // namespace flatflight::app
