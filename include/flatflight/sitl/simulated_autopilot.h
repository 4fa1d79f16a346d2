#pragma once
// The simulator as a MAVLink vehicle with PX4's offboard semantics (or ArduPilot Copter's
// GUIDED, below), for `flatflight sitl`: the other end of `flatflight offboard` on one machine,
// over real sockets.
//
// What it does, as PX4 does (docs/offboard.md lists what it leaves out):
//  - HEARTBEAT at 1 Hz: MAV_TYPE quadrotor/hexarotor/octorotor, MAV_AUTOPILOT_PX4, the armed
//    flag and the mode as PX4's custom_mode (offboard, AUTO.LOITER = hold, AUTO.LAND = land).
//  - Telemetry from boot, unasked, at the rates of PX4's "onboard" MAVLink mode (the mode of
//    its offboard link; mavlink_main.cpp): ODOMETRY 30 Hz, LOCAL_POSITION_NED 30 Hz,
//    ATTITUDE_QUATERNION 50 Hz, ATTITUDE 100 Hz, ATTITUDE_TARGET 10 Hz, EXTENDED_SYS_STATE
//    5 Hz (the land detector's landed state), TIMESYNC requests 10 Hz; each rate changed by
//    MAV_CMD_SET_MESSAGE_INTERVAL (-1 stops a stream, 0 restores its default). Position,
//    velocity and attitude as the scenario's motion capture measures them (its noise and
//    latency), rates from the gyros (true). As EKF2's output, every state message holds the
//    estimate of its sample, odometry_age_s before it is published; ODOMETRY as EKF2
//    publishes it: velocity in NED (child_frame_id MAV_FRAME_LOCAL_NED), stamped with that
//    sample time in us, while LOCAL_POSITION_NED and the attitude messages carry the
//    publication time in ms: a client mixing the two sees its clock step back, and one taking
//    the ms stamps is off by the age.
//  - TIMESYNC requests answered with its clock; its own requests' replies map the peer's clock
//    to its own (PX4's Timesync, converged after kSyncReplies quick replies: offset and rate).
//  - External vision fused into the estimate as EKF2 does with EKF2_EV_CTRL (ev_ctrl; 0 by
//    default, as PX4's: nothing fused): ODOMETRY with estimator_type VISION, VIO or unknown and
//    frame LOCAL_NED or LOCAL_FRD, and VISION_POSITION_ESTIMATE; PX4 routes an ODOMETRY of
//    estimator_type MOCAP (and ATT_POS_MOCAP) to a topic EKF2 does not read, so they are not
//    fused. A pose is placed at its time stamp mapped through TIMESYNC (before the mapping
//    converged: at its arrival, as PX4's sync_stamp does), set against the estimate there, and
//    pulls the bias with ev_time_constant_s: a stamp later than the capture leaves the
//    estimate lagging by the speed times the difference.
//  - DO_SET_MODE to offboard is refused (MAV_RESULT_TEMPORARILY_REJECTED) unless setpoints
//    have streamed for stream_required_s without a gap of setpoint_timeout_s; hold and land
//    are always accepted; MAV_CMD_NAV_LAND lands. ARM is accepted in hold, or in offboard with
//    setpoints streaming; DISARM only on the ground (or with PX4's force code 21196).
//  - In offboard, SET_ATTITUDE_TARGET flies the vehicle's attitude loop (sim/): the throttle
//    through the thrust curve (1 - f) u + f u^2 of the true largest thrust; PX4's type_mask
//    semantics (0x03: attitude + psi' about world z, turned into body rates; 0x00: the same
//    (PX4's attitude loop writes the rate setpoint, so the roll and pitch rates sent are flown
//    only until its next output: here one tick); 0x07: attitude only; 0x80: body rates only,
//    for a vehicle with a rate loop). No setpoint for setpoint_timeout_s: failsafe to
//    failsafe_mode.
//  - EXTENDED_SYS_STATE's landed state as PX4's land detector gives it: on the ground while
//    disarmed, or armed with a thrust below 0.3 of the weight on the ground; in the air otherwise
//    (a hover thrust on the ground reads in air).
//  - Hold and land fly its own position controller (PID with feed-forward, core/); land
//    descends at land_speed_mps and disarms after 1 s on the ground.
// The vehicle spawns disarmed on a ground plane at spawn_ned_m.
//
// With autopilot = ardupilot, ArduPilot Copter 4.5's semantics instead (read in its sources:
// ArduCopter/GCS_Mavlink.cpp, mode_guided.cpp, mode.cpp, AP_Arming_Copter.cpp,
// land_detector.cpp, libraries/GCS_MAVLink/GCS_Common.cpp, AC_AttitudeControl):
//  - HEARTBEAT: MAV_AUTOPILOT_ARDUPILOTMEGA, base_mode custom | stabilize | manual input (| guided
//    in GUIDED and LOITER, | armed), custom_mode the Copter mode number (boot: STABILIZE 0),
//    system_status STANDBY while landed, else ACTIVE.
//  - Nothing streamed unasked but the heartbeat and a TIMESYNC request every 10 s (SRx_* are 0);
//    SET_MESSAGE_INTERVAL for ATTITUDE, ATTITUDE_QUATERNION, LOCAL_POSITION_NED,
//    ATTITUDE_TARGET and EXTENDED_SYS_STATE, DENIED for ids it has no message for (ODOMETRY);
//    every state message of the current estimate, stamped with the time it is sent in ms.
//  - DO_SET_MODE: param1 with the custom-mode bit (else DENIED), param2 the mode number; GUIDED
//    4, LOITER 5 (hold), LAND 9, STABILIZE 0, any other FAILED; no stream needed. Arming in
//    GUIDED, LOITER or STABILIZE (LAND: FAILED); disarming in the air FAILED unless forced
//    (21196); DISARM_DELAY after arming with idle motors on the ground: disarmed.
//  - SET_ATTITUDE_TARGET only in GUIDED (elsewhere silently dropped; kept while disarmed);
//    dropped with the throttle-ignore bit (0x40) or a quaternion off unit length by 1e-3;
//    0x80: body rates only; otherwise the attitude with each rate not masked as feed-forward,
//    the attitude target turned by those rates every tick until the next message. The thrust:
//    with guid_options bit 3 a fraction of the largest thrust (ArduPilot linearises the motors
//    with MOT_THST_EXPO), divided by the cosine of the tilt (angle_boost); without it a climb
//    rate its own height controller flies. No new target for setpoint_timeout_s (GUID_TIMEOUT):
//    level at the heading, the height held, still GUIDED (no failsafe: FS_GCS_ENABLE is 0).
//  - Take-off on a positive thrust (or climb), the motors spooling up over spool_up_s (the
//    largest thrust ramps up until it reaches the one asked for); landed (its land detector) after
//    1 s on the ground below half the hover thrust, in the air again above it; LAND disarms once
//    landed.
//  - VISION_POSITION_ESTIMATE fused (ev_ctrl's bits as EK3_SRC1_POSXY / POSZ = 6 with VISO_TYPE
//    1), ODOMETRY only in LOCAL_FRD with child BODY_FRD; a pose's stamp mapped by the least
//    offset of the last 100 arrivals (ArduPilot's jitter correction), vision_delay_s earlier.

