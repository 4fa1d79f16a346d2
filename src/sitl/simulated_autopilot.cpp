#include "flatflight/sitl/simulated_autopilot.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <sstream>

#include "flatflight/core/errors.h"
#include "flatflight/core/feasibility.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/core/validation.h"

namespace flatflight::sitl {
namespace {

using bridge::FlightMode;

constexpr std::uint16_t kPx4ForceDisarm = 21196;

// PX4's "onboard" MAVLink mode, the streams this double knows (mavlink_main.cpp, v1.15+) [Hz].
struct DefaultStream {
  std::uint32_t id;
  double rate_hz;
};
constexpr DefaultStream kPx4OnboardStreams[] = {
    {bridge::Attitude::kId, 100.0},
    {bridge::AttitudeQuaternion::kId, 50.0},
    {bridge::LocalPositionNed::kId, 30.0},
    {bridge::Odometry::kId, 30.0},
    {bridge::AttitudeTargetReport::kId, 10.0},
    {bridge::ExtendedSysState::kId, 5.0},
    {bridge::Timesync::kId, 10.0},
};
// ArduPilot Copter streams nothing unasked (its SRx_* rates default to 0) but a TIMESYNC
// request every 10 s; these are the messages it has (mavlink_id_to_ap_message_id) that this
// double sends.
constexpr DefaultStream kArduPilotStreams[] = {
    {bridge::Attitude::kId, 0.0},         {bridge::AttitudeQuaternion::kId, 0.0},
    {bridge::LocalPositionNed::kId, 0.0}, {bridge::AttitudeTargetReport::kId, 0.0},
    {bridge::ExtendedSysState::kId, 0.0}, {bridge::Timesync::kId, 0.1},
};
constexpr double kLandedDisarm_s = 1.0;
constexpr std::uint16_t kArduPilotForceArm = 2989;
constexpr std::uint8_t kIgnoreThrottle = 0x40;
// ArduPilot's land detector: LAND_DETECTOR_TRIGGER_SEC; the non-take-off throttle (half the
// hover throttle) below which an armed vehicle on the ground counts as landed.
constexpr double kArduPilotLandTrigger_s = 1.0;
constexpr double kArduPilotNonTakeoffFraction = 0.5;
// ArduPilot's height controller in GUIDED's climb-rate mode (PSC_POSZ_P, PSC_VELZ_P).
constexpr double kPosZGain_per_s = 1.0, kVelZGain_per_s = 5.0;
constexpr std::size_t kJitterWindow = 100;  // ArduPilot's JitterCorrection minimum window

// Straight down at a constant speed from p0 to below the ground (the ground stops it).
class Descent final : public Trajectory {
 public:
  Descent(const Vec3& p0, double psi, double speed, double ground_down_m)
      : p0_(p0), psi_(psi), v_(speed), end_(std::max(p0.z(), ground_down_m + 0.3)) {}
  FlatOutput sample(double t) const override {
    FlatOutput y;
    y.t_s = t;
    y.psi_rad = psi_;
    const double d = p0_.z() + v_ * std::max(0.0, t);
    y.p_ned_m = Vec3(p0_.x(), p0_.y(), std::min(d, end_));
    if (t >= 0.0 && d < end_) y.v_ned_mps.z() = v_;
    return y;
  }
  double period_s() const override { return 0.0; }

