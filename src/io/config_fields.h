#pragma once
// Internal to flatflight (not installed): the configuration's field lists. Each list names the
// keys of one section once, with the member each key sets and a line of documentation; the
// reader (FieldReader), the writer of `flatflight config` and run records (FieldWriter) and the
// reference of every key (FieldLister: config_keys(), docs/configuration.md) all walk the same
// lists, in the order the writer prints them. The rules between fields (a preset first, a
// default that depends on another key, keys allowed only with a type) stay hand-written in the
// section's parser, around the walk.
//
// A visitor V has:
//   v.field(key, T& value, doc)  T: double, Vec3, bool, std::uint64_t, std::string, an enum
//                                with enum_names(), or one of the rule types below
//   v.section(key, doc, f)       f(V') walks the section's own list
//   v.input(key, kind, doc)      a key its section's parser reads by hand and the writer does
//                                not print (it resolves into other keys: a preset's airframe,
//                                a tuning rule's bandwidth, laps)
//   v.comment(f)                 the writer prints f() as a YAML comment

#include <fmt/format.h>

#include <cstdint>
#include <string>

#include "flatflight/bridge/autopilot_dialect.h"
#include "flatflight/io/config.h"
#include "flatflight/sim/vehicle_presets.h"

namespace flatflight::io {

/// A tilt or angle kept in radians and written in degrees.
struct Degrees {
  double& radians;
};
/// A number that may also be the word `auto` (or be absent): *is_auto says which was read;
/// print_auto: the writer prints `auto` while *is_auto (else the resolved number).
struct AutoNumber {
  double& value;
  bool& is_auto;
  bool print_auto;
};
/// A limit that may be absent (NaN: none); the writer leaves an absent one out.
struct OptionalNumber {
  double& value;
};
/// A hand-over flight mode: hold or land.
struct HandOverMode {
  bridge::FlightMode& mode;
};

template <class V>
void visit_fields(V& v, sim::RigidBodyParams& b) {
  v.field("mass_kg", b.mass_kg, "mass [kg]");
  v.field("gravity_mps2", b.gravity_mps2, "gravitational acceleration [m/s^2]");
  v.field("Jx_kgm2", b.Jx_kgm2, "moment of inertia about body x (forward) [kg m^2]");
  v.field("Jy_kgm2", b.Jy_kgm2, "moment of inertia about body y (right) [kg m^2]");
  v.field("Jz_kgm2", b.Jz_kgm2, "moment of inertia about body z (down) [kg m^2]");
  v.field("Jxz_kgm2", b.Jxz_kgm2, "product of inertia xz [kg m^2]");
}

template <class V>
void visit_fields(V& v, sim::AirframeParams& a) {
  v.field("kf_N_per_radps2", a.kf_N_per_radps2, "rotor thrust per squared speed [N/(rad/s)^2]");
  v.input("max_thrust_N", "number",
          "one rotor's thrust at max_speed_radps, from a datasheet [N] (sets kf_N_per_radps2 to "
          "max_thrust_N / max_speed_radps^2; not with kf_N_per_radps2)");
  v.field("km_Nm_per_radps2", a.km_Nm_per_radps2,
          "rotor drag torque per squared speed [N m/(rad/s)^2]");
  v.field("motor_tau_s", a.motor_tau_s, "first-order motor time constant [s]");
  v.field("min_speed_radps", a.min_speed_radps, "rotor idle speed [rad/s]");
  v.field("max_speed_radps", a.max_speed_radps, "rotor top speed [rad/s]");
  v.field("mixer", a.mixer,
          "what the mixer keeps when a rotor saturates: thrust_first (collective, then roll and "
          "pitch, then yaw) or airmode (roll and pitch first)");
}

template <class V>
void visit_fields(V& v, sim::AttitudeControllerParams& a) {
  v.field("type", a.type,
          "on-board attitude loop: euler_cascade (the paper's firmware) or quaternion "
          "(tilt-prioritised, takes body-rate and torque feed-forward)");
  v.field("rate_hz", a.rate_hz, "attitude-loop rate [Hz]");
  v.field("bandwidth_radps", a.bandwidth_radps, "roll and pitch closed-loop bandwidth [rad/s]");
  v.field("damping", a.damping, "roll and pitch damping ratio");
  v.field("yaw_rate_bandwidth_radps", a.yaw_rate_bandwidth_radps,
          "yaw-rate loop bandwidth [rad/s]");
}

template <class V>
void visit_fields(V& v, sim::VehicleModel& m) {
  v.field(
      "preset", m.preset,
      "the vehicle the other keys change: hexa_paper, racer_5in, crazyflie, hummingbird, px4_sih");
  v.comment([&m] {
    const sim::VehicleDerived d = sim::derived_quantities(m);
    return fmt::format(
        "derived: thrust-to-weight {:.3g}, hover rotor speed {:.4g} rad/s, hover throttle {:.3g} "
        "of max thrust ({:.3g} of max speed)",
        d.thrust_to_weight, d.hover_speed_radps, d.hover_thrust_fraction, d.hover_speed_fraction);
  });
  visit_fields(v, m.body);
  v.input("airframe", "name",
          "rotor layout: quad_plus, quad_x, hexa_plus, hexa_x, octo_plus, octo_x (sets rotors)");
  v.input("arm_length_m", "number", "rotor distance from the centre [m] (sets rotors)");
  v.field("rotors", m.airframe.rotors,
          "list of {position_b_m, spin} (spin 1: clockwise seen from above); replaces the "
          "preset's layout");
  visit_fields(v, m.airframe);
  v.field("max_tilt_deg", Degrees{m.max_tilt_rad},
          "tilt limit of the position controller, in (0, 90) [deg]");
  v.field("max_yaw_rate_radps", m.max_yaw_rate_radps, "yaw-rate command limit [rad/s]");
  v.field("max_body_rate_radps", m.max_body_rate_radps,
          "roll and pitch rate limit of the attitude modes' commands [rad/s]");
  v.section("attitude", "the on-board attitude loop",
            [&](auto& s) { visit_fields(s, m.attitude); });
}

template <class V>
void visit_fields(V& v, FigureEightParams& f) {
  v.field("alpha_m", f.alpha_m, "figure eight (eq. 29): north amplitude [m]");
  v.field("beta_m", f.beta_m, "figure eight: east amplitude [m]");
  v.field("gamma_m", f.gamma_m, "figure eight: down amplitude [m]");
  v.field("eta_m", f.eta_m, "figure eight: height above the origin [m]");
  v.field("lap_s", f.lap_s, "figure eight: lap time [s]");
}

template <class V>
void visit_fields(V& v, CircleParams& c) {
  v.field("center_ned_m", c.center_ned_m, "circle: centre, NED [m]");
  v.field("radius_m", c.radius_m, "circle: radius [m]");
  v.field("period_s", c.period_s, "circle: lap time [s]");
}

template <class V>
void visit_fields(V& v, PathLimits& l) {
  v.field("max_speed_mps", OptionalNumber{l.max_speed_mps}, "planner speed limit [m/s] (none)");
  v.field("max_accel_mps2", OptionalNumber{l.max_accel_mps2},
          "planner acceleration limit [m/s^2] (none)");
  v.field("max_body_rate_radps", OptionalNumber{l.max_body_rate_radps},
          "planner body-rate limit [rad/s] (none)");
  v.field("rotor_margin", l.rotor_margin,
          "fraction of each rotor's speed range kept free at both ends for the feedback: the "
          "path's rotor speeds must stay inside, in [0, 0.5)");
}

template <class V>
void visit_fields(V& v, PidParams& p) {
  v.input("bandwidth_radps", "number",
          "applies the tuning rule (triple pole at -w) to every gain; explicit gains override it "
          "[rad/s]");
  v.field("kp", p.kp, "position gain per axis [1/s^2]");
  v.field("ki", p.ki, "integral gain per axis [1/s^3]");
  v.field("kd", p.kd, "velocity gain per axis [1/s]");
  v.field("k_heading", p.k_heading, "heading gain [1/s]");
  v.field("integrator_limit", p.integrator_limit, "integral clamp per axis [m s]");
}

/// The disturbance section; `*_auto`: absent or `auto` (derived from the vehicle).
template <class V>
void visit_fields(V& v, DisturbanceParams& d, bool& bandwidth_auto, bool& lag_auto) {
  v.field("enabled", d.enabled,
          "estimate the external acceleration online and fly against it (the LQR controllers)");
  v.field("bandwidth_radps", AutoNumber{d.bandwidth_radps, bandwidth_auto, false},
          "the observer's quadruple pole: higher follows faster, passes more noise [rad/s]; auto: "
          "0.8 of vehicle.attitude.bandwidth_radps, at most 0.5 / (latency_compensation_s + "
          "thrust_lag_s) and half the control rate");
  v.field("max_accel_mps2", d.max_accel_mps2, "bound on the estimate's magnitude [m/s^2]");
  v.field("thrust_lag_s", AutoNumber{d.thrust_lag_s, lag_auto, false},
          "time constant of the thrust's response to its command [s]; auto: "
          "vehicle.motor_tau_s");
  v.field("lead_s", d.lead_s, "how far ahead the feed-forward extrapolates the estimate [s]");
}

/// The controller section; `latency_auto`: absent or `auto` (the scenario's latency).
template <class V>
void visit_fields(V& v, ControllerConfig& c, bool& latency_auto) {
  ControllerParams& p = c.lqr;
  v.field("type", c.type,
          "the position controller: flatness is the paper's, the rest are baselines and the "
          "template pd_ff (core/controller_registry.h; README, `compare`)");
  v.field("output", p.output,
          "the command sent: attitude_yaw_rate (the paper's), attitude_rates, rates (flatness "
          "only; the last two need vehicle.attitude.type=quaternion)");
  v.field("rates_tilt_gain_per_s", p.rates_tilt_gain_per_s,
          "rates mode: tilt error to body rate [1/s]");
  v.field("rates_yaw_gain_per_s", p.rates_yaw_gain_per_s,
          "rates mode: heading error to yaw rate [1/s]");
  v.field("rates_lead_s", AutoNumber{p.rates_lead_s, c.rates_lead_auto, false},
          "rates mode: the feed-forward rates taken this far ahead, for the torque the interface "
          "cannot carry [s]; auto: vehicle.motor_tau_s plus 1 / the attitude loop's rate gain");
  v.field("weights_bandwidth_radps",
          AutoNumber{c.weights_bandwidth_radps, c.weights_bandwidth_auto, false},
          "the LQR weights' closed-loop bandwidth [rad/s]: the q_* keys not given are the "
          "defaults' (2 rad/s) scaled to it; 0: the defaults as listed; auto: 2/15 of "
          "vehicle.attitude.bandwidth_radps (the defaults' ratio on the paper's hexacopter)");
  v.field("q_position", p.q_position, "LQR weight on the position error [1/m^2]");
  v.field("q_velocity", p.q_velocity, "LQR weight on the velocity error [s^2/m^2]");
  v.field("q_heading", p.q_heading, "LQR weight on the heading error [1/rad^2]");
  v.field("q_position_integral", p.q_position_integral,
          "LQR weight on the integrated position error [1/(m s)^2]");
  v.field("q_heading_integral", p.q_heading_integral,
          "LQR weight on the integrated heading error [1/(rad s)^2]");
  v.field("r_acceleration", p.r_acceleration, "LQR weight on the acceleration input [s^4/m^2]");
  v.field("r_yaw_rate", p.r_yaw_rate, "LQR weight on the yaw-rate input [s^2/rad^2]");
  v.field("integrator_limit_position", p.integrator_limit_position,
          "clamp of the integrated position error per axis [m s]");
  v.field("integrator_limit_heading", p.integrator_limit_heading,
          "clamp of the integrated heading error [rad s]");
  v.field("drag_compensation_b_per_s", p.drag_compensation_b_per_s,
          "mass-normalised linear rotor drag the feed-forward includes, body axes [1/s]");
  v.field("drag_compensation_quadratic_per_m", p.drag_compensation_quadratic_per_m,
          "airframe quadratic drag rho C_d A / (2 m) the feed-forward includes [1/m]");
  v.field("thrust_adaptation_gain", p.thrust_adaptation_gain,
          "gain of the thrust-scale adaptation (0: off) [1/s]");
  v.field("latency_compensation_s", AutoNumber{c.latency_compensation_s, latency_auto, false},
          "latency the controller predicts over, in [0, 1] [s]; auto: the scenario's "
          "motion-capture latency (0 without motion capture)");
  v.field("tilt_lead_s", p.tilt_lead_s, "lead of the tilt feed-forward [s]");
  v.field("thrust_lead_s", AutoNumber{p.thrust_lead_s, c.thrust_lead_auto, false},
          "lead of the vertical feed-forward (attitude modes: thrust and torque) [s]; auto: "
          "vehicle.motor_tau_s plus half the control period");
  v.section("pid", "gains of pid, pid_ff and se3", [&](auto& s) { visit_fields(s, c.pid); });
  v.section("disturbance", "online external-acceleration estimation (the LQR controllers)",
            [&](auto& s) {
              visit_fields(s, p.disturbance, c.disturbance_bandwidth_auto, c.disturbance_lag_auto);
            });
}

template <class V>
void visit_fields(V& v, sim::DragParams& d) {
  v.field("enabled", d.enabled, "aerodynamic drag on (environment.aero picks the model)");
  v.field("rotor_drag_b_Nspm", d.rotor_drag_b_Nspm, "linear rotor drag, body axes [N/(m/s)]");
  v.field("body_cda_m2", d.body_cda_m2, "airframe drag coefficient times area [m^2]");
  v.field("air_density_kgpm3", d.air_density_kgpm3, "air density [kg/m^3]");
}

template <class V>
void visit_fields(V& v, sim::WindParams& w) {
  v.field("enabled", w.enabled, "wind on");
  v.field("mean_ned_mps", w.mean_ned_mps, "mean wind velocity, NED [m/s]");
  v.field("gust_sigma_mps", w.gust_sigma_mps, "gust standard deviation per axis [m/s]");
  v.field("gust_tau_s", w.gust_tau_s, "gust correlation time [s]");
}

template <class V>
void visit_fields(V& v, sim::MotionCaptureParams& m) {
  v.field("enabled", m.enabled, "the controller sees motion capture (noise, latency)");
  v.field("position_sigma_m", m.position_sigma_m, "position noise [m]");
  v.field("velocity_sigma_mps", m.velocity_sigma_mps, "velocity-estimate noise [m/s]");
  v.field("attitude_sigma_rad", m.attitude_sigma_rad, "attitude noise [rad]");
  v.field("latency_s", m.latency_s, "measurement latency [s]");
}

template <class V>
void visit_fields(V& v, sim::ModelMismatchParams& m) {
  v.field("mass_fraction", m.mass_fraction,
          "the mass the controller believes over the vehicle's, minus 1 [-] (paper: the vehicle "
          "5% heavier)");
  v.field("kf_fraction", m.kf_fraction,
          "the thrust constant the controller and mixer believe over the rotors', minus 1 [-] "
          "(paper: the rotors 5% weaker)");
}

template <class V>
void visit_fields(V& v, sim::RotorAeroParams& r) {
  v.field("rotor_drag_inplane", r.rotor_drag_inplane,
          "rotor drag in the rotor plane per rotor speed, per rotor [N/(m/s) per rad/s]");
  v.field("rotor_drag_axial", r.rotor_drag_axial,
          "rotor drag along the rotor axis per rotor speed, per rotor [N/(m/s) per rad/s]");
  v.field("translational_lift_Ns2pm2", r.translational_lift_Ns2pm2,
          "thrust gained per squared in-plane airspeed [N/(m/s)^2]");
  v.field("parasitic_b_Ns2pm2", r.parasitic_b_Ns2pm2,
          "airframe drag 1/2 rho C_D A per body axis [N/(m/s)^2]");
}

/// The environment section: overrides on top of the scenario preset.
template <class V>
void visit_fields(V& v, sim::ScenarioParams& s) {
  v.field("aero", s.aero,
          "the aerodynamics flown with drag.enabled: linear (drag section) or rotor (rotor_aero "
          "section; environment.h)");
  v.section("drag", "drag on the vehicle", [&](auto& x) { visit_fields(x, s.drag); });
  v.section("rotor_aero", "the rotor aerodynamics' coefficients (aero = rotor)",
            [&](auto& x) { visit_fields(x, s.rotor_aero); });
  v.section("wind", "the air's motion", [&](auto& x) { visit_fields(x, s.wind); });
  v.section("motion_capture", "what the controller measures",
            [&](auto& x) { visit_fields(x, s.motion_capture); });
  v.section("mismatch", "what the controller does not know",
            [&](auto& x) { visit_fields(x, s.mismatch); });
}

template <class V>
void visit_fields(V& v, sim::SimulationParams& p) {
  v.field("physics_rate_hz", p.physics_rate_hz, "RK4 rate [Hz]");
  v.field("control_rate_hz", p.control_rate_hz, "position-controller rate [Hz]");
  v.input("laps", "number", "flight length in laps of a periodic trajectory");
  v.field("duration_s", p.duration_s,
          "flight length [s] (default: two laps; a planned path and 5 s; a hover 30 s)");
  v.field("metrics_start_s", p.metrics_start_s,
          "errors are counted from this time on [s] (default: 0 for a planned path, else min(5 "
          "s, a quarter of the flight))");
  v.field("metrics_end_s", OptionalNumber{p.metrics_end_s},
          "... up to this time [s], the rest reported apart (default: a planned path's end, the "
          "hover after it apart; else the flight's end)");
  v.field("error_bound_m", OptionalNumber{p.error_bound_m},
          "the error bound the figures draw [m] (default: trajectory.corridor_m when set, else "
          "the paper's, 0.10 m with a constant heading and 0.15 m otherwise)");
  v.field("seed", p.seed, "seed of the wind and the sensor noise");
  v.field("divergence_limit_m", p.divergence_limit_m,
          "the flight stops when the position error passes this [m]");
  v.field("force", p.force, "fly even when the pre-flight feasibility check fails");
}

template <class V>
void visit_fields(V& v, offboard::OffboardParams& p) {
  v.field("autopilot", p.autopilot, "the autopilot's dialect: px4 or ardupilot");
  v.field("telemetry_rate_hz", p.telemetry_rate_hz, "requested state stream rate [Hz]");
  v.field("telemetry_timeout_s", p.telemetry_timeout_s,
          "failsafe when no state arrives for this long [s]");
  v.field("connect_timeout_s", p.connect_timeout_s, "give up when no heartbeat arrives [s]");
  v.field("stream_before_mode_s", p.stream_before_mode_s,
          "setpoints streamed before offboard mode is asked for [s]");
  v.field("command_timeout_s", p.command_timeout_s, "wait for a command's acknowledgement [s]");
  v.field("arm_wait_s", p.arm_wait_s, "wait for the vehicle to be armed [s]");
  v.field("max_start_distance_m", p.max_start_distance_m,
          "refuse to start farther than this from the trajectory's start [m]");
  v.field("ramp_speed_mps", p.ramp.max_speed_mps, "ramp to the start: speed limit [m/s]");
  v.field("ramp_accel_mps2", p.ramp.max_accel_mps2,
          "ramp to the start: acceleration limit [m/s^2]");
  v.field("ramp_yaw_rate_radps", p.ramp.max_yaw_rate_radps,
          "ramp to the start: yaw-rate limit [rad/s]");
  v.field("hold_s", p.hold_s, "hover at the start before the trajectory [s]");
  v.field("max_position_error_m", p.max_position_error_m,
          "failsafe when the position error passes this [m]");
  v.field("end", HandOverMode{p.end_mode}, "mode handed over to at the end: hold or land");
  v.field("failsafe", HandOverMode{p.failsafe_mode},
          "mode handed over to on a failsafe: hold or land");
  v.field("hover_estimator", p.hover_estimator, "estimate the hover throttle in flight");
  v.field("velocity_from_position", p.velocity_from_position,
          "fly on the velocity of the reported positions (a constant-acceleration filter), not "
          "the reported velocity: PX4's EKF2 on GPS reports one 0.3 m/s away from its own "
          "position's rate (docs/offboard.md)");
  v.field("state_delay_s", AutoNumber{p.state_delay_s, p.state_delay_auto, true},
          "how much older a state is than its stamp; the hover estimator sets it against the "
          "thrust sent that much earlier [s]; auto: controller.latency_compensation_s");
  v.section("thrust", "thrust to throttle", [&](auto& s) {
    s.field("hover_throttle", AutoNumber{p.thrust.hover_throttle, p.hover_throttle_auto, true},
            "throttle that hovers, in (0, 1); auto: from the vehicle's description");
    s.field("curve_factor", p.thrust.curve_factor,
            "thrust curve: 0 linear in throttle, 1 quadratic (PX4 THR_MDL_FAC; 0 on ArduPilot, "
            "which linearises its motors itself)");
    s.field("lag_s", AutoNumber{p.thrust_lag_s, p.thrust_lag_auto, true},
            "the motors' time constant, by which the hover estimator delays the thrust sent [s]; "
            "auto: vehicle.motor_tau_s");
  });
  v.section("mocap",
            "motion capture: the controller flies on it and forwards it to the "
            "autopilot's estimator (docs/offboard.md)",
            [&](auto& s) {
              s.field("source", p.mocap.source,
                      "none, vrpn://TRACKER@HOST[:PORT] (Vicon Tracker, Motive, Qualisys; port "
                      "3883 by default) or udpin://HOST:PORT (MAVLink ODOMETRY from a bridge)");
              s.field("sensor", p.mocap.sensor, "the VRPN tracker's sensor");
              s.field("frame", p.mocap.frame,
                      "the VRPN stream's world frame: z_up (Vicon, Qualisys: north +x), y_up "
                      "(Motive's default: north +x), enu or ned");
              s.field("latency_s", p.mocap.latency_s,
                      "how old a pose is when it arrives; its forwarded time stamp is that much "
                      "earlier [s]");
              s.field("forward", p.mocap.forward,
                      "send the poses to the autopilot's estimator (PX4 ODOMETRY for EKF2's "
                      "external vision, ArduPilot VISION_POSITION_ESTIMATE)");
              s.field("forward_rate_hz", p.mocap.forward_rate_hz,
                      "at most this many poses a second to the estimator [Hz]");
              s.field("noise_m", p.mocap.filter.noise_m,
                      "a pose's position noise, for the velocity filter and the variance sent [m]");
              s.field("jerk_noise", p.mocap.filter.jerk_noise,
                      "the velocity filter's jerk noise density [m/s^3/sqrt(Hz)]: higher follows "
                      "turns closer, lower is smoother");
            });
}

template <class V>
void visit_fields(V& v, ReferenceConfig& r) {
  v.field("rate_hz", r.rate_hz, "`flatflight reference` sampling rate [Hz]");
  v.field("duration_s", r.duration_s, "`flatflight reference` length [s] (0: one lap)");
}

}  // namespace flatflight::io