#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "flatflight/bridge/autopilot_dialect.h"
#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/core/pid_controller.h"
#include "flatflight/sim/simulator.h"

namespace flatflight::sitl {

/// The autopilot's estimate beside the measurement: a position bias that wanders as an EKF's
/// on GPS and a barometer does (PX4 SITL's default: its estimate was off by up to 1 m in the
/// flights of issue 21). Its rate is a Gauss-Markov process (drift_sigma_mps, drift_correlation_s)
/// and the bias leaks back with bias_correlation_s; the reported velocity carries the rate.
/// initial_bias_m: the bias at boot, leaking away with bias_correlation_s (a barometer and GPS
/// settling after boot: PX4's take-off right after boot failed, 25 s later it did not); its
/// leak shows in the reported velocity too. velocity_sigma_mps: a second Gauss-Markov error
/// (velocity_correlation_s) in the reported velocity alone, which the position does not
/// integrate: PX4's EKF2 on SIH's GPS reported a velocity 0.30 m/s rms (0.08 down; over 0.2 s)
/// away from its own position's rate, correlated over about 4 s, where on fused vision it was
/// 0.01. All zero: the estimate is the measurement (an estimator fusing motion capture).
struct EstimateDrift {
  Vec3 initial_bias_m = Vec3::Zero();
  double drift_sigma_mps = 0.0;
  double drift_correlation_s = 5.0;
  double bias_correlation_s = 30.0;
  Vec3 velocity_sigma_mps = Vec3::Zero();  ///< per NED axis
  double velocity_correlation_s = 4.0;
  std::uint64_t seed = 1;