 private:
  Vec3 p0_;
  double psi_, v_, end_;
};

}  // namespace

std::string SitlParams::validate() const {
  if (!spawn_ned_m.allFinite()) return "spawn_ned_m must be finite";
  if (!estimate.initial_bias_m.allFinite() || estimate.initial_bias_m.norm() > 10.0)
    return "estimate.initial_bias_m must be finite and at most 10 m";
  std::string velocity_sigma;
  for (int i = 0; i < 3 && velocity_sigma.empty(); ++i)
    velocity_sigma = check_range("estimate.velocity_sigma_mps[" + std::to_string(i) + "]",
                                 estimate.velocity_sigma_mps(i), 0.0, 1.0, "must be in [0, 1] m/s");
  return first_error(
      {check_range("setpoint_timeout_s", setpoint_timeout_s, 0.01, 60.0, "must be in [0.01, 60] s"),
       check_range("stream_required_s", stream_required_s, 0.0, 60.0, "must be in [0, 60] s"),
       check_range("thrust_curve_factor", thrust_curve_factor, 0.0, 1.0, "must be in [0, 1]"),
       check_positive("land_speed_mps", land_speed_mps),
       check_nonnegative("yaw_gain_per_s", yaw_gain_per_s),
       check_range("odometry_age_s", odometry_age_s, 0.0, 0.1, "must be in [0, 0.1] s"),
       check_range("estimate.drift_sigma_mps", estimate.drift_sigma_mps, 0.0, 1.0,
                   "must be in [0, 1] m/s"),
       check_range("estimate.drift_correlation_s", estimate.drift_correlation_s, 0.01, 1e4,
                   "must be in [0.01, 1e4] s"),
       check_range("estimate.bias_correlation_s", estimate.bias_correlation_s, 0.01, 1e4,
                   "must be in [0.01, 1e4] s"),
       velocity_sigma,
       check_range("estimate.velocity_correlation_s", estimate.velocity_correlation_s, 0.01, 1e4,
                   "must be in [0.01, 1e4] s"),
       check_range("ev_time_constant_s", ev_time_constant_s, 0.001, 100.0,
                   "must be in [0.001, 100] s"),
       ev_ctrl <= 15 ? std::string()
                     : "ev_ctrl = " + std::to_string(ev_ctrl) + " is not allowed: bits 0-3 (<= 15)",
       failsafe_mode == FlightMode::kHold || failsafe_mode == FlightMode::kLand
           ? std::string()
           : std::string("failsafe_mode must be hold or land"),
       guid_options <= 255 ? std::string()
                           : "guid_options = " + std::to_string(guid_options) +
                                 " is not allowed: bits 0-7 (<= 255)",
       check_positive("climb_speed_up_mps", climb_speed_up_mps),
       check_positive("climb_speed_down_mps", climb_speed_down_mps),
       check_range("vision_delay_s", vision_delay_s, 0.0, 0.25, "must be in [0, 0.25] s"),
       check_range("disarm_delay_s", disarm_delay_s, 0.0, 127.0,
                   "must be in [0, 127] s (0: never)"),
       check_range("spool_up_s", spool_up_s, 0.05, 2.0, "must be in [0.05, 2] s")});
}

SitlParams SitlParams::ardupilot() {
  SitlParams p;
  p.autopilot = bridge::Autopilot::kArduPilot;
  p.setpoint_timeout_s = 3.0;  // GUID_TIMEOUT
  p.stream_required_s = 0.0;
  p.land_speed_mps = 0.5;  // LAND_SPEED
  p.odometry_age_s = 0.0;
  return p;
}

EstimateDrift EstimateDrift::px4_gps(std::uint64_t seed) {
  EstimateDrift d;
  // Issue 21's flights: off by up to 1 m, the height settling after boot; the velocity's own
  // error measured against PX4 SIH (0.30 m/s rms, 0.08 down, over 0.2 s; 1/e after about 4 s).
  d.drift_sigma_mps = 0.05;
  d.initial_bias_m = Vec3(0.0, 0.0, 0.3);
  d.velocity_sigma_mps = Vec3(0.3, 0.3, 0.08);
  d.velocity_correlation_s = 4.0;
  d.seed = seed;
  return d;
}

SimulatedAutopilot::SimulatedAutopilot(const sim::VehicleModel& vehicle,
                                       const sim::ScenarioParams& scenario,
                                       sim::SimulationParams simulation, const SitlParams& params)
    : vehicle_(vehicle),
      own_view_(vehicle.controller_view({})),
      p_(params),
      tick_s_(1.0 / vehicle.attitude.rate_hz),
      believed_max_thrust_N_(vehicle.airframe.max_thrust_N() *
                             (1.0 + scenario.mismatch.kf_fraction)),
      drift_rng_(params.estimate.seed ^ 0x9E3779B97F4A7C15ull),
      bias_m_(params.estimate.initial_bias_m),
      velocity_rng_(params.estimate.seed ^ 0xD1B54A32D192ED03ull) {
  if (auto m = p_.validate(); !m.empty()) throw ConfigError("sitl: " + m);
  simulation.control_rate_hz = vehicle.attitude.rate_hz;
  simulation.metrics_start_s = 0.0;  // no metrics here: the offboard side has the reference
  HoverParams h;
  h.p_ned_m = p_.spawn_ned_m;
  h.heading.psi0_rad = p_.spawn_heading_rad;
  spawn_ = std::make_unique<Hover>(h);
  // The spawn hover is constant: one instant is its whole check. The session's own check would
  // sample the sitl's whole run (86% of the time of a fuzzer's input, a long run's start).
  check_feasible(*spawn_, vehicle.controller_view(scenario.mismatch), 0.0, 0.0, tick_s_);
  simulation.force = true;
  simulator_ = std::make_unique<sim::Simulator>(vehicle, scenario, simulation);
  session_ = std::make_unique<sim::FlightSession>(*simulator_, *spawn_);
  session_->set_ground(p_.spawn_ned_m.z());
  session_->set_logging(false);
  for (const DefaultStream& d : ardupilot() ? std::span<const DefaultStream>(kArduPilotStreams)
                                            : std::span<const DefaultStream>(kPx4OnboardStreams)) {
    const double interval_s = d.rate_hz > 0.0 ? 1.0 / d.rate_hz : 0.0;
    streams_.push_back({d.id, interval_s, interval_s, 0.0});
  }
  set_mode(ardupilot() ? FlightMode::kOther : FlightMode::kHold, "boot");
}

void SimulatedAutopilot::event(const std::string& text) { events_.push_back({t_, text}); }

void SimulatedAutopilot::set_mode(FlightMode m, const std::string& why) {
  if (m != mode_ || !own_) event(std::string("mode ") + bridge::to_string(m) + " (" + why + ")");
  mode_ = m;
  if (m == FlightMode::kOther) return;  // ArduPilot's STABILIZE: no pilot, the throttle at zero
  if (m == FlightMode::kOffboard) {
    if (!ardupilot()) return;
    guided_angle_ = false;  // ArduPilot's GUIDED holds its position until a target comes
  }
  // Hold where it is now; land from there.
  const sim::Measurement s = estimate();
  const Vec3 p = s.x.head<3>();
  if (m != FlightMode::kLand) {
    HoverParams h;
    h.p_ned_m = p;
    h.heading.psi0_rad = s.x(6);
    target_ = std::make_unique<Hover>(h);
  } else {
    target_ = std::make_unique<Descent>(p, s.x(6), p_.land_speed_mps, p_.spawn_ned_m.z());
  }
  PidParams pid = PidParams::tuned(PidParams::kDefaultBandwidth_radps,
                                   PidParams::kDefaultIntegratorAuthority_mps2);
  pid.feed_forward = true;
  own_ = std::make_unique<PidPositionController>(own_view_, pid, *target_);
  own_t0_ = t_;
}

bool SimulatedAutopilot::streaming() const {
  return t_ - t_setpoint_ <= p_.setpoint_timeout_s &&
         t_setpoint_ - t_stream_start_ >= p_.stream_required_s;
}

void SimulatedAutopilot::on_frame(const bridge::MavlinkFrame& f,
                                  std::vector<bridge::Payload>& out) {
  using namespace bridge;
  if (auto c = unpack<CommandLong>(f)) {
    if (c->target_system != p_.system_id) return;
    CommandAck ack;
    ack.command = c->command;
    ack.target_system = f.system_id;
    ack.target_component = f.component_id;
    ack.result = on_command(*c);
    out.push_back(pack(ack));
    return;
  }
  if (auto s = unpack<SetAttitudeTarget>(f)) {
    if (s->target_system != p_.system_id && s->target_system != 0) return;
    if (ardupilot())
      on_setpoint_ardupilot(*s);
    else if (s->target_system == p_.system_id)
      on_setpoint(*s);
    return;
  }
  if (auto o = unpack<Odometry>(f)) {
    if (ardupilot()) {
      // AP_VisualOdom_MAV: only a pose in LOCAL_FRD of a body in BODY_FRD is taken.
      if (o->frame_id == kFrameLocalFrd && o->child_frame_id == kFrameBodyFrd)
        on_vision(o->time_usec, Vec3(o->x_m, o->y_m, o->z_m));
      else
        ++vision_ignored_;
      return;
    }
    // mavlink_receiver.cpp: UNKNOWN, NAIVE, VISION and VIO go to vehicle_visual_odometry, EKF2's
    // external vision; MOCAP to vehicle_mocap_odometry, which EKF2 does not read; others nowhere.
    if (o->estimator_type > kEstimatorVio ||
        (o->frame_id != kFrameLocalNed && o->frame_id != kFrameLocalFrd)) {
      ++vision_ignored_;
      if (o->estimator_type == kEstimatorMocap && !told_mocap_type_) {
        event("ODOMETRY with estimator_type MOCAP: not fused (EKF2 reads VISION)");
        told_mocap_type_ = true;
      }
      return;
    }
    on_vision(o->time_usec, Vec3(o->x_m, o->y_m, o->z_m));
    return;
  }
  if (auto v = unpack<VisionPositionEstimate>(f)) {
    on_vision(v->usec, Vec3(v->x_m, v->y_m, v->z_m));
    return;
  }
  if (auto ts = unpack<Timesync>(f)) {
    if (ts->tc1_ns != 0) {
      on_timesync_reply(*ts);
      return;
    }
    Timesync reply;
    // A flight controller's clock runs on steadily; a simulation behind its schedule (a loaded
    // machine) has not yet reached the time it stands for, and answering with it would map the
    // peer's clock onto the stall.
    reply.tc1_ns = static_cast<std::int64_t>(std::max(t_, steady_clock_s_) * 1e9);
    reply.ts1_ns = ts->ts1_ns;
    reply.target_system = f.system_id;
    reply.target_component = f.component_id;
    out.push_back(pack(reply));
  }
}

namespace {
// A COMMAND_LONG parameter that stands for a whole number in [0, hi]: the number, or nothing for
// NaN, infinity, a fraction or a value out of range (converting those to an integer type is
// undefined behaviour; PX4 rounds its own way, and a test double must not guess).
std::optional<std::uint32_t> whole(float p, double hi) {
  const double x = p;
  if (!(x >= 0.0 && x <= hi) || x != std::floor(x)) return std::nullopt;
  return static_cast<std::uint32_t>(x);
}
}  // namespace

std::uint8_t SimulatedAutopilot::on_command(const bridge::CommandLong& c) {
  using namespace bridge;
  switch (c.command) {
    case kCmdDoSetMode:
      return ardupilot() ? set_mode_ardupilot(c) : set_mode_px4(c);
    case kCmdNavLand:
      set_mode(FlightMode::kLand, "MAV_CMD_NAV_LAND");
      return kResultAccepted;
    case kCmdComponentArmDisarm: {
      const bool arm = c.param[0] > 0.5f;
      if (arm && !armed_) {
        if (ardupilot()) {
          // Mode::allows_arming: not in LAND (unless forced, which skips arm_checks).
          if (mode_ == FlightMode::kLand &&
              whole(c.param[1], 1e6) != std::optional<std::uint32_t>(kArduPilotForceArm)) {
            event("arming refused: LAND does not allow arming");
            return kResultFailed;
          }
        } else if (mode_ == FlightMode::kOffboard && !streaming()) {
          event("arming refused: offboard without a setpoint stream");
          return kResultTemporarilyRejected;
        }
        armed_ = true;
        t_idle_since_ = t_;
        // The hold target becomes where it is now (ArduPilot's STABILIZE has none).
        if (mode_ != FlightMode::kOther) set_mode(mode_, "armed");
        event("armed");
      } else if (!arm && armed_) {
        // Both refuse in the air (PX4 DENIED by its land detector, ArduPilot FAILED while not
        // land_complete) unless forced with 21196.
        const bool in_air = ardupilot() ? !land_complete_ : !session_->on_ground();
        if (in_air && whole(c.param[1], 1e6) != std::optional<std::uint32_t>(kPx4ForceDisarm)) {
          event("disarm refused: in the air");
          return ardupilot() ? kResultFailed : kResultDenied;
        }
        armed_ = false;
        event("disarmed (commanded)");
      }
      return kResultAccepted;
    }
    case kCmdSetMessageInterval: {
      // param2: the interval [us]; -1 stops the stream, 0 restores its default (MAVLink).
      const auto id = whole(c.param[0], 16777215);  // a 24-bit message id
      if (!id) return kResultDenied;
      const double us = c.param[1];
      auto it = std::find_if(streams_.begin(), streams_.end(),
                             [&](const Stream& s) { return s.id == *id; });
      // A message it does not send, or a bad interval: PX4 UNSUPPORTED, ArduPilot DENIED ("No
      // ap_message for mavlink id").
      if (it == streams_.end() || !std::isfinite(us) || (us < 0.0 && us != -1.0))
        return ardupilot() ? kResultDenied : kResultUnsupported;
      // At most one a tick (ArduPilot: one per 3 ms, its 400 Hz loop).
      const double min_interval_s = ardupilot() ? std::max(0.003, tick_s_) : tick_s_;
      it->interval_s = us < 0.0    ? 0.0
                       : us == 0.0 ? it->default_interval_s
                                   : std::max(us * 1e-6, min_interval_s);
      it->next_s = t_;
      return kResultAccepted;
    }
    default:
      return kResultUnsupported;
  }
}

std::uint8_t SimulatedAutopilot::set_mode_px4(const bridge::CommandLong& c) {
  using namespace bridge;
  const auto base = whole(c.param[0], 255), main = whole(c.param[1], 255),
             sub = whole(c.param[2], 255);
  if (!base || !main || !sub) return kResultDenied;
  Heartbeat probe;
  probe.custom_mode = (*main << 16) | (*sub << 24);
  const FlightMode m = flight_mode(Autopilot::kPx4, probe);
  if (m == FlightMode::kOther || !(*base & kModeFlagCustomModeEnabled)) return kResultUnsupported;
  if (m == FlightMode::kOffboard && !streaming()) {
    event("offboard refused: no setpoint stream (" +
          std::string(has_setpoint_ ? "stream too short or stale" : "none received") + ")");
    return kResultTemporarilyRejected;
  }
  set_mode(m, "commanded");
  return kResultAccepted;
}

std::uint8_t SimulatedAutopilot::set_mode_ardupilot(const bridge::CommandLong& c) {
  using namespace bridge;
  // GCS_MAVLINK::_set_mode_common: the custom-mode bit, then Copter::set_mode.
  const auto base = whole(c.param[0], 255), number = whole(c.param[1], 1e6);
  if (!base || !(*base & kModeFlagCustomModeEnabled)) return kResultDenied;
  if (!number) return kResultFailed;
  FlightMode m = FlightMode::kOther;
  if (*number == kArduCopterModeGuided)
    m = FlightMode::kOffboard;
  else if (*number == kArduCopterModeLoiter)
    m = FlightMode::kHold;
  else if (*number == kArduCopterModeLand)
    m = FlightMode::kLand;
  else if (*number != kArduCopterModeStabilize)
    return kResultFailed;  // a mode this double does not fly
  set_mode(m, "commanded");
  return kResultAccepted;
}

void SimulatedAutopilot::on_setpoint_ardupilot(const bridge::SetAttitudeTarget& s) {
  using namespace bridge;
  if (mode_ != FlightMode::kOffboard) return;  // not in GUIDED: dropped without a word
  const auto reject = [&](const std::string& why) {
    ++rejected_;
    event("setpoint rejected: " + why);
  };
  if (s.type_mask & kIgnoreThrottle) return reject("the throttle-ignore bit");
  GuidedTarget g;
  g.attitude = !(s.type_mask & kIgnoreAttitude);
  const Eigen::Quaterniond q(s.q[0], s.q[1], s.q[2], s.q[3]);
  if (g.attitude) {
    // Quaternion::is_unit_length: |norm^2 - 1| < 1e-3.
    if (!(std::abs(q.squaredNorm() - 1.0) < 1e-3)) return reject("quaternion not of unit length");
    g.q = q.normalized();
  } else if (vehicle_.attitude.type != sim::AttitudeControllerParams::Type::kQuaternion) {
    return reject("body rates only, but this vehicle has no rate-loop interface");
  }
  for (int i = 0; i < 3; ++i) {
    const float r = i == 0   ? s.body_roll_rate_radps
                    : i == 1 ? s.body_pitch_rate_radps
                             : s.body_yaw_rate_radps;
    if (!(s.type_mask & (1u << i))) g.rates_radps(i) = r;  // a masked rate is zero
  }
  if (!g.rates_radps.allFinite()) return reject("body rates not finite");
  // ArduPilot's constrain_float takes a NaN to the middle of the range.
  const auto constrain = [](double x, double lo, double hi) {
    return std::isnan(x) ? 0.5 * (lo + hi) : std::clamp(x, lo, hi);
  };
  g.use_thrust = (p_.guid_options & 8u) != 0;
  if (g.use_thrust) {
    g.thrust = constrain(s.thrust, -1.0, 1.0);
  } else {
    const double t = constrain(s.thrust, 0.0, 1.0);
    g.climb_mps = t >= 0.5 ? (t - 0.5) * 2.0 * p_.climb_speed_up_mps
                           : -(0.5 - t) * 2.0 * p_.climb_speed_down_mps;
  }
  // angle_control_start: the height controller starts where the vehicle is.
  if (!guided_angle_ || (guided_.use_thrust && !g.use_thrust)) z_target_m_ = estimate().x(2);
  guided_ = g;
  guided_angle_ = true;
  told_guided_timeout_ = false;
  t_setpoint_ = t_;
  ++setpoints_;
}

Command SimulatedAutopilot::guided_command() {
  // GUIDED's position hold: on the ground the motors idle.
  if (!guided_angle_) return land_complete_ ? ground_idle() : own_controller_command();
  const sim::Measurement m = estimate();
  Command c;
  c.mode = CommandMode::kAttitudeRates;
  if (t_ - t_setpoint_ > p_.setpoint_timeout_s) {
    if (!told_guided_timeout_) {
      std::ostringstream s;
      s.precision(3);
      s << "guided timeout: no attitude target for " << t_ - t_setpoint_
        << " s (setpoint_timeout_s = " << p_.setpoint_timeout_s
        << "): level at the heading, holding the height";
      event(s.str());
      told_guided_timeout_ = true;
    }
    const EulerAngles e = euler_from_rotation(guided_.q.toRotationMatrix());
    guided_.q =
        Eigen::Quaterniond(Eigen::AngleAxisd(guided_.attitude ? e.yaw_rad : m.x(6), Vec3::UnitZ()));
    guided_.attitude = true;
    guided_.rates_radps.setZero();
    if (guided_.use_thrust) {
      guided_.use_thrust = false;
      z_target_m_ = m.x(2);
    }
    guided_.climb_mps = 0.0;
  }
  const bool positive = guided_.use_thrust ? guided_.thrust > 0.0 : guided_.climb_mps > 0.0;
  if (land_complete_ && !positive) return ground_idle();  // make_safe_ground_handling
  const double cos_tilt = std::cos(m.attitude.roll_rad) * std::cos(m.attitude.pitch_rad);
  if (guided_.attitude) {
    c.q_ib = guided_.q;
    // input_quaternion: the target turns by the body rates every loop until the next message.
    const Vec3 turn = guided_.rates_radps * tick_s_;
    if (turn.norm() > 0.0)
      guided_.q =
          (guided_.q * Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())))
              .normalized();
    const EulerAngles e = euler_from_rotation(c.q_ib.toRotationMatrix());
    c.roll_rad = e.roll_rad;
    c.pitch_rad = e.pitch_rad;
    const double heading_error = wrap_angle(e.yaw_rad - m.x(6));
    c.yaw_rate_radps = guided_.rates_radps.z() + p_.yaw_gain_per_s * heading_error *
                                                     std::cos(e.roll_rad) * std::cos(e.pitch_rad);
  } else {
    c.mode = CommandMode::kRates;
    c.q_ib = Eigen::Quaterniond(rotation_ib(m.attitude));
  }
  c.omega_b_radps = guided_.rates_radps;
  if (vehicle_.attitude.type != sim::AttitudeControllerParams::Type::kQuaternion)
    c.mode = CommandMode::kAttitudeYawRate;
  const auto spooled = [&](double thrust_N) {
    // SPOOLING_UP: the largest thrust ramps by tick / spool_up_s until it reaches the thrust
    // asked for, then the motors are unlimited.
    if (spool_cap_ < 1.0) {
      spool_cap_ = std::min(1.0, spool_cap_ + tick_s_ / p_.spool_up_s);
      if (spool_cap_ * believed_max_thrust_N_ >= thrust_N) spool_cap_ = 1.0;
    }
    return std::min(thrust_N, spool_cap_ * believed_max_thrust_N_);
  };
  if (guided_.use_thrust) {
    // set_throttle_out with the angle boost; the motors take [0, 1] of the largest thrust.
    const double boost =
        p_.angle_boost ? bridge::thrust_boost(bridge::Autopilot::kArduPilot, cos_tilt) : 1.0;
    c.thrust_N = spooled(believed_max_thrust_N_ * std::clamp(guided_.thrust * boost, 0.0, 1.0));
  } else {
    // set_pos_target_z_from_climb_rate_cm and the height controller (P on the height, P on the
    // climb rate, the weight fed forward, divided by the tilt's cosine).
    z_target_m_ -= guided_.climb_mps * tick_s_;
    const double v_down = -guided_.climb_mps + kPosZGain_per_s * (z_target_m_ - m.x(2));
    const double a_down = kVelZGain_per_s * (v_down - m.x(5));
    c.thrust_N = spooled(std::clamp(
        vehicle_.body.mass_kg * (vehicle_.body.gravity_mps2 - a_down) / std::max(cos_tilt, 0.1),
        0.0, believed_max_thrust_N_));
  }
  return c;
}

