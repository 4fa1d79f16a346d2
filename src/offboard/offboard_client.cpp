#include "flatflight/offboard/offboard_client.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "flatflight/core/errors.h"
#include "flatflight/core/feasibility.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/trajectories.h"

namespace flatflight::offboard {
namespace {

using bridge::FlightMode;

constexpr double kRepeat_s = 0.5;  // mode, arm and interval requests are repeated this often
constexpr double kEstimatorWindow_s = 0.05;
constexpr double kLandedStateRate_hz = 5.0;

bridge::ThrustCurveParams thrust_params(const OffboardParams& p, const VehicleParams& v) {
  bridge::ThrustCurveParams t = p.thrust;
  if (p.hover_throttle_auto) {
    // The throttle whose thrust fraction carries the weight, on the configured curve.
    const bridge::ThrustCurve probe(t, v.mass_kg, v.gravity_mps2);
    const double k = v.mass_kg * v.gravity_mps2 / v.max_thrust_N;
    t.hover_throttle = probe.throttle_of_fraction(k);
  }
  return t;
}

bridge::HoverEstimatorParams estimator_params(const OffboardParams& p,
                                              const bridge::ThrustCurve& c) {
  bridge::HoverEstimatorParams e = p.estimator;
  e.initial_hover_fraction = c.fraction(c.hover_throttle());
  return e;
}

const OffboardParams& validated(const OffboardParams& p) {
  if (auto m = p.validate(); !m.empty()) throw ConfigError("link." + m);
  return p;
}

std::string fixed(double v, int digits = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

// Where the streaming setpoints hold the vehicle: a point at rest that can be moved.
class HoldPoint final : public Trajectory {
 public:
  HoldPoint(const Vec3& p_ned_m, double psi_rad) { move_to(p_ned_m, psi_rad); }
  void move_to(const Vec3& p_ned_m, double psi_rad) {
    y_.p_ned_m = p_ned_m;
    y_.psi_rad = psi_rad;
  }
  FlatOutput sample(double t_s) const override {
    FlatOutput y = y_;
    y.t_s = t_s;
    return y;
  }
  double period_s() const override { return 0.0; }

 private:
  FlatOutput y_;
};

const char* to_string(Phase p) {
  switch (p) {
    case Phase::kConnecting:
      return "connecting";
    case Phase::kStreaming:
      return "streaming";
    case Phase::kSwitching:
      return "switching";
    case Phase::kArming:
      return "arming";
    case Phase::kFlying:
      return "flying";
    case Phase::kHandover:
      return "handover";
    case Phase::kDone:
      break;
  }
  return "done";
}

OffboardClient::OffboardClient(const OffboardParams& params, const VehicleParams& vehicle,
                               ControllerFactory make_controller, const Trajectory& trajectory,
                               double duration_s, bool arm)
    : p_(validated(params)),
      vehicle_(vehicle),
      make_controller_(std::move(make_controller)),
      trajectory_(trajectory),
      duration_s_(duration_s),
      arm_(arm),
      thrust_(thrust_params(p_, vehicle), vehicle.mass_kg, vehicle.gravity_mps2),
      estimator_(estimator_params(params, thrust_), vehicle.gravity_mps2),
      rotor_thrust_(params.thrust_lag_s, params.state_delay_s, 2.0 * kEstimatorWindow_s),
      decoder_(bridge::dialect(p_.autopilot).streams_odometry
                   ? StateSource::kOdometry
                   : StateSource::kLocalPositionAndAttitude),
      mocap_frame_(bridge::frame_adapter(p_.mocap.frame)),
      mocap_filter_(p_.mocap.filter),
      velocity_filter_(p_.velocity_filter) {
  stats_.hover_throttle = thrust_.hover_throttle();
}

OffboardClient::~OffboardClient() = default;

void OffboardClient::finish(int code, const std::string& why) {
  phase_ = Phase::kDone;
  exit_code_ = code;
  message_ = why;
}

void OffboardClient::failsafe(const std::string& why, Outbox& out, bool ask_mode) {
  if (ask_mode && heard_) {
    // The link may be failing: the request goes out three times, the setpoints stop.
    for (int i = 0; i < 3; ++i)
      send(
          pack(bridge::set_mode(p_.autopilot, p_.failsafe_mode, target_system_, target_component_)),
          out);
    finish(kExitFailsafe,
           "failsafe: " + why + "; asked the autopilot for " + bridge::to_string(p_.failsafe_mode));
    return;
  }
  finish(kExitFailsafe, "failsafe: " + why);
}

void OffboardClient::interrupt(Outbox& out) {
  if (phase_ == Phase::kDone) return;
  failsafe("interrupted (Ctrl-C) in phase " + std::string(to_string(phase_)), out);
}

void OffboardClient::on_tick(double now, Outbox& out) {
  if (phase_ == Phase::kDone) return;
  if (!clock_started_) {
    clock_started_ = true;
    t_start_ = t_phase_ = now;
  }
  if (now - t_heartbeat_ >= 1.0) {
    bridge::Heartbeat hb;
    hb.type = 18;          // MAV_TYPE_ONBOARD_CONTROLLER
    hb.autopilot = 8;      // MAV_AUTOPILOT_INVALID: not a flight controller
    hb.system_status = 4;  // MAV_STATE_ACTIVE
    send(pack(hb), out);
    t_heartbeat_ = now;
  }
  if (heard_ && now - t_timesync_ >= 1.0) {
    bridge::Timesync ts;
    ts.ts1_ns = static_cast<std::int64_t>((now - t_start_) * 1e9);
    ts.target_system = target_system_;
    ts.target_component = target_component_;
    send(pack(ts), out);
    t_timesync_ = now;
  }
  if (phase_ == Phase::kConnecting) {
    if (heard_ && !rate_confirmed() && now - t_request_ >= 1.0) {
      // PX4 sends ODOMETRY; both send LOCAL_POSITION_NED and ATTITUDE_QUATERNION.
      const auto ask = [&](std::uint32_t id) {
        send(pack(bridge::set_message_interval(id, p_.telemetry_rate_hz, target_system_,
                                               target_component_)),
             out);
      };
      if (bridge::dialect(p_.autopilot).streams_odometry) {
        ask(bridge::Odometry::kId);
      } else {
        ask(bridge::AttitudeQuaternion::kId);
        ask(bridge::LocalPositionNed::kId);
      }
      // The landed state (ArduPilot sends it only when asked), at the rate PX4 streams it.
      if (!bridge::dialect(p_.autopilot).streams_landed_state)
        send(pack(bridge::set_message_interval(bridge::ExtendedSysState::kId, kLandedStateRate_hz,
                                               target_system_, target_component_)),
             out);
      t_request_ = now;
    }
    if (now - t_phase_ > p_.connect_timeout_s)
      finish(1, std::string(heard_ ? "the autopilot sent no vehicle state"
                                   : "no heartbeat from an autopilot") +
                    " within link.connect_timeout_s = " + fixed(p_.connect_timeout_s, 1) + " s");
    return;
  }
  if (now - t_last_state_ > p_.telemetry_timeout_s) {
    failsafe(std::string(p_.mocap.enabled() ? "motion capture lost: no pose for "
                                            : "telemetry lost: no vehicle state for ") +
                 fixed(now - t_last_state_, 3) +
                 " s (link.telemetry_timeout_s = " + fixed(p_.telemetry_timeout_s, 3) + ")",
             out);
    return;
  }
  const double in_phase = now - t_phase_;
  const bool repeat = now - t_repeat_ >= kRepeat_s;
  switch (phase_) {
    case Phase::kStreaming:
      if (in_phase >= p_.stream_before_mode_s && stats_.setpoints >= 2) {
        phase_ = Phase::kSwitching;
        t_phase_ = now;
        t_repeat_ = -1e9;
      }
      break;
    case Phase::kSwitching:
      if (mode_ == FlightMode::kOffboard) {
        phase_ = Phase::kArming;
        t_phase_ = now;
        t_repeat_ = -1e9;
      } else if (in_phase > p_.command_timeout_s) {
        finish(1, "the autopilot did not switch to offboard mode within link.command_timeout_s = " +
                      fixed(p_.command_timeout_s, 1) + " s" +
                      (last_ack_.empty() ? "" : " (" + last_ack_ + ")"));
      } else if (repeat) {
        send(pack(bridge::set_mode(p_.autopilot, FlightMode::kOffboard, target_system_,
                                   target_component_)),
             out);
        t_repeat_ = now;
      }
      break;
    case Phase::kArming:
      if (armed_) {
        phase_ = Phase::kFlying;
        t_phase_ = now;
      } else if (in_phase > (arm_ ? p_.command_timeout_s : p_.arm_wait_s)) {
        finish(1, arm_ ? "the autopilot did not arm within link.command_timeout_s = " +
                             fixed(p_.command_timeout_s, 1) + " s" +
                             (last_ack_.empty() ? "" : " (" + last_ack_ + ")")
                       : "the vehicle was not armed within link.arm_wait_s = " +
                             fixed(p_.arm_wait_s, 1) + " s (without --arm the pilot arms it)");
      } else if (arm_ && repeat) {
        send(pack(bridge::arm_disarm(true, target_system_, target_component_)), out);
        t_repeat_ = now;
      }
      break;
    case Phase::kHandover:
      if (mode_ == p_.end_mode) {
        finish(0, std::string("done: the autopilot holds the vehicle in ") +
                      bridge::to_string(p_.end_mode));
      } else if (in_phase > p_.command_timeout_s) {
        finish(kExitFailsafe, std::string("the autopilot did not take over in ") +
                                  bridge::to_string(p_.end_mode) +
                                  " within link.command_timeout_s");
      } else if (repeat) {
        send(pack(bridge::set_mode(p_.autopilot, p_.end_mode, target_system_, target_component_)),
             out);
        t_repeat_ = now;
      }
      break;
    default:
      break;
  }
}

void OffboardClient::on_frame(const bridge::MavlinkFrame& f, double now, Outbox& out) {
  if (phase_ == Phase::kDone) return;
  if (auto hb = bridge::unpack<bridge::Heartbeat>(f)) {
    // The first flight controller heard is the one flown (not a GCS, not another companion).
    const bool vehicle = hb->autopilot != 8 && hb->type != 6 && hb->type != 18;
    if (!vehicle || (heard_ && f.system_id != target_system_)) return;
    if (!heard_) {
      heard_ = true;
      target_system_ = f.system_id;
      target_component_ = f.component_id;
    }
    armed_ = bridge::is_armed(*hb);
    mode_ = bridge::flight_mode(p_.autopilot, *hb);
    if ((phase_ == Phase::kFlying && mission_) && (!armed_ || mode_ != FlightMode::kOffboard)) {
      failsafe(std::string("the autopilot left offboard mode (now ") + bridge::to_string(mode_) +
                   (armed_ ? ", armed" : ", disarmed") + "): the pilot has it",
               out, false);
    }
    return;
  }
  if (f.system_id != target_system_ || !heard_) return;
  if (auto ack = bridge::unpack<bridge::CommandAck>(f)) {
    if (ack->command == bridge::kCmdSetMessageInterval && ack->result == bridge::kResultAccepted)
      stats_.interval_acked = true;
    if (ack->result != bridge::kResultAccepted)
      last_ack_ = "command " + std::to_string(ack->command) + " answered MAV_RESULT " +
                  std::to_string(ack->result);
    return;
  }
  if (auto ts = bridge::unpack<bridge::Timesync>(f)) {
    const auto mine = static_cast<std::int64_t>((now - t_start_) * 1e9);
    if (ts->tc1_ns == 0) {  // a request: answer with our clock
      bridge::Timesync reply;
      reply.tc1_ns = mine;
      reply.ts1_ns = ts->ts1_ns;
      send(pack(reply), out);
    } else if (ts->ts1_ns > 0 && ts->ts1_ns <= mine) {
      const double rtt = static_cast<double>(mine - ts->ts1_ns) * 1e-9;
      stats_.last_rtt_s = rtt;
      stats_.max_rtt_s = std::max(stats_.max_rtt_s, rtt);
      recent_rtt_s_[stats_.timesync_replies % recent_rtt_s_.size()] = rtt;
      ++stats_.timesync_replies;
      const std::size_t kept = std::min(stats_.timesync_replies, recent_rtt_s_.size());
      const double quickest =
          *std::min_element(recent_rtt_s_.begin(), recent_rtt_s_.begin() + kept);
      // The vehicle's clock is read at the middle of the round trip, which places it within half
      // the trip: only a reply about as quick as the quickest of the last ones maps the clocks.
      if (rtt > quickest + kRttSlack_s) return;
      const double ours = static_cast<double>(ts->ts1_ns + mine) * 0.5e-9;
      const double theirs = static_cast<double>(ts->tc1_ns) * 1e-9;
      // The rate from the first pair to this one, once they are half a second apart. A rate
      // outside [kMinClockRate, kMaxClockRate] (a rebooted autopilot, a forged reply), or a
      // first pair no longer among the quick ones, starts the mapping again from this pair: no
      // state is aged until it is known again.
      if (!synced_ || sync0_rtt_s_ > quickest + kRttSlack_s) {
        if (synced_) ++stats_.clock_resyncs;
        synced_ = true;
        sync0_ours_ = ours, sync0_theirs_ = theirs, sync0_rtt_s_ = rtt;
      } else if (ours - sync0_ours_ >= kClockRateSpan_s) {
        const double rate = (theirs - sync0_theirs_) / (ours - sync0_ours_);
        if (rate >= kMinClockRate && rate <= kMaxClockRate) {
          stats_.clock_rate = rate;
        } else {
          sync0_ours_ = ours, sync0_theirs_ = theirs, sync0_rtt_s_ = rtt;
          ++stats_.clock_resyncs;
        }
      }
      sync_ours_ = ours;
      sync_theirs_ = theirs;
      stats_.clock_offset_s = theirs - ours;
    }
    return;
  }
  if (auto e = bridge::unpack<bridge::ExtendedSysState>(f)) {
    landed_ = e->landed_state;
    landed_known_ = landed_ != bridge::LandedState::kUndefined;
    return;
  }
  auto s = decoder_.push(f, now);
  stats_.stale_states = decoder_.stale();
  stats_.clock_jumps = decoder_.clock_jumps();
  stats_.rejected_states = decoder_.rejected();
  if (!s) return;
  vehicle_time_s_ = s->time_s;
  if (stats_.mocap_poses > 0) {
    const double offset = (s->x.head<3>() - mocap_last_p_ned_).norm();
    ++stats_.compared_states;
    stats_.estimate_offset_mean_m +=
        (offset - stats_.estimate_offset_mean_m) / static_cast<double>(stats_.compared_states);
    stats_.estimate_offset_max_m = std::max(stats_.estimate_offset_max_m, offset);
  }
  if (sync_ours_ - sync0_ours_ >= kClockRateSpan_s) {  // the clocks' mapping is known
    const double age =
        (now - t_start_) - (sync_ours_ + (s->time_s - sync_theirs_) / stats_.clock_rate);
    ++stats_.aged_states;
    stats_.state_age_mean_s +=
        (age - stats_.state_age_mean_s) / static_cast<double>(stats_.aged_states);
    stats_.state_age_max_s = stats_.aged_states == 1 ? age : std::max(stats_.state_age_max_s, age);
  }
  if (p_.mocap.enabled()) return;
  VehicleState state = *s;
  if (p_.velocity_from_position) {
    const mocap::FilteredPose& v =
        velocity_filter_.push(state.time_s, state.x.head<3>(), state.q_ib);
    if (v.velocity_valid) state.x.segment<3>(3) = v.v_mps;
  }
  on_state(state, now, out);
}

void OffboardClient::on_mocap(const mocap::StampedPose& pose, double now, Outbox& out) {
  on_mocap_ned(pose.time_s, mocap_frame_.position_ned_m(pose.pose.position),
               mocap_frame_.q_ned_frd(pose.pose.q_world_body), now, out);
}

void OffboardClient::on_mocap_frame(const bridge::MavlinkFrame& f, double now, Outbox& out) {
  const auto o = bridge::unpack<bridge::Odometry>(f);
  if (!o) return;
  Vec3 p(o->x_m, o->y_m, o->z_m);
  Eigen::Quaterniond q(o->q[0], o->q[1], o->q[2], o->q[3]);
  if (o->frame_id == bridge::kFrameLocalEnu) {  // with an FLU body (ROS)
    static const bridge::FrameAdapter enu = bridge::frame_adapter(bridge::WorldFrame::kEnu);
    p = enu.position_ned_m(p);
    q = enu.q_ned_frd(q.normalized());
  } else if (o->frame_id != bridge::kFrameLocalNed && o->frame_id != bridge::kFrameLocalFrd) {
    ++stats_.mocap_dropped;
    return;
  }
  on_mocap_ned(static_cast<double>(o->time_usec) * 1e-6, p, q, now, out);
}

void OffboardClient::on_mocap_ned(double stamp, const Vec3& p, const Eigen::Quaterniond& q_in,
                                  double now, Outbox& out) {
  if (phase_ == Phase::kDone) return;
  const double norm = q_in.norm();
  // A pose no newer than the last, or one whose clock ran ahead of ours: dropped (telemetry.h).
  if (!p.allFinite() || !std::isfinite(stamp) || !(norm > 0.5 && norm < 2.0) ||
      mocap_order_.take(stamp, now) != StampOrder::Verdict::kTaken) {
    ++stats_.mocap_dropped;
    return;
  }
  const Eigen::Quaterniond q = q_in.normalized();
  mocap_last_p_ned_ = p;
  ++stats_.mocap_poses;
  const mocap::FilteredPose& f = mocap_filter_.push(stamp, p, q);
  stats_.mocap_restarts = mocap_filter_.restarts();
  if (heard_ && p_.mocap.forward && now - t_forward_ >= 1.0 / p_.mocap.forward_rate_hz - 1e-6) {
    t_forward_ = now;
    bridge::VisionSample v;
    const double ours = now - t_start_ - p_.mocap.latency_s;  // our TIMESYNC clock
    v.time_usec = static_cast<std::uint64_t>(std::llround(std::max(0.0, ours) * 1e6));
    v.p_ned_m = p;
    v.q_ned_frd = q;
    v.position_variance_m2 = p_.mocap.filter.noise_m * p_.mocap.filter.noise_m;
    const double attitude_sigma_rad = 0.01;  // about what a rigid body of 4 markers gives
    v.attitude_variance_rad2 = attitude_sigma_rad * attitude_sigma_rad;
    v.reset_counter = static_cast<std::uint8_t>(mocap_filter_.restarts() & 0xFF);
    send(bridge::vision_estimate(p_.autopilot, v), out);
    ++stats_.mocap_forwarded;
  }
  if (!f.velocity_valid) return;
  VehicleState s;
  s.time_s = stamp;
  s.q_ib = q;
  s.attitude = euler_from_rotation(q.toRotationMatrix());
  s.x << f.p_m, f.v_mps, s.attitude.yaw_rad;
  s.omega_b_radps = f.omega_b_radps;
  on_state(s, now, out);
}

double OffboardClient::observed_rate_hz() const {
  if (state_times_.size() < 2 || state_times_.back() - state_times_.front() < 0.9) return 0.0;
  return static_cast<double>(state_times_.size() - 1) /
         (state_times_.back() - state_times_.front());
}

bool OffboardClient::rate_confirmed() const {
  // Motion capture streams at its own rate: a second of it is enough.
  if (p_.mocap.enabled()) return observed_rate_hz() > 0.0;
  return stats_.interval_acked && observed_rate_hz() >= 0.8 * p_.telemetry_rate_hz;
}

bool OffboardClient::on_ground() const {
  // Not yet risen from where it stood disarmed (also while its arming is not yet in a heartbeat,
  // when PX4's land detector already reads the hover thrust as in air).
  return ground_start_ || landed_by_autopilot();
}

bool OffboardClient::landed_by_autopilot() const {
  return landed_known_ ? landed_ == bridge::LandedState::kOnGround : !armed_;
}

void OffboardClient::on_state(const VehicleState& s, double now, Outbox& out) {
  ++stats_.states;
  t_last_state_ = now;
  // PX4's land detector reads "in air" once an armed vehicle's thrust is near hover, on the
  // ground too (PX4 SITL: 3 take-offs of 5 failed so): the ground the vehicle stood on while
  // disarmed is kept until, flying the mission, the thrust sent has stayed above the hover thrust
  // for kLiftOffThrust_s (more than the weight, through the motors' lag, lifts it: taken at the
  // first such setpoint, the racer's course over the link came out 0.0069 m rms in one flight of
  // two against 0.0051 in three of three) or the estimate has risen kLiftOff_m from there (a
  // hover throttle believed too high). An estimate settling upwards on the ground
  // looks like a climb, velocity too, but the controller answers it with less than hover.
  if (!armed_ && landed_by_autopilot()) {
    ground_start_ = true;
    ground_down_m_ = s.x(2);
  } else if (ground_start_ && armed_ && mission_ && phase_ == Phase::kFlying &&
             (s.x(2) < ground_down_m_ - kLiftOff_m ||
              (above_hover_since_s_ >= 0.0 &&
               s.time_s - above_hover_since_s_ >= kLiftOffThrust_s))) {
    ground_start_ = false;
  }
  if (phase_ == Phase::kConnecting) {
    if (!heard_) return;
    if (t_first_state_ < 0.0) t_first_state_ = now;
    state_times_.push_back(s.time_s);
    std::erase_if(state_times_, [&](double t) { return t < s.time_s - 1.0; });
    if (!rate_confirmed() && now - t_first_state_ < kRateWait_s) return;
    stats_.telemetry_rate_hz = observed_rate_hz();
    // Refused here, before any mode change, when the trajectory cannot be flown from here.
    if (auto why = plan_mission(s); !why.empty()) {
      finish(1, why);
      return;
    }
    mission_.reset();  // checked only: the flight starts from where the vehicle is by then
    hold_ = std::make_unique<HoldPoint>(s.x.head<3>(), s.x(6));
    hold_controller_ = make_controller_(*hold_);
    phase_ = Phase::kStreaming;
    t_phase_ = now;
  }
  if (phase_ == Phase::kFlying && !mission_) {
    // From where the vehicle is now (armed, in offboard mode): a refusal is a failsafe.
    if (auto why = plan_mission(s); !why.empty()) {
      failsafe(why, out);
      return;
    }
    controller_ = make_controller_(*mission_);
    vehicle_t0_ = s.time_s;
  }
  stream_setpoint(s, out);
  if (phase_ == Phase::kFlying && mission_ && s.time_s - vehicle_t0_ > mission_->end_s()) {
    phase_ = Phase::kHandover;
    t_phase_ = now;
    t_repeat_ = -1e9;
  }
}

std::string OffboardClient::plan_mission(const VehicleState& s) {
  FlatOutput start;
  start.p_ned_m = s.x.head<3>();
  start.psi_rad = s.x(6);
  const Vec3 first = trajectory_.sample(0.0).p_ned_m;
  const double distance = (first - start.p_ned_m).norm();
  if (distance > p_.max_start_distance_m)
    return "the vehicle is " + fixed(distance) + " m from the trajectory's start (" +
           fixed(first.x()) + ", " + fixed(first.y()) + ", " + fixed(first.z()) +
           " NED), more than link.max_start_distance_m = " + fixed(p_.max_start_distance_m) + " m";
  // The ramp's times come from its speed, acceleration and yaw-rate limits; its torque (the
  // snap of the join) can still ask a rotor for more than it has (PX4 SIH's quad on the
  // rectangle from the ground: 1050 rad/s of 1000 at the join's end). Then the ramp is slowed,
  // as a time scale s would: speed and yaw rate by s, acceleration by s^2.
  std::unique_ptr<Mission> mission;
  std::string refused;
  for (const double slow : kRampSlowdowns) {
    JoinLimits limits = p_.ramp;
    limits.max_speed_mps *= slow;
    limits.max_accel_mps2 *= slow * slow;
    limits.max_yaw_rate_radps *= slow;
    auto m =
        std::make_unique<Mission>(trajectory_, duration_s_, start, limits, p_.hold_s, on_ground());
    try {
      check_feasible(*m, vehicle_, 0.0, m->ramp_s(), 1.0 / p_.telemetry_rate_hz);
      mission = std::move(m);
      stats_.ramp_slowdown = slow;
      break;
    } catch (const InfeasibleTrajectoryError& e) {
      if (!refused.empty()) continue;
      const JoinLimits& l = m->ramp_limits();
      refused = "the ramp to the trajectory's start (" + fixed(m->ramp_s()) + " s within " +
                fixed(l.max_speed_mps) + " m/s, " + fixed(l.max_accel_mps2) + " m/s^2, " +
                fixed(l.max_yaw_rate_radps) +
                " rad/s: link.ramp_speed_mps, link.ramp_accel_mps2, link.ramp_yaw_rate_radps "
                "raised to 1.25 x the start state's" +
                (m->has_run_up() ? "; with a run-up, the start being faster than the ramp" : "") +
                "; also at " + fixed(kRampSlowdowns[std::size(kRampSlowdowns) - 1]) +
                " of them) is not feasible: " + e.what();
    }
  }
  if (!mission) return refused;
  if (on_ground()) {
    // Risen to the start's height, the ramp must not come back near the ground it left: a
    // run-up to a climbing start comes from below (PX4 SIH on GPS, lap 6 s: 0.23 m above the
    // estimated ground, and on it in truth).
    const double ground = start.p_ned_m.z(), top = first.z();
    double lowest = -std::numeric_limits<double>::infinity();
    bool risen = false;
    for (double t = 0.0; t < mission->ramp_s(); t += 0.01) {
      const double z = mission->sample(t).p_ned_m.z();
      risen = risen || z <= top + 0.01;
      if (risen) lowest = std::max(lowest, z);
    }
    // Only a ramp that dips below the start: a trajectory that starts low is the user's.
    if (risen && lowest > top + 0.01 && ground - lowest < kGroundClearance_m)
      return "the ramp to the trajectory's start comes down to " + fixed(ground - lowest) +
             " m above the ground the vehicle stands on (at least " + fixed(kGroundClearance_m) +
             " m): a start climbing at " + fixed(-trajectory_.sample(0.0).v_ned_mps.z()) +
             " m/s is reached from below; start the trajectory higher or slower (the figure "
             "eight: trajectory.eta_m, trajectory.lap_s)";
  }
  try {
    check_feasible(*mission, vehicle_, 0.0, mission->end_s(), 1.0 / p_.telemetry_rate_hz);
  } catch (const InfeasibleTrajectoryError& e) {
    return std::string("the mission (ramp, trajectory, stop) is not feasible: ") + e.what();
  }
  mission_ = std::move(mission);
  return {};
}

void OffboardClient::update_hover_estimate(const VehicleState& s) {
  if (!p_.hover_estimator) return;
  const double cos_tilt = std::cos(s.attitude.roll_rad) * std::cos(s.attitude.pitch_rad);
  if (!est_ready_) {
    est_ready_ = true;
    est_t_ = est_tick_t_ = s.time_s;
    est_vd_ = s.x(5);
    est_cos_integral_ = 0.0;
    est_cos_tilt_ = cos_tilt;
    return;
  }
  // The vertical part of the thrust axis, its mean over the window (trapezoids between states).
  est_cos_integral_ += 0.5 * (cos_tilt + est_cos_tilt_) * (s.time_s - est_tick_t_);
  est_tick_t_ = s.time_s;
  est_cos_tilt_ = cos_tilt;
  const double dt = s.time_s - est_t_;
  if (dt < kEstimatorWindow_s) return;
  const double a_up = -(s.x(5) - est_vd_) / dt;
  const double rotor_fraction = rotor_thrust_.mean(est_t_, s.time_s);
  if (rotor_fraction >= 0.0 && estimator_.update(dt, rotor_fraction * est_cos_integral_ / dt, a_up))
    thrust_.set_hover_throttle(thrust_.throttle_of_fraction(estimator_.hover_fraction()));
  stats_.hover_throttle = thrust_.hover_throttle();
  est_t_ = s.time_s;
  est_vd_ = s.x(5);
  est_cos_integral_ = 0.0;
}

void OffboardClient::stream_setpoint(const VehicleState& s, Outbox& out) {
  const bool flying = phase_ == Phase::kFlying || phase_ == Phase::kHandover;
  PositionController& c = flying ? *controller_ : *hold_controller_;
  const double t = flying ? s.time_s - vehicle_t0_ : s.time_s;
  if (on_ground()) {
    if (!flying) hold_->move_to(s.x.head<3>(), s.x(6));  // no error to the ground's estimate
    c.reset();                                           // nothing integrates on the ground
    est_ready_ = false;
    rotor_thrust_.clear();
  } else {
    if (flying && stats_.airborne_at_s < 0.0) stats_.airborne_at_s = s.time_s;
    if (flying) update_hover_estimate(s);
  }
  const ControlOutput o = c.step_with_attitude(t, s.x, s.attitude);
  Command cmd = o.command;
  if (!flying && on_ground()) {
    // Armed on the ground before the mission: level at an idle thrust below PX4's land
    // detector's low-thrust mark (0.3 of hover), as PX4 idles there, so the vehicle neither hops
    // nor reads in air while it waits.
    cmd.thrust_N = kGroundThrustFraction * vehicle_.mass_kg * vehicle_.gravity_mps2;
    cmd.roll_rad = cmd.pitch_rad = cmd.yaw_rate_radps = 0.0;
    cmd.q_ib = Eigen::Quaterniond(Eigen::AngleAxisd(s.x(6), Vec3::UnitZ()));
    cmd.omega_b_radps.setZero();
  }
  // Both autopilots turn the quaternion's heading at psi' about world z: the measured heading
  // and the r of the command as psi' = r / (cos phi cos theta) (level turn) leave the heading
  // loop to this controller, as in the paper.
  const double psi = s.x(6);
  const double psi_rate =
      bridge::heading_rate_from_yaw_rate(cmd.yaw_rate_radps, cmd.roll_rad, cmd.pitch_rad);
  // The autopilot's boot time (a motion-capture stamp is on another clock).
  const double boot_s = p_.mocap.enabled() ? vehicle_time_s_ : s.time_s;
  const auto time_ms = static_cast<std::uint32_t>(std::clamp(boot_s, 0.0, 4.0e6) * 1e3);
  bridge::Setpoint sp = bridge::attitude_setpoint(p_.autopilot, cmd, psi, psi_rate, thrust_,
                                                  time_ms, target_system_, target_component_);
  if (sp.thrust_flags & bridge::kThrottleClamped) ++stats_.throttle_clamped;
  if (sp.thrust_flags & bridge::kThrottleInvalid) ++stats_.throttle_invalid;
  rotor_thrust_.sent(s.time_s, thrust_.fraction(sp.message.thrust));
  if (!(flying && sp.message.thrust > thrust_.hover_throttle()))
    above_hover_since_s_ = -1.0;
  else if (above_hover_since_s_ < 0.0)
    above_hover_since_s_ = s.time_s;
  // ArduPilot multiplies the thrust by its angle boost at the tilt it has: sent divided by it,
  // the rotors make the thrust wanted (a boost of 0, beyond 90 deg, leaves it as it is).
  const double boost = bridge::thrust_boost(
      p_.autopilot, std::cos(s.attitude.roll_rad) * std::cos(s.attitude.pitch_rad));
  if (boost > 0.0)
    sp.message.thrust = static_cast<float>(std::clamp(sp.message.thrust / boost, 0.0, 1.0));
  send(pack(sp.message), out);
  ++stats_.setpoints;
  if (!flying) return;
  LogRow row;
  row.t_s = t;
  row.x_ref = o.x_ref;
  row.x_ref(6) = wrap_angle(row.x_ref(6));
  row.x = s.x;
  row.attitude = s.attitude;
  row.omega_b_radps = s.omega_b_radps;
  row.command = cmd;
  row.error << s.x.head<3>() - o.x_ref.head<3>(), wrap_angle(s.x(6) - o.x_ref(6));
  row.flags = o.flags;
  log_.push_back(row);
  const double e = row.error.head<3>().norm();
  if (phase_ == Phase::kFlying && !(e <= p_.max_position_error_m)) {
    out.pop_back();  // the setpoint of a flight gone wrong is not sent
    --stats_.setpoints;
    failsafe("position error " + fixed(e, 3) + " m at t = " + fixed(t) +
                 " s exceeds link.max_position_error_m = " + fixed(p_.max_position_error_m) + " m",
             out);
  }
}

FlightSummary OffboardClient::trajectory_summary(double metrics_start_s,
                                                 double metrics_end_s) const {
  if (!mission_) return summarize({}, 0.0);
  std::vector<LogRow> rows;
  for (const LogRow& r : log_)
    if (r.t_s >= mission_->trajectory_start_s() - 1e-9 && r.t_s <= mission_->trajectory_end_s())
      rows.push_back(r);
  FlightSummary s = summarize(rows, mission_->trajectory_start_s() + metrics_start_s,
                              mission_->trajectory_start_s() + metrics_end_s);
  // The ramp and the stop count in the whole-flight maxima.
  s.max_abs_error_whole_flight_m = summarize(log_, 0.0).max_abs_error_whole_flight_m;
  return s;
}

}  // namespace flatflight::offboard