  /// PX4 SITL's EKF2 on GPS and a barometer, as measured against PX4 SIH (`--estimate gps`).
  static EstimateDrift px4_gps(std::uint64_t seed);
};

struct SitlParams {
  /// Whose semantics: PX4's (above) or ArduPilot Copter's (4.5, GUIDED; below).
  bridge::Autopilot autopilot = bridge::Autopilot::kPx4;
  std::uint8_t system_id = 1, component_id = 1;
  Vec3 spawn_ned_m = Vec3::Zero();  ///< on the ground (the ground is at its depth) [m]
  double spawn_heading_rad = 0.0;
  /// Offboard setpoints older than this: failsafe (PX4 COM_OF_LOSS_T, default 1 s) [s].
  double setpoint_timeout_s = 1.0;
  /// How long setpoints must have streamed before offboard mode is accepted [s].
  double stream_required_s = 0.5;
  /// The mode a lost offboard stream leads to (PX4 COM_OBL_RC_ACT: hold or land).
  bridge::FlightMode failsafe_mode = bridge::FlightMode::kHold;
  double thrust_curve_factor = 0.0;  ///< PX4 THR_MDL_FAC, f in [0, 1]
  double land_speed_mps = 0.7;       ///< PX4 MPC_LAND_SPEED
  double yaw_gain_per_s = 2.8;       ///< PX4 MC_YAW_P: heading error of the setpoint to rate
  /// How much older ODOMETRY's estimator sample is than the publication time [s].
  double odometry_age_s = 0.004;
  EstimateDrift estimate;
  /// PX4 EKF2_EV_CTRL: bit 0 fuses external vision's horizontal position, bit 1 its vertical
  /// (bits 2 and 3, velocity and yaw, are taken and change nothing here).
  std::uint32_t ev_ctrl = 0;
  /// How fast fused vision pulls the estimate to itself (about EKF2's response with its default
  /// EKF2_EVP_NOISE 0.1 m and EKF2_ACC_NOISE 0.35 m/s^2) [s].
  double ev_time_constant_s = 0.25;
  /// ArduPilot GUID_OPTIONS: bit 3 (8) takes SET_ATTITUDE_TARGET's thrust as a thrust, else it
  /// is a climb rate (0.5: none; 1: WPNAV_SPEED_UP, 0: WPNAV_SPEED_DN).
  std::uint32_t guid_options = 0;
  /// ArduPilot ATC_ANGLE_BOOST: the thrust divided by the cosine of the tilt.
  bool angle_boost = true;
  double climb_speed_up_mps = 2.5, climb_speed_down_mps = 1.5;  ///< WPNAV_SPEED_UP / _DN
  /// ArduPilot VISO_DELAY_MS: how much older than its (jitter-corrected) arrival a vision pose
  /// is taken to be [s].
  double vision_delay_s = 0.01;
  /// ArduPilot DISARM_DELAY: armed on the ground with the motors idle this long disarms [s].
  double disarm_delay_s = 10.0;
  /// ArduPilot MOT_SPOOL_TIME: from ground idle the largest thrust ramps from 0 to all of it in
  /// this time, until it reaches the thrust asked for (AP_MotorsMulticopter::output_logic) [s].
  double spool_up_s = 0.5;
  std::string validate() const;
  /// ArduPilot Copter's defaults: GUID_TIMEOUT 3 s as the setpoint timeout (no mode change:
  /// level at the current heading, holding the height), no stream needed before GUIDED,
  /// LAND_SPEED 0.5 m/s, an estimate published without age.
  static SitlParams ardupilot();
};

struct SitlEvent {
  double t_s = 0.0;
  std::string text;
};

class SimulatedAutopilot {
 public:
  /// The simulator's simulation section sets the physics rate and seed; its control rate is
  /// replaced by the attitude loop's (setpoints are taken at every attitude-loop tick).
  /// Throws ConfigError for invalid parameters.
  SimulatedAutopilot(const sim::VehicleModel& vehicle, const sim::ScenarioParams& scenario,
                     sim::SimulationParams simulation, const SitlParams& params);
  /// One frame from the link.
  void on_frame(const bridge::MavlinkFrame& frame, std::vector<bridge::Payload>& out);
  /// Flies one tick (1 / attitude.rate_hz) and appends the telemetry that falls due.
  void step(std::vector<bridge::Payload>& out);
  double t_s() const { return t_; }
  /// The time its clock stands for now when it runs behind schedule in wall time (`flatflight
  /// sitl`: the wall time since start times the speed): TIMESYNC is answered with it, as a
  /// flight controller's steady clock would, while the telemetry keeps the stamps of the
  /// simulated samples (older by the lag). Unset (lockstep), the simulated time.
  void set_steady_clock_s(double t_s) { steady_clock_s_ = t_s; }
  double tick_s() const { return tick_s_; }
  bool armed() const { return armed_; }
  bridge::FlightMode mode() const { return mode_; }
  /// Mode changes, arming, failsafes, refusals, with their times; drained by the caller.
  std::vector<SitlEvent>& events() { return events_; }
  const sim::FlightSession& session() const { return *session_; }
  bool done() const { return session_->done(); }
  std::size_t setpoints_received() const { return setpoints_; }
  /// What its motion capture measures now (the scenario's noise and latency), true attitude
  /// apart: what a VRPN server of the lab would stream.
  sim::Measurement mocap_measurement() const { return session_->measurement(); }
  /// The estimate's position error against the measurement (its bias) [m].
  const Vec3& estimate_bias_m() const { return bias_m_; }
  std::size_t vision_fused() const { return vision_fused_; }
  /// Vision poses not fused: ev_ctrl 0, estimator_type MOCAP, an unknown frame, not finite.
  std::size_t vision_ignored() const { return vision_ignored_; }
  bool timesync_converged() const { return sync_replies_ >= kSyncReplies; }
  static constexpr std::size_t kSyncReplies = 3;
  std::size_t setpoints_rejected() const { return rejected_; }