void SimulatedAutopilot::update_land_detector() {
  const double weight_N = vehicle_.body.mass_kg * vehicle_.body.gravity_mps2;
  if (!armed_) {
    land_complete_ = true;
    t_land_maybe_ = -1.0;
    return;
  }
  const bool low = thrust_N_ < kArduPilotNonTakeoffFraction * weight_N;
  if (land_complete_) {
    if (!low) land_complete_ = false;  // the throttle above the non-take-off throttle
    t_land_maybe_ = -1.0;
    return;
  }
  if (!(session_->on_ground() && low)) {
    t_land_maybe_ = -1.0;
  } else if (t_land_maybe_ < 0.0) {
    t_land_maybe_ = t_;
  } else if (t_ - t_land_maybe_ >= kArduPilotLandTrigger_s) {
    land_complete_ = true;
    event("landed (land detector)");
  }
}

void SimulatedAutopilot::on_setpoint(const bridge::SetAttitudeTarget& s) {
  using namespace bridge;
  const Eigen::Quaterniond q = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]);
  const Vec3 rates(s.body_roll_rate_radps, s.body_pitch_rate_radps, s.body_yaw_rate_radps);
  if (!(q.coeffs().allFinite() && q.norm() > 0.5 && rates.allFinite() && std::isfinite(s.thrust) &&
        s.thrust >= 0.0f && s.thrust <= 1.0f)) {
    ++rejected_;
    event("setpoint rejected: not finite or thrust outside [0, 1]");
    return;
  }
  const Eigen::Quaterniond qn = q.normalized();
  const EulerAngles e = euler_from_rotation(qn.toRotationMatrix());
  Command c;
  const double f = p_.thrust_curve_factor, u = s.thrust;
  // The throttle makes the true largest thrust's fraction k(u); the simulated mixer turns newtons
  // into rotor speeds with the firmware's belief of the rotor constant, so it is asked for the
  // believed newtons of that throttle.
  c.thrust_N = believed_max_thrust_N_ * bridge::thrust_fraction(u, f);
  c.roll_rad = e.roll_rad;
  c.pitch_rad = e.pitch_rad;
  c.q_ib = qn;
  const std::uint8_t m =
      s.type_mask & (kIgnoreRollRate | kIgnorePitchRate | kIgnoreYawRate | kIgnoreAttitude);
  const sim::Measurement now = estimate();
  const double heading_error = wrap_angle(e.yaw_rad - now.x(6));
  const bool quaternion_loop =
      vehicle_.attitude.type == sim::AttitudeControllerParams::Type::kQuaternion;
  Vec3 omega = Vec3::Zero();
  if (m == kIgnoreAttitude) {
    if (!quaternion_loop) {
      ++rejected_;
      event("setpoint rejected: body rates only, but this vehicle has no rate-loop interface");
      return;
    }
    c.mode = CommandMode::kRates;
    omega = rates;
  } else if (m == (kIgnoreRollRate | kIgnorePitchRate)) {
    // PX4: the yaw rate is psi' about world z: its part along each body axis, R^T e_z psi'.
    omega = qn.conjugate() * Vec3(0.0, 0.0, rates.z());
    c.mode = CommandMode::kAttitudeRates;
  } else if (m == 0) {
    // PX4 publishes both: the attitude setpoint, its yaw rate as the move rate about world z,
    // and the body rates as a rate setpoint, which its rate loop flies until the attitude
    // loop's next output replaces it (mavlink_receiver.cpp, mc_att_control): here one tick.
    omega = qn.conjugate() * Vec3(0.0, 0.0, rates.z());
    c.mode = CommandMode::kAttitudeRates;
    raw_rates_ = rates;
    raw_rates_tick_ = true;
  } else if (m == (kIgnoreRollRate | kIgnorePitchRate | kIgnoreYawRate)) {
    c.mode = CommandMode::kAttitudeRates;
  } else {
    ++rejected_;
    event("setpoint rejected: type_mask " + std::to_string(s.type_mask) + " not flown");
    return;
  }
  c.omega_b_radps = omega;
  // The paper's yaw-rate interface (Euler cascade): r, with PX4's heading P term.
  c.yaw_rate_radps =
      omega.z() + p_.yaw_gain_per_s * heading_error * std::cos(e.roll_rad) * std::cos(e.pitch_rad);
  if (!quaternion_loop) c.mode = CommandMode::kAttitudeYawRate;
  if (t_ - t_setpoint_ > p_.setpoint_timeout_s) t_stream_start_ = t_;
  t_setpoint_ = t_;
  setpoint_ = c;
  has_setpoint_ = new_setpoint_ = true;
  ++setpoints_;
}

