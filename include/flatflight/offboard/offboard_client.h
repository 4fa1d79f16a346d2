#pragma once
// The offboard program's logic without its sockets: frames and clock ticks in, messages out.
// `flatflight offboard` runs it over a Link; the tests and the benchmark drive it directly.
//
// Phases (each waits for the autopilot's heartbeat to confirm; a state message is one control
// step, the autopilot's own clock timing the controller):
//   connecting  HEARTBEAT at 1 Hz; the state telemetry of the dialect's one source
//               (telemetry.h) requested by SET_MESSAGE_INTERVAL, repeated every second until
//               the autopilot acknowledged it and the states come at >= 80% of the rate asked
//               (PX4 already streams ODOMETRY at 30 Hz: a state alone does not end this phase);
//               after kRateWait_s of states below that rate it goes on, the rate observed in
//               the stats
//   streaming   setpoints holding the vehicle where it is, for stream_before_mode_s
//   switching   DO_SET_MODE offboard (PX4 OFFBOARD / ArduPilot GUIDED), repeated every 0.5 s
//   arming      with --arm, ARM (repeated); without it, waits arm_wait_s for the pilot
//   flying      the Mission (mission.h): ramp, trajectory, brake, hold, by the flatness
//               controller; refused before it starts when the start is too far or infeasible
//   handover    DO_SET_MODE end_mode (hold or land), setpoints still streaming until it shows
// Failsafes: no state for telemetry_timeout_s (wall clock) from streaming on, a position error
// beyond max_position_error_m, interrupt() (Ctrl-C): DO_SET_MODE failsafe_mode is sent, the
// setpoints stop, exit code kExitFailsafe. The autopilot leaving offboard mode or disarming
// while flying (the pilot took over) ends the same way without the mode request.
//
// Thrust goes out through the thrust curve (bridge/thrust_model.h) with, when enabled, the
// hover throttle estimated from the vertical acceleration (velocity differences over 50 ms).
//
// Motion capture (params.mocap, docs/offboard.md): with a source, its poses are the control
// steps, on the motion-capture system's clock: each through the frame adapter into NED / FRD
// and the velocity filter (mocap/pose_filter.h), then as a state above; the autopilot's own
// states are read (their age, how far its estimate is from the motion capture) but not flown
// on. Each pose also goes to the autopilot's estimator (at most forward_rate_hz), stamped on
// the clock our TIMESYNC answers give, latency_s before it arrived, so PX4 and ArduPilot place
// it in their own time. A pose no newer than the last, or whose clock ran ahead of ours by more
// than TelemetryDecoder::kMaxClockLead_s, is dropped; none for telemetry_timeout_s fails safe.
//
// On the ground (EXTENDED_SYS_STATE's landed state, which PX4 and ArduPilot stream; without
// it, while disarmed; and from arming on the ground until, flying, more than hover thrust was
// sent for kLiftOffThrust_s or the estimate has risen kLiftOff_m, as PX4's land detector says
// "in air" once the thrust nears hover) the hold point follows
// the estimate (as PX4 resets its own setpoint when landed), a mission planned there climbs
// straight up first, the controller's integrators are held at zero and the hover estimator is not
// fed, as PX4 runs its own only in the air: a vehicle on the ground neither moves nor accelerates
// whatever is commanded, and an estimate drifting there would wind the integrators up and teach the
// estimator a hover throttle too low to take off with.

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "flatflight/bridge/autopilot_dialect.h"
#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/bridge/rotor_thrust_history.h"
#include "flatflight/core/flight_log.h"
#include "flatflight/core/position_controller.h"
#include "flatflight/core/vehicle_params.h"
#include "flatflight/mocap/pose_filter.h"
#include "flatflight/mocap/vrpn_protocol.h"
#include "flatflight/offboard/mission.h"
#include "flatflight/offboard/offboard_params.h"
#include "flatflight/offboard/telemetry.h"