 private:
  void event(const std::string& text);
  void set_mode(bridge::FlightMode m, const std::string& why);
  /// Carries out a command (in the dialect's semantics); its MAV_RESULT.
  std::uint8_t on_command(const bridge::CommandLong& c);
  /// DO_SET_MODE: PX4's main and sub mode, or ArduPilot's mode number.
  std::uint8_t set_mode_px4(const bridge::CommandLong& c);
  std::uint8_t set_mode_ardupilot(const bridge::CommandLong& c);
  void on_setpoint(const bridge::SetAttitudeTarget& s);
  bool streaming() const;
  Command own_controller_command();
  void telemetry(std::vector<bridge::Payload>& out);
  void drift_estimate();
  void on_timesync_reply(const bridge::Timesync& ts);
  /// A vision pose stamped time_usec on the peer's clock.
  void on_vision(std::uint64_t time_usec, const Vec3& p_ned_m);
  /// The peer's time [s] on our clock (its stamp's arrival, t_, until TIMESYNC converged).
  double sync_stamp(double peer_s) const;
  /// What its estimator believes: the measurement with the drifting bias.
  sim::Measurement estimate() const;
  /// The estimate and the gyros at a tick, kept for odometry_age_s (telemetry()).
  struct Sample {
    double t_s;
    sim::Measurement m;
    Vec3 omega_b_radps;
  };
  std::deque<Sample> samples_;

