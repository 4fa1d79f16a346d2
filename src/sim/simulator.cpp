#include "flatflight/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "flatflight/core/assert.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/feasibility.h"
#include "flatflight/core/flatness_map.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/validation.h"
#include "flatflight/sim/environment.h"
#include "flatflight/sim/mixer.h"
#include "flatflight/sim/motion_capture.h"
#include "flatflight/sim/plant.h"

namespace flatflight::sim {
namespace {

void throw_if(const std::string& m, const char* what) {
  if (!m.empty()) throw ConfigError(std::string(what) + m);
}

}  // namespace

std::string VehicleModel::validate() const {
  if (auto m = body.validate(); !m.empty()) return m;
  if (auto m = airframe.validate(); !m.empty()) return m;
  if (auto m = attitude.validate(); !m.empty()) return "attitude." + m;
  if (!design_attitude_gains(attitude, airframe.motor_tau_s).ok) {
    std::ostringstream s;
    s << "attitude.bandwidth_radps = " << attitude.bandwidth_radps
      << " is not allowed: the motors (motor_tau_s = " << airframe.motor_tau_s
      << ") cannot give the tilt loop that bandwidth at damping " << attitude.damping;
    return s.str();
  }
  if (airframe.max_thrust_N() <= body.mass_kg * body.gravity_mps2) {
    std::ostringstream s;
    s << "max_speed_radps = " << airframe.max_speed_radps << " gives a largest thrust of "
      << airframe.max_thrust_N() << " N, which does not lift the weight of "
      << body.mass_kg * body.gravity_mps2 << " N";
    return s.str();
  }
  VehicleParams view = controller_view({});
  return view.validate();
}

VehicleParams VehicleModel::controller_view(const ModelMismatchParams& mismatch) const {
  VehicleParams v;
  v.mass_kg = body.mass_kg * (1.0 + mismatch.mass_fraction);
  v.gravity_mps2 = body.gravity_mps2;
  // The firmware's belief of the thrust it can make, from the (mismatched) mixer constant.
  v.max_thrust_N = airframe.max_thrust_N() * (1.0 + mismatch.kf_fraction);
  v.min_thrust_N = airframe.min_thrust_N() * (1.0 + mismatch.kf_fraction);
  v.max_tilt_rad = max_tilt_rad;
  v.max_yaw_rate_radps = max_yaw_rate_radps;
  v.max_body_rate_radps = max_body_rate_radps;
  v.inertia_b_kgm2 << body.Jx_kgm2, 0.0, -body.Jxz_kgm2, 0.0, body.Jy_kgm2, 0.0, -body.Jxz_kgm2,
      0.0, body.Jz_kgm2;
  const double kf = airframe.kf_N_per_radps2 * (1.0 + mismatch.kf_fraction);
  v.rotors.thrust_from_wrench = Mixer(airframe, kf).allocation_inverse();
  v.rotors.kf_N_per_radps2 = kf;
  v.rotors.min_speed_radps = airframe.min_speed_radps;
  v.rotors.max_speed_radps = airframe.max_speed_radps;
  return v;
}

VehicleModel default_hexacopter() {
  VehicleModel v;
  v.airframe.rotors = rotor_layout("hexa_x", 0.3);
  return v;
}

std::string SimulationParams::validate() const {
  if (auto m = first_error(
          {check_range("physics_rate_hz", physics_rate_hz, 1.0, kMaxPhysicsRate_hz,
                       "must be in [1, 1e5] Hz"),
           check_range("control_rate_hz", control_rate_hz, 1e-3, physics_rate_hz,
                       "must be in [0.001 Hz, physics_rate_hz]"),
           check_range("duration_s", duration_s, 1e-6, kMaxDuration_s, "must be in [1e-6, 1e5] s"),
           check_positive("divergence_limit_m", divergence_limit_m)});
      !m.empty())
    return m;
  if (!(std::isfinite(metrics_start_s) && metrics_start_s >= 0.0 && metrics_start_s < duration_s))
    return rule_broken("metrics_start_s", metrics_start_s, "must be in [0, duration_s)");
  if (!std::isnan(error_bound_m) && !(error_bound_m > 0.0 && error_bound_m <= 1e3))
    return rule_broken("error_bound_m", error_bound_m, "must be in (0, 1000] m");
  if (!std::isnan(metrics_end_s) && !(metrics_end_s > metrics_start_s && metrics_end_s <= 1e5))
    return rule_broken("metrics_end_s", metrics_end_s, "must be in (metrics_start_s, 1e5] s");
  const double ratio = physics_rate_hz / control_rate_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0)
    return rule_broken("control_rate_hz", control_rate_hz,
                       "physics_rate_hz must be a whole multiple of it");
  std::ostringstream s;
  if (duration_s * physics_rate_hz > kMaxPhysicsSteps) {
    s << "duration_s * physics_rate_hz = " << duration_s << " s * " << physics_rate_hz
      << " Hz is not allowed: at most 1e8 physics steps (about a minute of computing)";
    return s.str();
  }
  if (duration_s * control_rate_hz > kMaxLogRows) {
    s << "duration_s * control_rate_hz = " << duration_s << " s * " << control_rate_hz
      << " Hz is not allowed: at most 1e6 logged control steps (about 0.4 GB of log)";
    return s.str();
  }
  return {};
}