Command SimulatedAutopilot::own_controller_command() {
  own_->report_actuator_saturation(session_->mixer_saturated());
  const sim::Measurement m = estimate();
  return own_->step_with_attitude(t_ - own_t0_, m.x, m.attitude).command;
}

void SimulatedAutopilot::step(std::vector<bridge::Payload>& out) {
  if (session_->done()) return;
  if (ardupilot()) {
    step_ardupilot(out);
    return;
  }
  if (mode_ == FlightMode::kOffboard && armed_ && t_ - t_setpoint_ > p_.setpoint_timeout_s) {
    std::ostringstream s;
    s.precision(3);
    s << "failsafe: offboard setpoints lost for " << t_ - t_setpoint_
      << " s (setpoint_timeout_s = " << p_.setpoint_timeout_s << ")";
    event(s.str());
    set_mode(p_.failsafe_mode, "failsafe");
  }
  ControlOutput o;
  bool fresh = true;
  if (!armed_) {
    o.command.thrust_N = 0.0;  // motors idle
  } else if (mode_ == FlightMode::kOffboard) {
    o.command = setpoint_;
    fresh = new_setpoint_;
    if (raw_rates_tick_ && new_setpoint_) {
      o.command.mode = CommandMode::kRates;
      o.command.omega_b_radps = raw_rates_;
    }
    raw_rates_tick_ = new_setpoint_ = false;
  } else {
    o.command = own_controller_command();
  }
  if (armed_ && mode_ == FlightMode::kLand) {
    if (!session_->on_ground()) t_on_ground_ = t_;
    if (t_ - t_on_ground_ >= kLandedDisarm_s) {
      armed_ = false;
      event("landed: disarmed");
    }
  }
  fly(o, fresh, out);
}