namespace flatflight::offboard {

/// Connecting waits this long for the asked telemetry rate before going on [s].
constexpr double kRateWait_s = 3.0;

enum class Phase { kConnecting, kStreaming, kSwitching, kArming, kFlying, kHandover, kDone };
const char* to_string(Phase p);

/// Exit codes of `flatflight offboard` beyond 0 (done) and 1 (refused: an error message).
constexpr int kExitFailsafe = 4;

using Outbox = std::vector<bridge::Payload>;

struct ClientStats {
  std::size_t states = 0;                                              ///< state messages decoded
  std::size_t stale_states = 0, clock_jumps = 0, rejected_states = 0;  ///< dropped (telemetry.h)
  double telemetry_rate_hz = 0.0;  ///< the state rate observed when connecting ended
  bool interval_acked = false;     ///< the autopilot accepted SET_MESSAGE_INTERVAL
  double ramp_slowdown = 1.0;      ///< the part of link.ramp_* the ramp flew (rotor limits)
  double clock_offset_s = 0.0;     ///< the vehicle's clock minus ours, from TIMESYNC
  double clock_rate = 1.0;         ///< the vehicle's seconds per second of ours, from TIMESYNC
  double airborne_at_s = -1.0;     ///< the vehicle's clock when it left the ground (-1: never)
  std::size_t setpoints = 0;       ///< SET_ATTITUDE_TARGET sent
  std::size_t throttle_clamped = 0, throttle_invalid = 0;
  std::size_t timesync_replies = 0;
  std::size_t clock_resyncs = 0;  ///< TIMESYNC mappings started again (a rate not believed)
  double last_rtt_s = 0.0;        ///< round trip of the last TIMESYNC
  double max_rtt_s = 0.0;
  /// The age of each state when it arrived, its stamp mapped to our clock through TIMESYNC
  /// (the offset and the rate of the two clocks: a simulator may run faster than real time):
  /// the estimator's output delay and the link's, which the vehicle's clock alone cannot show.
  /// Counted once two TIMESYNC replies half a second apart gave the rate.
  std::size_t aged_states = 0;
  double state_age_mean_s = 0.0, state_age_max_s = 0.0;
  double hover_throttle = 0.0;  ///< the thrust curve's hover throttle now
  /// Motion capture: poses taken, dropped (no newer than the last, a clock jump, non-finite or
  /// unknown frames), filter restarts (gaps), poses sent to the estimator.
  std::size_t mocap_poses = 0, mocap_dropped = 0, mocap_restarts = 0, mocap_forwarded = 0;
  /// How far the autopilot's estimate is from the motion capture: each autopilot state against
  /// the latest pose when it arrived (both on arrival; the two latencies apart) [m].
  std::size_t compared_states = 0;
  double estimate_offset_mean_m = 0.0, estimate_offset_max_m = 0.0;
};

class HoldPoint;

class OffboardClient {
 public:
  using ControllerFactory = std::function<std::unique_ptr<PositionController>(const Trajectory&)>;
  /// trajectory: flown for duration_s after the ramp (must outlive the client). vehicle: as
  /// the controller believes it (for the thrust curve and the feasibility check). arm: send
  /// ARM. Throws ConfigError for invalid params.
  OffboardClient(const OffboardParams& params, const VehicleParams& vehicle,
                 ControllerFactory make_controller, const Trajectory& trajectory, double duration_s,
                 bool arm);
  ~OffboardClient();

  /// One frame from the link; now_s: the wall clock [s].
  void on_frame(const bridge::MavlinkFrame& frame, double now_s, Outbox& out);
  /// The clock: call at least every 10 ms (heartbeat, repeats, timeouts).
  void on_tick(double now_s, Outbox& out);
  /// A VRPN tracker's pose (in params.mocap.frame, stamped on the server's clock).
  void on_mocap(const mocap::StampedPose& pose, double now_s, Outbox& out);
  /// A frame from a MAVLink mocap bridge: its ODOMETRY (frame_id LOCAL_NED, LOCAL_FRD taken as
  /// NED, or LOCAL_ENU) is a pose; other messages are ignored.
  void on_mocap_frame(const bridge::MavlinkFrame& frame, double now_s, Outbox& out);
  /// Ctrl-C: failsafe.
  void interrupt(Outbox& out);

  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::kDone; }
  /// 0, 1 (refused before the flight) or kExitFailsafe; meaningful once finished().
  int exit_code() const { return exit_code_; }
  /// What happened (why it stopped, or "done").
  const std::string& message() const { return message_; }
  /// Every control step from the start of the ramp, on the mission's clock; errors against
  /// the reported (measured) state.
  const std::vector<LogRow>& log() const { return log_; }
  /// The mission, once flying began (nullptr before).
  const Mission* mission() const { return mission_.get(); }
  /// The autopilot's clock at the mission's t = 0 [s] (its telemetry's time base).
  double vehicle_t0_s() const { return vehicle_t0_; }
  /// Statistics of the trajectory part of the log (from its start + metrics_start_s to its start
  /// + metrics_end_s, NaN: its end, the rest apart; the whole-flight maxima over the ramp and the
  /// stop too).
  FlightSummary trajectory_summary(
      double metrics_start_s,
      double metrics_end_s = std::numeric_limits<double>::quiet_NaN()) const;
  const ClientStats& stats() const { return stats_; }