  sim::VehicleModel vehicle_;
  // The firmware's own model of its vehicle (no mismatch), for its hold and land: one mixer
  // pseudo-inverse per session, not one per mode change.
  VehicleParams own_view_;
  SitlParams p_;
  double tick_s_;
  double believed_max_thrust_N_;  // the simulated firmware's, with the scenario's mismatch
  std::unique_ptr<sim::Simulator> simulator_;
  std::unique_ptr<Trajectory> spawn_, target_;
  std::unique_ptr<PositionController> own_;
  std::unique_ptr<sim::FlightSession> session_;
  double t_ = 0.0;
  double steady_clock_s_ = 0.0;
  bool armed_ = false;
  bridge::FlightMode mode_ = bridge::FlightMode::kHold;
  Command setpoint_;
  bool has_setpoint_ = false;
  double t_setpoint_ = -1e9, t_stream_start_ = -1e9, t_on_ground_ = -1e9;
  bool new_setpoint_ = false;
  // A setpoint with attitude and body rates: its raw rates, flown for one tick (on_setpoint).
  Vec3 raw_rates_ = Vec3::Zero();
  bool raw_rates_tick_ = false;
  double own_t0_ = 0.0;
  double heartbeat_next_ = 0.0;
  std::size_t setpoints_ = 0, rejected_ = 0;
  struct Stream {
    std::uint32_t id;
    double default_interval_s;
    double interval_s;  ///< <= 0: stopped
    double next_s;
  };
  std::vector<Stream> streams_;
  std::mt19937_64 drift_rng_;
  Vec3 bias_m_ = Vec3::Zero();
  Vec3 drift_rate_mps_ = Vec3::Zero();  // the Gauss-Markov part of the bias's rate
  Vec3 drift_mps_ = Vec3::Zero();       // the bias's rate (with its leak): in the velocity
  std::mt19937_64 velocity_rng_;
  Vec3 velocity_error_mps_ = Vec3::Zero();  // in the reported velocity only
  std::vector<SitlEvent> events_;
  double thrust_N_ = 0.0;  // the thrust flown at the last tick (0 disarmed)
  // PX4's land detector: below this fraction of the weight the thrust is low (its
  // LNDMC_LOW_T_THR, 0.3 of the hover thrust).
  static constexpr double kLowThrustFraction = 0.3;
  // TIMESYNC: the first and latest quick replies (our clock at the round trip's middle, theirs).
  std::size_t sync_replies_ = 0;
  double sync0_ours_ = 0.0, sync0_theirs_ = 0.0, sync_rate_ = 1.0;
  // The measurement's positions of the last second (vision is set against the estimate there).
  std::deque<std::pair<double, Vec3>> measured_;
  std::size_t vision_fused_ = 0, vision_ignored_ = 0;
  double t_vision_ = -1e9;
  bool told_mocap_type_ = false;

  // ArduPilot (autopilot = ardupilot).
  bool ardupilot() const { return p_.autopilot == bridge::Autopilot::kArduPilot; }
  void on_setpoint_ardupilot(const bridge::SetAttitudeTarget& s);
  /// GUIDED's attitude target flown this tick (its timeout, the take-off, the thrust or climb).
  Command guided_command();
  /// The motors at ground idle: no thrust, level at the estimate's heading, spooled down.
  Command ground_idle();
  void step_ardupilot(std::vector<bridge::Payload>& out);
  /// Flies one tick of o and sends the telemetry due.
  void fly(ControlOutput& o, bool fresh, std::vector<bridge::Payload>& out);
  void update_land_detector();
  struct GuidedTarget {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    bool attitude = true;  // false: body rates only
    Vec3 rates_radps = Vec3::Zero();
    bool use_thrust = false;
    double thrust = 0.0, climb_mps = 0.0;
  } guided_;
  bool guided_angle_ = false;  // GUIDED flies an attitude target (else it holds its position)
  bool told_guided_timeout_ = false;
  double z_target_m_ = 0.0;  // the climb-rate controller's height target
  bool land_complete_ = true;
  double spool_cap_ = 0.0;  // the thrust fraction the spool-up allows (1: spooled up)
  double t_land_maybe_ = -1.0, t_idle_since_ = -1.0;
  std::deque<double> vision_offsets_s_;  // arrival minus stamp, the last 100 poses
};

}  // namespace flatflight::sitl