void SimulatedAutopilot::fly(ControlOutput& o, bool fresh, std::vector<bridge::Payload>& out) {
  o.x_ref = session_->measurement().x;  // the reference is the offboard side's, not known here
  thrust_N_ = armed_ ? o.command.thrust_N : 0.0;
  telemetry(out);
  session_->step(o, fresh);
  t_ = session_->t_s();
  if (session_->done())
    event(session_->divergence().empty() ? "simulation ended: its duration flown"
                                         : "simulation ended: " + session_->divergence());
}

Command SimulatedAutopilot::ground_idle() {
  Command c;
  c.thrust_N = 0.0;
  c.q_ib = Eigen::Quaterniond(Eigen::AngleAxisd(estimate().x(6), Vec3::UnitZ()));
  spool_cap_ = 0.0;  // the next take-off spools up again
  return c;
}

void SimulatedAutopilot::step_ardupilot(std::vector<bridge::Payload>& out) {
  ControlOutput o;
  if (!armed_ || mode_ == FlightMode::kOther) {
    o.command = ground_idle();  // disarmed, or STABILIZE with no pilot's throttle
  } else if (mode_ == FlightMode::kOffboard) {
    o.command = guided_command();
  } else if (land_complete_ || (mode_ == FlightMode::kLand && session_->on_ground())) {
    o.command = ground_idle();  // LOITER and LAND on the ground (LAND: touched down)
  } else {
    o.command = own_controller_command();
  }
  setpoint_ = o.command;
  fly(o, true, out);
  update_land_detector();
  if (!armed_) return;
  if (mode_ == FlightMode::kLand && land_complete_) {
    armed_ = false;
    event("landed: disarmed");
    return;
  }
  // Copter::auto_disarm_check: landed with the motors idle for DISARM_DELAY.
  if (!(land_complete_ && thrust_N_ <= 0.0)) {
    t_idle_since_ = t_;
  } else if (p_.disarm_delay_s > 0.0 && t_ - t_idle_since_ >= p_.disarm_delay_s) {
    armed_ = false;
    event("disarmed: idle on the ground for disarm_delay_s");
  }
}