Simulator::Simulator(const VehicleModel& vehicle, const ScenarioParams& scenario,
                     const SimulationParams& sim)
    : vehicle_(vehicle), scenario_(scenario), sim_(sim) {
  throw_if(vehicle_.validate(), "vehicle: ");
  throw_if(scenario_.validate(), "scenario: ");
  throw_if(sim_.validate(), "simulation: ");
  const double ratio = sim_.physics_rate_hz / vehicle_.attitude.rate_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0) {
    std::ostringstream s;
    s << "vehicle: attitude.rate_hz = " << vehicle_.attitude.rate_hz
      << " is not allowed: simulation.physics_rate_hz must be a whole multiple of it";
    throw ConfigError(s.str());
  }
}

FlightSession::FlightSession(const Simulator& simulator, const Trajectory& trajectory,
                             std::function<void()> poll, FeasibilityCache* feasibility)
    : vehicle_(simulator.vehicle_),
      scenario_(simulator.scenario_),
      sim_(simulator.sim_),
      poll_(std::move(poll)),
      wall_start_(std::chrono::steady_clock::now()),
      dt_(1.0 / sim_.physics_rate_hz),
      steps_(std::lround(sim_.duration_s * sim_.physics_rate_hz)),
      control_div_(std::lround(sim_.physics_rate_hz / sim_.control_rate_hz)),
      attitude_div_(std::lround(sim_.physics_rate_hz / vehicle_.attitude.rate_hz)),
      plant_(vehicle_.body, vehicle_.airframe, scenario_.drag, scenario_.aero,
             scenario_.rotor_aero),
      // The firmware's belief of kf.
      mixer_(vehicle_.airframe,
             vehicle_.airframe.kf_N_per_radps2 * (1.0 + scenario_.mismatch.kf_fraction)),
      attitude_(vehicle_.attitude, vehicle_.airframe.motor_tau_s, vehicle_.body.Jx_kgm2,
                vehicle_.body.Jy_kgm2, vehicle_.body.Jz_kgm2),
      wind_(scenario_.wind, sim_.seed),
      mocap_(scenario_.motion_capture, dt_, sim_.seed ^ 0x9E3779B97F4A7C15ull),
      stats_(sim_.metrics_start_s, sim_.metrics_end_s) {
  const VehicleParams believed = vehicle_.controller_view(scenario_.mismatch);
  if (!sim_.force)
    check_feasible(feasibility, trajectory, believed, 0.0, sim_.duration_s,
                   1.0 / sim_.control_rate_hz);
  // Start on the reference: position, velocity, attitude and body rates of the flatness map.
  const FlatOutput y0 = trajectory.sample(0.0);
  const FeedForward ff0 = feed_forward(y0, vehicle_.body.mass_kg, vehicle_.body.gravity_mps2);
  PlantState s0;
  s0.body.p_ned_m = y0.p_ned_m;
  s0.body.v_ned_mps = y0.v_ned_mps;
  s0.body.q_ib =
      Eigen::Quaterniond(rotation_ib({ff0.command.roll_rad, ff0.command.pitch_rad, y0.psi_rad}));
  s0.body.omega_b_radps = ff0.omega_b_radps;
  const Mixer true_mixer(vehicle_.airframe, vehicle_.airframe.kf_N_per_radps2);
  s0.rotor_speed_radps = true_mixer.mix(ff0.command.thrust_N, Vec3::Zero()).speed_cmd_radps;
  x_ = pack(s0);
  command_ = ff0.command;
  speed_cmd_ = plant_.slots(s0.rotor_speed_radps);
  wind_now_ = wind_.current();
  arrive();
}