 private:
  void send(const bridge::Payload& p, Outbox& out) const { out.push_back(p); }
  void on_state(const VehicleState& s, double now_s, Outbox& out);
  void stream_setpoint(const VehicleState& s, Outbox& out);
  /// Builds (and checks) the mission from the vehicle's state; the reason when refused.
  std::string plan_mission(const VehicleState& s);
  void failsafe(const std::string& why, Outbox& out, bool ask_mode = true);
  void finish(int code, const std::string& why);
  void update_hover_estimate(const VehicleState& s);
  /// A pose in NED / FRD on the motion-capture clock: filtered, forwarded, flown.
  void on_mocap_ned(double stamp_s, const Vec3& p_ned_m, const Eigen::Quaterniond& q_ned_frd,
                    double now_s, Outbox& out);
  /// The state rate over the last second of states [Hz] (0 until a second has come).
  double observed_rate_hz() const;
  /// The asked state rate acknowledged and observed (>= 80% of it).
  bool rate_confirmed() const;
  bool on_ground() const;
  /// What the autopilot says: EXTENDED_SYS_STATE's landed state, or disarmed without it.
  bool landed_by_autopilot() const;

  OffboardParams p_;
  VehicleParams vehicle_;
  ControllerFactory make_controller_;
  const Trajectory& trajectory_;
  double duration_s_;
  bool arm_;
  bridge::ThrustCurve thrust_;
  bridge::HoverThrustEstimator estimator_;
  bridge::RotorThrustHistory rotor_thrust_;
  TelemetryDecoder decoder_;
  Phase phase_ = Phase::kConnecting;
  int exit_code_ = 0;
  std::string message_;
  std::string last_ack_;  // the last refusal, for the messages
  std::uint8_t target_system_ = 1, target_component_ = 1;
  bool heard_ = false, armed_ = false;
  bridge::LandedState landed_ = bridge::LandedState::kUndefined;
  bool landed_known_ = false;
  // Stood on the ground when last disarmed, not yet risen kLiftOff_m from its height then.
  bool ground_start_ = false;
  double ground_down_m_ = 0.0;
  double above_hover_since_s_ = -1.0;  // flying, setpoints above the hover throttle since
  static constexpr double kLiftOff_m = 0.1, kLiftOffThrust_s = 0.05;
  // What a ramp from the ground keeps above it once risen to the start's height [m].
  static constexpr double kGroundClearance_m = 0.3;
  // The ramp's limits tried in turn when the rotors cannot fly the ramp at link.ramp_*.
  static constexpr double kRampSlowdowns[] = {1.0, 0.7, 0.5, 0.35, 0.25};
  static constexpr double kGroundThrustFraction = 0.2;  // of the weight, armed on the ground
  std::vector<double> state_times_;  // the vehicle's clock of the last second of states
  double t_first_state_ = -1.0;      // wall clock of the first state
  bridge::FlightMode mode_ = bridge::FlightMode::kOther;
  double t_start_ = 0.0;  // wall clock at construction's first call
  bool clock_started_ = false;
  double t_phase_ = 0.0;       // wall clock when the phase began
  double t_last_state_ = 0.0;  // wall clock of the last state
  double t_heartbeat_ = -1e9, t_request_ = -1e9, t_repeat_ = -1e9, t_timesync_ = -1e9;
  // TIMESYNC's rate from pairs at least this far apart [s]; no state is aged before. The rates
  // believed: a vehicle's clock (1) or a simulator's up to 100 times faster or slower.
  static constexpr double kClockRateSpan_s = 0.5, kMinClockRate = 0.01, kMaxClockRate = 100.0;
  // TIMESYNC's first and latest pairs (our clock since t_start_ at the middle of the round
  // trip, the vehicle's clock then) [s]: the mapping between the clocks.
  double sync0_ours_ = 0.0, sync0_theirs_ = 0.0, sync_ours_ = 0.0, sync_theirs_ = 0.0;
  double sync0_rtt_s_ = 0.0;
  bool synced_ = false;
  // The round trips of the last TIMESYNC replies [s]: a reply slower than their quickest by more
  // than kRttSlack_s places the vehicle's clock too loosely to map it.
  std::array<double, 10> recent_rtt_s_{};
  static constexpr double kRttSlack_s = 0.005;
  double vehicle_t0_ = 0.0;  // the autopilot's clock when the mission began
  std::unique_ptr<HoldPoint> hold_;
  std::unique_ptr<PositionController> hold_controller_;
  std::unique_ptr<Mission> mission_;
  std::unique_ptr<PositionController> controller_;
  std::vector<LogRow> log_;
  // Hover estimator: the velocity-difference window and the integral of the thrust axis's
  // vertical part over it.
  double est_t_ = 0.0, est_vd_ = 0.0, est_tick_t_ = 0.0, est_cos_tilt_ = 1.0;
  double est_cos_integral_ = 0.0;
  bool est_ready_ = false;
  // Motion capture.
  bridge::FrameAdapter mocap_frame_;
  mocap::PoseFilter mocap_filter_;
  mocap::PoseFilter velocity_filter_;  // link.velocity_from_position
  StampOrder mocap_order_;
  double t_forward_ = -1e9;
  Vec3 mocap_last_p_ned_ = Vec3::Zero();
  double vehicle_time_s_ = 0.0;  // the autopilot's clock of its latest state
  ClientStats stats_;
};

}  // namespace flatflight::offboard