void SimulatedAutopilot::on_timesync_reply(const bridge::Timesync& ts) {
  const double sent = static_cast<double>(ts.ts1_ns) * 1e-9;
  const double rtt = t_ - sent;
  if (!(rtt >= 0.0 && rtt < 0.02)) return;  // PX4 takes only quick round trips
  const double ours = 0.5 * (sent + t_), theirs = static_cast<double>(ts.tc1_ns) * 1e-9;
  if (sync_replies_ == 0) {
    sync0_ours_ = ours, sync0_theirs_ = theirs;
  } else if (ours - sync0_ours_ > 0.5) {
    const double rate = (theirs - sync0_theirs_) / (ours - sync0_ours_);
    if (rate > 0.01 && rate < 100.0) {
      sync_rate_ = rate;
    } else {  // the peer's clock restarted: map it again
      sync_replies_ = 0;
      sync0_ours_ = ours, sync0_theirs_ = theirs;
      sync_rate_ = 1.0;
    }
  }
  ++sync_replies_;
}

double SimulatedAutopilot::sync_stamp(double peer_s) const {
  if (!timesync_converged()) return t_;
  return sync0_ours_ + (peer_s - sync0_theirs_) / sync_rate_;
}

void SimulatedAutopilot::on_vision(std::uint64_t time_usec, const Vec3& p) {
  if (p_.ev_ctrl == 0 || !p.allFinite() || measured_.empty()) {
    ++vision_ignored_;
    return;
  }
  // The estimate at the pose's time: the measurement then, with today's bias. PX4 places a pose
  // at its stamp through TIMESYNC; ArduPilot maps the stamp by the least offset of the recent
  // arrivals (JitterCorrection: a pose's clock may be any) and takes VISO_DELAY_MS off.
  const double stamp_s = static_cast<double>(time_usec) * 1e-6;
  double t_b;
  if (ardupilot()) {
    vision_offsets_s_.push_back(t_ - stamp_s);
    if (vision_offsets_s_.size() > kJitterWindow) vision_offsets_s_.pop_front();
    t_b = stamp_s + *std::min_element(vision_offsets_s_.begin(), vision_offsets_s_.end()) -
          p_.vision_delay_s;
  } else {
    t_b = sync_stamp(stamp_s);
  }
  t_b = std::min(t_b, t_);
  auto it =
      std::lower_bound(measured_.begin(), measured_.end(), t_b,
                       [](const std::pair<double, Vec3>& m, double t) { return m.first < t; });
  if (it == measured_.end()) --it;
  const Vec3 innovation = p - (it->second + bias_m_);
  const double dt = std::clamp(t_ - t_vision_, 0.0, 0.1);
  t_vision_ = t_;
  const double k = 1.0 - std::exp(-dt / p_.ev_time_constant_s);
  Vec3 gain = Vec3::Zero();
  if (p_.ev_ctrl & 1u) gain.head<2>().setConstant(k);
  if (p_.ev_ctrl & 2u) gain.z() = k;
  bias_m_ += gain.cwiseProduct(innovation);
  drift_rate_mps_ -= gain.cwiseProduct(drift_rate_mps_);
  velocity_error_mps_ -= gain.cwiseProduct(velocity_error_mps_);  // EKF2's velocity follows too
  ++vision_fused_;
}