void FlightSession::arrive() {
  // The state at physics step k_: motion capture sees it; the loops that tick now read it.
  for (;;) {
    p_ = x_.segment<3>(0);
    v_ = x_.segment<3>(3);
    q_ = Eigen::Quaterniond(x_(6), x_(7), x_(8), x_(9));
    omega_ = x_.segment<3>(10);
    // From the state itself, not from q_ just stored in Eigen's order: reading those four
    // stores back at once stalled the loop (store forwarding; measured 1% of a flight).
    mocap_.push(p_, v_, x_.segment<4>(6));
    // Counters instead of k % div: a division per physics step is measurable here.
    control_tick_ = control_phase_ == 0;
    attitude_tick_ = attitude_phase_ == 0 && k_ != steps_;
    if (++control_phase_ == control_div_) control_phase_ = 0;
    if (++attitude_phase_ == attitude_div_) attitude_phase_ = 0;
    // Every angle for the controller's turn (logged); between, only those the attitude loop
    // reads (an atan2 per tick saved).
    if (control_tick_)
      e_ = euler_from_rotation(q_.toRotationMatrix());
    else if (attitude_tick_)
      e_ = attitude_.angles_read(q_.toRotationMatrix());
    if (control_tick_) {
      measurement_ = mocap_.read();
      return;  // the controller's turn
    }
    if (k_ == steps_) {
      done_ = true;
      return;
    }
    if (!physics()) return;
  }
}

bool FlightSession::physics() {
  if (poll_ && (k_ & 0x1FFFF) == 0x1FFFF) poll_();
  if (attitude_tick_) {
    const Vec3 M = attitude_.moments(command_, q_, e_, omega_, t_s() - t_command_);
    const MixerOutput mo = mixer_.mix(command_.thrust_N, M);
    speed_cmd_ = plant_.slots(mo.speed_cmd_radps);
    mixer_saturated_ = mo.saturated;
  }
  // Gusts change over seconds: advancing them at the control rate is exact for the
  // Gauss-Markov process and holds them in between.
  if (control_tick_) wind_now_ = wind_.advance(1.0 / sim_.control_rate_hz);
  if (plant_outside_) {
    plant_pending_ = true;  // LockstepFlights steps the plant, then calls plant_stepped()
    return false;
  }
  plant_.step(x_, speed_cmd_, wind_now_, dt_);
  after_plant();
  return true;
}

void FlightSession::after_plant() {
  if (!std::isnan(ground_down_m_)) touch_ground();
  ++k_;
}

void FlightSession::plant_stepped() {
  FF_DEMAND(plant_pending_);
  plant_pending_ = false;
  after_plant();
  arrive();
}

void FlightSession::touch_ground() {
  // A rigid, frictional floor: below it the vehicle is put back on it, level and at rest.
  on_ground_ = x_(2) >= ground_down_m_;
  if (!on_ground_) return;
  const Eigen::Quaterniond q(x_(6), x_(7), x_(8), x_(9));
  const double psi = euler_from_rotation(q.toRotationMatrix()).yaw_rad;
  const Eigen::Quaterniond level(Eigen::AngleAxisd(psi, Vec3::UnitZ()));
  x_(2) = ground_down_m_;
  x_.segment<3>(3).setZero();
  x_.segment<4>(6) << level.w(), level.x(), level.y(), level.z();
  x_.segment<3>(10).setZero();
}