sim::Measurement SimulatedAutopilot::estimate() const {
  sim::Measurement m = session_->measurement();
  m.x.head<3>() += bias_m_;
  m.x.segment<3>(3) += drift_mps_ + velocity_error_mps_;
  return m;
}

void SimulatedAutopilot::drift_estimate() {
  const EstimateDrift& d = p_.estimate;
  // Exact discretisation of a Gauss-Markov process x' = -x / tau + w of stationary sigma.
  const auto gauss_markov = [this](Vec3& x, const Vec3& sigma, double tau_s, std::mt19937_64& rng) {
    const double phi = std::exp(-tick_s_ / tau_s), kick = std::sqrt(1.0 - phi * phi);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < 3; ++i) x(i) = phi * x(i) + sigma(i) * kick * n(rng);
  };
  if (!d.velocity_sigma_mps.isZero())
    gauss_markov(velocity_error_mps_, d.velocity_sigma_mps, d.velocity_correlation_s,
                 velocity_rng_);
  if (d.drift_sigma_mps <= 0.0 && bias_m_.isZero()) return;
  // The bias integrates its Gauss-Markov rate and leaks back.
  if (d.drift_sigma_mps > 0.0)
    gauss_markov(drift_rate_mps_, Vec3::Constant(d.drift_sigma_mps), d.drift_correlation_s,
                 drift_rng_);
  drift_mps_ = drift_rate_mps_ - bias_m_ / d.bias_correlation_s;  // the bias's rate
  bias_m_ += tick_s_ * drift_mps_;
}

void SimulatedAutopilot::telemetry(std::vector<bridge::Payload>& out) {
  using namespace bridge;
  drift_estimate();
  // The published estimate is the newest sample at least odometry_age_s old (EKF2's output
  // predictor at its IMU sample, published after it).
  samples_.push_back({t_, estimate(), session_->true_omega_b_radps()});
  measured_.emplace_back(t_, session_->measurement().x.head<3>());
  while (measured_.front().first < t_ - 1.0) measured_.pop_front();
  while (samples_.size() > 1 && samples_[1].t_s <= t_ - p_.odometry_age_s + 1e-9)
    samples_.pop_front();
  const Sample& sample = samples_.front();
  const sim::Measurement& m = sample.m;
  const Eigen::Quaterniond q(rotation_ib(m.attitude));
  const Vec3& w = sample.omega_b_radps;
  const auto usec = static_cast<std::uint64_t>(std::llround(t_ * 1e6));
  const auto sample_usec = static_cast<std::uint64_t>(std::llround(sample.t_s * 1e6));
  const auto ms = static_cast<std::uint32_t>(usec / 1000);
  const std::array<float, 4> qf = {static_cast<float>(q.w()), static_cast<float>(q.x()),
                                   static_cast<float>(q.y()), static_cast<float>(q.z())};
  if (heartbeat_next_ <= t_ + 1e-9) {
    Heartbeat hb;
    const int n = static_cast<int>(vehicle_.airframe.rotors.size());
    hb.type = n == 4 ? 2 : n == 6 ? 13 : n == 8 ? 14 : 2;
    hb.base_mode = kModeFlagCustomModeEnabled | (armed_ ? kModeFlagArmed : 0);
    if (ardupilot()) {
      hb.autopilot = 3;  // MAV_AUTOPILOT_ARDUPILOTMEGA
      // GCS_MAVLINK_Copter::base_mode: stabilize (16) and manual input (64) always, guided (8)
      // in the modes that take guided commands.
      hb.base_mode |= 16 | 64;
      if (mode_ == FlightMode::kOffboard || mode_ == FlightMode::kHold) hb.base_mode |= 8;
      hb.custom_mode = mode_ == FlightMode::kOther ? kArduCopterModeStabilize
                                                   : custom_mode(Autopilot::kArduPilot, mode_);
      hb.system_status = land_complete_ ? 3 : 4;  // STANDBY while landed
    } else {
      hb.autopilot = 12;  // MAV_AUTOPILOT_PX4
      hb.custom_mode = custom_mode(Autopilot::kPx4, mode_);
      hb.system_status = armed_ ? 4 : 3;  // ACTIVE, STANDBY
    }
    out.push_back(pack(hb));
    heartbeat_next_ += 1.0;
  }
  for (Stream& s : streams_) {
    if (s.interval_s <= 0.0 || s.next_s > t_ + 1e-9) continue;
    s.next_s += s.interval_s;
    if (s.next_s <= t_) s.next_s = t_ + s.interval_s;
    if (s.id == Odometry::kId) {
      Odometry o;
      o.time_usec = sample_usec;
      o.x_m = static_cast<float>(m.x(0));
      o.y_m = static_cast<float>(m.x(1));
      o.z_m = static_cast<float>(m.x(2));
      o.q = qf;
      o.vx_mps = static_cast<float>(m.x(3));
      o.vy_mps = static_cast<float>(m.x(4));
      o.vz_mps = static_cast<float>(m.x(5));
      o.rollspeed_radps = static_cast<float>(w.x());
      o.pitchspeed_radps = static_cast<float>(w.y());
      o.yawspeed_radps = static_cast<float>(w.z());
      o.frame_id = 1;        // MAV_FRAME_LOCAL_NED
      o.child_frame_id = 1;  // velocity in NED, as EKF2's vehicle_odometry
      o.estimator_type = 1;  // MAV_ESTIMATOR_TYPE_AUTOPILOT, as PX4 sets it
      o.quality = 100;
      out.push_back(pack(o));
    } else if (s.id == Attitude::kId) {
      Attitude a;
      a.time_boot_ms = ms;
      a.roll_rad = static_cast<float>(m.attitude.roll_rad);
      a.pitch_rad = static_cast<float>(m.attitude.pitch_rad);
      a.yaw_rad = static_cast<float>(m.attitude.yaw_rad);
      a.rollspeed_radps = static_cast<float>(w.x());
      a.pitchspeed_radps = static_cast<float>(w.y());
      a.yawspeed_radps = static_cast<float>(w.z());
      out.push_back(pack(a));
    } else if (s.id == ExtendedSysState::kId) {
      ExtendedSysState e;
      // PX4's land detector (MulticopterLandDetector): disarmed is landed; armed, only a low
      // thrust on the ground is (ground contact needs it): a hover setpoint on the ground
      // reads in air, as PX4 SITL reported while the vehicle still stood (issue 21).
      const bool low_thrust =
          thrust_N_ < kLowThrustFraction * vehicle_.body.mass_kg * vehicle_.body.gravity_mps2;
      const bool landed =
          ardupilot() ? land_complete_ : !armed_ || (session_->on_ground() && low_thrust);
      e.landed_state = landed                       ? LandedState::kOnGround
                       : mode_ == FlightMode::kLand ? LandedState::kLanding
                                                    : LandedState::kInAir;
      out.push_back(pack(e));
    } else if (s.id == Timesync::kId) {
      Timesync request;  // as PX4 (10 Hz) and ArduPilot (every 10 s) do; the reply maps clocks
      request.ts1_ns = static_cast<std::int64_t>(usec) * 1000;
      out.push_back(pack(request));
    } else if (s.id == LocalPositionNed::kId) {
      LocalPositionNed p;
      p.time_boot_ms = ms;
      p.x_m = static_cast<float>(m.x(0));
      p.y_m = static_cast<float>(m.x(1));
      p.z_m = static_cast<float>(m.x(2));
      p.vx_mps = static_cast<float>(m.x(3));
      p.vy_mps = static_cast<float>(m.x(4));
      p.vz_mps = static_cast<float>(m.x(5));
      out.push_back(pack(p));
    } else if (s.id == AttitudeQuaternion::kId) {
      AttitudeQuaternion a;
      a.time_boot_ms = ms;
      a.q = qf;
      a.rollspeed_radps = static_cast<float>(w.x());
      a.pitchspeed_radps = static_cast<float>(w.y());
      a.yawspeed_radps = static_cast<float>(w.z());
      out.push_back(pack(a));
    } else {
      AttitudeTargetReport r;
      r.time_boot_ms = ms;
      const Command& c = setpoint_;
      r.q = {static_cast<float>(c.q_ib.w()), static_cast<float>(c.q_ib.x()),
             static_cast<float>(c.q_ib.y()), static_cast<float>(c.q_ib.z())};
      r.body_roll_rate_radps = static_cast<float>(c.omega_b_radps.x());
      r.body_pitch_rate_radps = static_cast<float>(c.omega_b_radps.y());
      r.body_yaw_rate_radps = static_cast<float>(c.omega_b_radps.z());
      r.thrust = static_cast<float>(c.thrust_N / believed_max_thrust_N_);
      out.push_back(pack(r));
    }
  }
}

}  // namespace flatflight::sitl