void FlightSession::step(const ControlOutput& out, bool new_command) {
  FF_DEMAND(!done_);
  const double t = t_s();
  command_ = out.command;
  if (new_command) t_command_ = t;
  LogRow row;
  row.t_s = t;
  row.x_ref = out.x_ref;
  row.x_ref(6) = wrap_angle(row.x_ref(6));
  row.x << p_, v_, e_.yaw_rad;
  row.attitude = e_;
  row.omega_b_radps = omega_;
  row.command = command_;
  const int n_rotors = plant_.rotor_count();
  row.rotor_speed_radps = x_.segment(13, n_rotors);
  row.error << row.x.head<3>() - out.x_ref.head<3>(), wrap_angle(row.x(6) - out.x_ref(6));
  row.flags = out.flags;
  row.mixer_saturated = mixer_saturated_;
  const Command& c = out.command;
  if (!(std::isfinite(c.thrust_N) && std::isfinite(c.roll_rad) && std::isfinite(c.pitch_rad) &&
        std::isfinite(c.yaw_rate_radps) && c.q_ib.coeffs().allFinite() &&
        c.omega_b_radps.allFinite() && c.torque_b_Nm.allFinite() && out.x_ref.allFinite())) {
    // A controller of one's own (Python, another process) that sends NaN: the flight stops
    // there as diverged, and nothing of the step enters the statistics or the vehicle.
    if (logging_) result_.log.push_back(row);
    std::ostringstream msg;
    msg << "flight stopped at t = " << t << " s: the controller's output is not finite (its "
        << (out.x_ref.allFinite() ? "command" : "reference x_ref") << " has NaN or Inf)";
    result_.diverged = true;
    result_.message = msg.str();
    done_ = true;
    return;
  }
  stats_.add(row);
  last_t_s_ = t;
  if (logging_) {
    // Reserved at the first row, not before: a session without a log (set_logging) asks for
    // no memory.
    if (result_.log.empty())
      result_.log.reserve(static_cast<std::size_t>(steps_ / control_div_ + 1));
    result_.log.push_back(row);
  }
  if (!row.x.allFinite() || row.error.head<3>().norm() > sim_.divergence_limit_m) {
    std::ostringstream msg;
    msg << "flight diverged at t = " << t << " s: ";
    if (row.x.allFinite() && row.error.allFinite())
      msg << "position error " << row.error.head<3>().norm()
          << " m exceeds simulation.divergence_limit_m = " << sim_.divergence_limit_m << " m";
    else
      msg << "the vehicle's state is no longer finite (NaN or Inf)";
    result_.diverged = true;
    result_.message = msg.str();
    done_ = true;
    return;
  }
  if (k_ == steps_) {
    done_ = true;
    return;
  }
  if (physics()) arrive();
}

void FlightSession::step(PositionController& controller) {
  controller.report_actuator_saturation(mixer_saturated_);
  step(controller.step_with_attitude(t_s(), measurement_.x, measurement_.attitude));
}

FlightResult FlightSession::finish() {
  result_.summary = stats_.result();
  result_.summary.flown_s = last_t_s_;
  result_.summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  result_.summary.realtime_factor =
      result_.summary.flown_s / std::max(result_.summary.wall_time_s, 1e-9);
  done_ = true;
  return std::move(result_);
}

FlightResult Simulator::run(PositionController& controller, const Trajectory& trajectory,
                            const std::function<void()>& poll, bool keep_log) const {
  FlightSession session(*this, trajectory, poll);
  session.set_logging(keep_log);
  return fly_session(session, controller);
}

FlightResult fly_session(FlightSession& session, PositionController& controller) {
  controller.reset();
  while (!session.done()) session.step(controller);
  return session.finish();
}

}  // namespace flatflight::sim
