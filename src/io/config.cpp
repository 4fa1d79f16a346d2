#include "flatflight/io/config.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "flatflight/core/errors.h"
#include "flatflight/core/latency_compensation.h"
#include "flatflight/core/se3_controller.h"
#include "flatflight/core/tracking_controller.h"
#include "flatflight/io/path_file.h"
#include "flatflight/sim/attitude_controller.h"
#include "flatflight/sim/vehicle_presets.h"

namespace flatflight::io {
namespace {

// A value echoed in a message is cut to this many characters (a 4 MB list must not give a
// 4 MB message).
constexpr std::size_t kEchoLimit = 80;

std::string echo(const std::string& value) {
  if (value.size() <= kEchoLimit) return value;
  return value.substr(0, kEchoLimit) + "... (" + std::to_string(value.size()) + " characters)";
}

[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& rule) {
  throw ConfigError(echo(key) + " = '" + echo(value) + "' is not allowed: " + rule);
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// A map of the YAML tree at a dotted path; remembers which keys were read so that the rest can
// be reported as unknown.
class Section {
 public:
  Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
      fail(path_.empty() ? "config" : path_, scalar_text(node_),
           "must be a section (a map of keys)");
  }

  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  // True when the key holds a value. An explicit null (`key: ~`, `key:`, Python None) is an
  // error rather than a silent default.
  bool has(const std::string& k) {
    known_.insert(k);
    if (!(node_ && node_.IsMap() && node_[k])) return false;
    if (node_[k].IsNull())
      fail(key(k), "null", "must have a value (leave the key out to use the default)");
    return true;
  }

  YAML::Node raw(const std::string& k) { return has(k) ? node_[k] : YAML::Node(); }

  Section sub(const std::string& k) {
    known_.insert(k);
    return Section(node_ && node_.IsMap() ? node_[k] : YAML::Node(), key(k));
  }

  void number(const std::string& k, double& out) {
    if (!has(k)) return;
    out = parse_number(node_[k], key(k));
  }

  void vec3(const std::string& k, Vec3& out) {
    if (!has(k)) return;
    const YAML::Node n = node_[k];
    if (!n.IsSequence() || n.size() != 3)
      fail(key(k), scalar_text(n), "must be a list of 3 numbers");
    for (std::size_t i = 0; i < 3; ++i)
      out(static_cast<int>(i)) = parse_number(n[i], key(k) + "[" + std::to_string(i) + "]");
  }

  void boolean(const std::string& k, bool& out) {
    if (!has(k)) return;
    const YAML::Node n = node_[k];
    const std::string t = n.IsScalar() ? n.Scalar() : scalar_text(n);
    if (t == "true")
      out = true;
    else if (t == "false")
      out = false;
    else
      fail(key(k), t, "must be true or false");
  }

  void text(const std::string& k, std::string& out) {
    if (!has(k)) return;
    const YAML::Node n = node_[k];
    if (!n.IsScalar()) fail(key(k), scalar_text(n), "must be a single word");
    out = n.Scalar();
  }

  void seed(const std::string& k, std::uint64_t& out) {
    if (!has(k)) return;
    const YAML::Node n = node_[k];
    const std::string t = n.IsScalar() ? n.Scalar() : scalar_text(n);
    std::uint64_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
      fail(key(k), t, "must be a whole number >= 0");
    out = v;
  }

  // Every key of the map must have been read.
  void finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar())
        fail((path_.empty() ? "config" : path_) + " key", scalar_text(kv.first),
             "keys must be plain words");
      const std::string k = kv.first.Scalar();
      if (!known_.count(k)) {
        std::string allowed;
        for (const auto& a : known_) allowed += (allowed.empty() ? "" : ", ") + a;
        throw ConfigError("unknown key '" + key(k) + "'; allowed keys" +
                          (path_.empty() ? "" : " in '" + path_ + "'") + ": " + allowed);
      }
    }
  }

  static double parse_number(const YAML::Node& n, const std::string& key) {
    const std::string t = n.IsScalar() ? n.Scalar() : scalar_text(n);
    double v = 0.0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (!n.IsScalar() || t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() ||
        !std::isfinite(v))
      fail(key, t, "must be a finite number");
    return v;
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> known_;
};

void check(const std::string& message, const std::string& prefix) {
  if (!message.empty()) throw ConfigError(prefix + message);
}

void parse_vehicle(Section s, sim::VehicleModel& v) {
  // A preset first; every other key overrides it. Changing the mass or the rotors without
  // giving the inertia takes the point-mass model's inertia (vehicle_presets.h), not the
  // preset's.
  std::string preset = v.preset;
  s.text("preset", preset);
  v = sim::vehicle_preset(preset);
  const bool reshaped =
      s.has("mass_kg") || s.has("airframe") || s.has("arm_length_m") || s.has("rotors");
  const bool inertia_given =
      s.has("Jx_kgm2") || s.has("Jy_kgm2") || s.has("Jz_kgm2") || s.has("Jxz_kgm2");
  s.number("mass_kg", v.body.mass_kg);
  s.number("gravity_mps2", v.body.gravity_mps2);
  s.number("Jx_kgm2", v.body.Jx_kgm2);
  s.number("Jy_kgm2", v.body.Jy_kgm2);
  s.number("Jz_kgm2", v.body.Jz_kgm2);
  s.number("Jxz_kgm2", v.body.Jxz_kgm2);
  if (s.has("airframe") || s.has("arm_length_m")) {
    std::string airframe = v.preset == "hexa_paper" ? "hexa_x" : "quad_x";
    double arm = 0.0;
    for (const auto& r : v.airframe.rotors) arm = std::max(arm, r.position_b_m.head<2>().norm());
    s.text("airframe", airframe);
    s.number("arm_length_m", arm);
    v.airframe.rotors = sim::rotor_layout(airframe, arm);
  }
  if (s.has("rotors")) {
    const YAML::Node list = s.raw("rotors");
    if (!list.IsSequence())
      fail(s.key("rotors"), scalar_text(list), "must be a list of {position_b_m, spin}");
    v.airframe.rotors.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      Section r(list[i], s.key("rotors") + "[" + std::to_string(i) + "]");
      sim::Rotor rotor;
      double spin = 1.0;
      r.vec3("position_b_m", rotor.position_b_m);
      r.number("spin", spin);
      if (spin != 1.0 && spin != -1.0) fail(r.key("spin"), std::to_string(spin), "must be 1 or -1");
      rotor.spin = static_cast<int>(spin);
      r.finish();
      v.airframe.rotors.push_back(rotor);
    }
  }
  s.number("kf_N_per_radps2", v.airframe.kf_N_per_radps2);
  s.number("km_Nm_per_radps2", v.airframe.km_Nm_per_radps2);
  s.number("motor_tau_s", v.airframe.motor_tau_s);
  s.number("min_speed_radps", v.airframe.min_speed_radps);
  s.number("max_speed_radps", v.airframe.max_speed_radps);
  using Priority = sim::AirframeParams::MixerPriority;
  std::string mixer = v.airframe.mixer == Priority::kAirmode ? "airmode" : "thrust_first";
  s.text("mixer", mixer);
  if (mixer != "airmode" && mixer != "thrust_first")
    fail(s.key("mixer"), mixer, "use one of thrust_first, airmode");
  v.airframe.mixer = mixer == "airmode" ? Priority::kAirmode : Priority::kThrustFirst;
  double tilt_deg = v.max_tilt_rad / kDegToRad;
  s.number("max_tilt_deg", tilt_deg);
  if (!(tilt_deg > 0.0 && tilt_deg < 90.0))
    fail(s.key("max_tilt_deg"), std::to_string(tilt_deg), "must be in (0, 90)");
  v.max_tilt_rad = tilt_deg * kDegToRad;
  s.number("max_yaw_rate_radps", v.max_yaw_rate_radps);
  s.number("max_body_rate_radps", v.max_body_rate_radps);
  Section a = s.sub("attitude");
  std::string attitude_type = sim::to_string(v.attitude.type);
  a.text("type", attitude_type);
  const auto parsed_type = sim::parse_attitude_type(attitude_type);
  if (!parsed_type) fail(a.key("type"), attitude_type, "use one of euler_cascade, quaternion");
  v.attitude.type = *parsed_type;
  a.number("rate_hz", v.attitude.rate_hz);
  a.number("bandwidth_radps", v.attitude.bandwidth_radps);
  a.number("damping", v.attitude.damping);
  a.number("yaw_rate_bandwidth_radps", v.attitude.yaw_rate_bandwidth_radps);
  a.finish();
  s.finish();
  if (reshaped && !inertia_given && v.body.mass_kg > 0.0 && v.airframe.validate().empty())
    sim::set_point_mass_inertia(v.body, v.airframe.rotors);
  check(v.validate(), "vehicle.");
}

// trajectory.waypoints_ned_m (or a waypoints_file's list) into w; list_key names it in errors.
void parse_waypoint_list(const YAML::Node& list, const std::string& list_key, WaypointParams& w) {
  // Each entry: [n, e, d], or {position_ned_m: [n, e, d], stop, hold_s, velocity_ned_mps,
  // psi_rad}.
  {
    if (!list.IsSequence())
      fail(list_key, scalar_text(list),
           "must be a list of [n, e, d] points or {position_ned_m, stop, hold_s, "
           "velocity_ned_mps, psi_rad} maps");
    w.waypoints_ned_m.clear();
    w.constraints.clear();
    std::vector<WaypointConstraint> constraints;
    bool any = false;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = list_key + "[" + std::to_string(i) + "]";
      Vec3 p = Vec3::Zero();
      WaypointConstraint wc;
      if (list[i].IsMap()) {
        Section e(list[i], key);
        if (!e.has("position_ned_m")) fail(key, scalar_text(list[i]), "needs position_ned_m");
        e.vec3("position_ned_m", p);
        e.boolean("stop", wc.stop);
        e.number("hold_s", wc.hold_s);
        if (e.has("velocity_ned_mps")) {
          Vec3 v;
          e.vec3("velocity_ned_mps", v);
          wc.velocity_ned_mps = v;
        }
        if (e.has("psi_rad")) {
          double psi = 0.0;
          e.number("psi_rad", psi);
          wc.psi_rad = psi;
        }
        e.finish();
        any = true;
      } else {
        if (!list[i].IsSequence() || list[i].size() != 3)
          fail(key, scalar_text(list[i]), "must be a list of 3 numbers");
        for (std::size_t k = 0; k < 3; ++k)
          p(static_cast<int>(k)) =
              Section::parse_number(list[i][k], key + "[" + std::to_string(k) + "]");
      }
      w.waypoints_ned_m.push_back(p);
      constraints.push_back(wc);
    }
    if (any) w.constraints = constraints;
  }
}

void parse_trajectory(Section s, TrajectoryConfig& t, const ConfigDefaults& d) {
  std::string type = "figure_eight";
  s.text("type", type);
  if (type == "figure_eight")
    t.type = TrajectoryConfig::Type::kFigureEight;
  else if (type == "circle")
    t.type = TrajectoryConfig::Type::kCircle;
  else if (type == "hover")
    t.type = TrajectoryConfig::Type::kHover;
  else if (type == "waypoints" || type == "samples")
    t.type = TrajectoryConfig::Type::kWaypoints;
  else
    fail(s.key("type"), type, "use one of figure_eight, circle, hover, waypoints, samples");
  const bool samples = type == "samples";

  HeadingProfile h;
  const bool periodic =
      t.type == TrajectoryConfig::Type::kFigureEight || t.type == TrajectoryConfig::Type::kCircle;
  h.mode = periodic ? d.heading : HeadingProfile::Mode::kConstant;
  std::string mode;
  s.text("heading", mode);
  if (!mode.empty()) {
    const auto parsed = parse_heading_mode(mode);
    if (!parsed)
      fail(s.key("heading"), mode, "use one of constant, rotating, rate, waypoints, along_path");
    h.mode = *parsed;
  }
  s.number("psi0_rad", h.psi0_rad);
  s.number("heading_rate_radps", h.rate_radps);
  s.number("heading_min_speed_mps", h.min_speed_mps);
  if (s.has("heading_min_speed_mps") && h.mode != HeadingProfile::Mode::kAlongPath)
    fail(s.key("heading_min_speed_mps"), std::to_string(h.min_speed_mps),
         "only used with trajectory.heading=along_path");
  if (s.has("heading_rate_radps") && h.mode != HeadingProfile::Mode::kRate)
    fail(s.key("heading_rate_radps"), std::to_string(h.rate_radps),
         "only used with trajectory.heading=rate");

  auto& f = t.figure_eight;
  s.number("alpha_m", f.alpha_m);
  s.number("beta_m", f.beta_m);
  s.number("gamma_m", f.gamma_m);
  s.number("eta_m", f.eta_m);
  s.number("lap_s", f.lap_s);
  f.heading = h;
  auto& c = t.circle;
  s.vec3("center_ned_m", c.center_ned_m);
  s.number("radius_m", c.radius_m);
  s.number("period_s", c.period_s);
  c.heading = h;
  s.vec3("position_ned_m", t.hover.p_ned_m);
  t.hover.heading = h;
  auto& w = t.waypoints;
  if (s.has("waypoints_file") && s.has("waypoints_ned_m"))
    fail(s.key("waypoints_file"), scalar_text(s.raw("waypoints_file")),
         "give waypoints_file or waypoints_ned_m, not both");
  if (s.has("waypoints_ned_m"))
    parse_waypoint_list(s.raw("waypoints_ned_m"), s.key("waypoints_ned_m"), w);
  if (s.has("waypoints_file")) {
    std::string file;
    s.text("waypoints_file", file);
    if (t.type != TrajectoryConfig::Type::kWaypoints || samples)
      fail(s.key("waypoints_file"), file, "only used with trajectory.type=waypoints");
    const bool yaml = file.size() > 5 && (file.ends_with(".yaml") || file.ends_with(".yml"));
    if (yaml) {
      YAML::Node doc;
      try {
        doc = YAML::LoadFile(file);
      } catch (const YAML::BadFile&) {
        throw ConfigError(s.key("waypoints_file") + " = '" + file + "': cannot be read");
      } catch (const YAML::Exception& e) {
        throw ConfigError(file + ": not valid YAML: " + e.what());
      }
      if (doc.IsMap() && doc["waypoints_ned_m"]) doc = doc["waypoints_ned_m"];
      parse_waypoint_list(doc, file, w);
    } else {
      const auto rows = read_waypoints_csv(file);
      w.waypoints_ned_m.clear();
      w.constraints.clear();
      for (const auto& r : rows) {
        w.waypoints_ned_m.push_back(r.p_ned_m);
        if (r.psi_rad) {
          WaypointConstraint heading;
          heading.psi_rad = r.psi_rad;
          w.constraints.push_back(heading);
        }
      }
      // A heading column: the heading per waypoint, unless the config chose another.
      if (!w.constraints.empty() && mode.empty()) h.mode = HeadingProfile::Mode::kWaypoints;
    }
  }
  if (samples) {
    if (!s.has("samples_file"))
      fail(s.key("type"), "samples",
           "needs trajectory.samples_file (a CSV of t_s, pn_m, pe_m, pd_m, psi_rad)");
    if (!mode.empty())
      fail(s.key("heading"), mode,
           "is not used with type=samples: the heading is the samples' psi_rad");
    s.text("samples_file", t.samples_file);
    w = samples_path(read_samples_csv(t.samples_file), t.samples_file);
    h = w.heading;
  } else if (s.has("samples_file")) {
    fail(s.key("samples_file"), scalar_text(s.raw("samples_file")),
         "only used with trajectory.type=samples");
  }
  if (s.has("segment_s")) {
    const YAML::Node list = s.raw("segment_s");
    if (!list.IsSequence())
      fail(s.key("segment_s"), scalar_text(list), "must be a list of numbers");
    w.segment_s.clear();
    for (std::size_t i = 0; i < list.size(); ++i)
      w.segment_s.push_back(
          Section::parse_number(list[i], s.key("segment_s") + "[" + std::to_string(i) + "]"));
  }
  s.number("speed_mps", w.speed_mps);
  w.heading = h;
  s.number("max_speed_mps", t.limits.max_speed_mps);
  s.number("max_accel_mps2", t.limits.max_accel_mps2);
  s.number("max_body_rate_radps", t.limits.max_body_rate_radps);
  check(t.limits.validate(""), "trajectory.");
  std::string allocation = "none";
  s.text("time_allocation", allocation);
  if (allocation != "none") {
    TimeAllocationParams a;
    if (allocation == "weighted")
      a.objective = TimeAllocationParams::Objective::kWeighted;
    else if (allocation != "fastest")
      fail(s.key("time_allocation"), allocation, "use one of none, fastest, weighted");
    if (t.type != TrajectoryConfig::Type::kWaypoints || samples)
      fail(s.key("time_allocation"), allocation, "only used with trajectory.type=waypoints");
    if (s.has("segment_s"))
      fail(s.key("segment_s"), scalar_text(s.raw("segment_s")),
           "is chosen by trajectory.time_allocation; give one or the other");
    a.limits = t.limits;
    t.allocation = a;
  }
  if (s.has("time_weight")) {
    if (!t.allocation || t.allocation->objective != TimeAllocationParams::Objective::kWeighted)
      fail(s.key("time_weight"), scalar_text(s.raw("time_weight")),
           "only used with trajectory.time_allocation=weighted");
    s.number("time_weight", t.allocation->time_weight);
  }
  if (t.allocation) check(t.allocation->validate(), "");
  s.number("corridor_m", t.corridor_m);
  s.text("planned", t.plan_note);  // a record of what the planner did; replanning replaces it
  if (s.has("corridor_m") && t.type != TrajectoryConfig::Type::kWaypoints)
    fail(s.key("corridor_m"), scalar_text(s.raw("corridor_m")),
         "only used with trajectory.type=waypoints");
  s.finish();
  switch (t.type) {
    case TrajectoryConfig::Type::kFigureEight:
      check(f.validate(), "trajectory.");
      break;
    case TrajectoryConfig::Type::kCircle:
      check(c.validate(), "trajectory.");
      break;
    case TrajectoryConfig::Type::kHover:
      check(t.hover.validate(), "trajectory.");
      break;
    case TrajectoryConfig::Type::kWaypoints:
      check(w.validate(), "trajectory.");
      break;
  }
}

// Waypoints with time allocation or a corridor: plan once, with the vehicle the controller
// believes, and keep the result (times, inserted points) as the configuration flown.
void plan_trajectory(Config& c) {
  TrajectoryConfig& t = c.trajectory;
  if (t.type != TrajectoryConfig::Type::kWaypoints || (!t.allocation && std::isnan(t.corridor_m)))
    return;
  WaypointPlanParams p;
  p.path = t.waypoints;
  p.allocation = t.allocation;
  p.corridor_m = t.corridor_m;
  const WaypointPlan plan = plan_waypoints(p, c.vehicle.controller_view(c.scenario.mismatch));
  std::ostringstream note;
  if (t.allocation)
    note << "segment_s chosen by time_allocation=" << to_string(t.allocation->objective)
         << (t.allocation->objective == TimeAllocationParams::Objective::kWeighted
                 ? " (time_weight " + std::to_string(t.allocation->time_weight) + ")"
                 : "");
  const std::size_t added = plan.path.waypoints_ned_m.size() - t.waypoints.waypoints_ned_m.size();
  if (added > 0)
    note << (t.allocation ? "; " : "") << added << " waypoints inserted to meet corridor_m";
  if (!note.str().empty()) t.plan_note = note.str();  // else keep the recorded one
  t.waypoints = plan.path;
}

// Returns true when latency_compensation_s is left to the scenario (absent or "auto").
bool parse_controller(Section s, ControllerConfig& c, const sim::VehicleModel& v) {
  std::string type = to_string(c.type);
  s.text("type", type);
  const auto parsed = parse_controller_type(type);
  if (!parsed)
    fail(s.key("type"), type, "use one of flatness, lqr_no_ff, pid, pid_ff, se3, small_angle");
  auto& p = c.lqr;
  std::string output = to_string(p.output);
  s.text("output", output);
  const auto mode = parse_command_mode(output);
  if (!mode) fail(s.key("output"), output, "use one of attitude_yaw_rate, attitude_rates, rates");
  p.output = *mode;
  if (p.output != CommandMode::kAttitudeYawRate && *parsed != ControllerType::kFlatness)
    fail(s.key("output"), output,
         "only controller.type = flatness flies it; the baselines send attitude_yaw_rate");
  if (!v.attitude.accepts(p.output))
    fail(s.key("output"), output,
         std::string("vehicle.attitude.type = ") + sim::to_string(v.attitude.type) +
             " accepts only attitude_yaw_rate; set vehicle.attitude.type = quaternion");
  s.number("rates_tilt_gain_per_s", p.rates_tilt_gain_per_s);
  s.number("rates_yaw_gain_per_s", p.rates_yaw_gain_per_s);
  s.vec3("q_position", p.q_position);
  s.vec3("q_velocity", p.q_velocity);
  s.number("q_heading", p.q_heading);
  s.vec3("q_position_integral", p.q_position_integral);
  s.number("q_heading_integral", p.q_heading_integral);
  s.vec3("r_acceleration", p.r_acceleration);
  s.number("r_yaw_rate", p.r_yaw_rate);
  s.vec3("integrator_limit_position", p.integrator_limit_position);
  s.vec3("drag_compensation_b_per_s", p.drag_compensation_b_per_s);
  s.number("drag_compensation_quadratic_per_m", p.drag_compensation_quadratic_per_m);
  s.number("thrust_adaptation_gain", p.thrust_adaptation_gain);
  s.number("integrator_limit_heading", p.integrator_limit_heading);
  const bool latency_auto =
      !s.has("latency_compensation_s") || scalar_text(s.raw("latency_compensation_s")) == "auto";
  if (!latency_auto) s.number("latency_compensation_s", c.latency_compensation_s);
  if (!(c.latency_compensation_s >= 0.0 && c.latency_compensation_s <= 1.0))
    fail(s.key("latency_compensation_s"), std::to_string(c.latency_compensation_s),
         "must be in [0, 1] s (0: none)");
  s.number("tilt_lead_s", p.tilt_lead_s);
  s.number("thrust_lead_s", p.thrust_lead_s);
  c.select(*parsed);
  Section pid = s.sub("pid");
  double w = PidParams::kDefaultBandwidth_radps;
  pid.number("bandwidth_radps", w);
  if (pid.has("bandwidth_radps")) {
    if (!(w > 0.0 && w <= 100.0))
      fail(pid.key("bandwidth_radps"), scalar_text(pid.raw("bandwidth_radps")),
           "must be in (0, 100] rad/s");
    const bool ff = c.pid.feed_forward;
    c.pid = PidParams::tuned(w, PidParams::kDefaultIntegratorAuthority_mps2);
    c.pid.feed_forward = ff;
  }
  pid.vec3("kp", c.pid.kp);
  pid.vec3("ki", c.pid.ki);
  pid.vec3("kd", c.pid.kd);
  pid.number("k_heading", c.pid.k_heading);
  pid.vec3("integrator_limit", c.pid.integrator_limit);
  pid.finish();
  s.finish();
  check(p.validate(), "controller.");
  return latency_auto;
  check(c.pid.validate(), "controller.pid.");
}

void parse_environment(Section s, sim::ScenarioParams& sc) {
  Section d = s.sub("drag");
  d.boolean("enabled", sc.drag.enabled);
  d.vec3("rotor_drag_b_Nspm", sc.drag.rotor_drag_b_Nspm);
  d.number("body_cda_m2", sc.drag.body_cda_m2);
  d.number("air_density_kgpm3", sc.drag.air_density_kgpm3);
  d.finish();
  Section w = s.sub("wind");
  w.boolean("enabled", sc.wind.enabled);
  w.vec3("mean_ned_mps", sc.wind.mean_ned_mps);
  w.number("gust_sigma_mps", sc.wind.gust_sigma_mps);
  w.number("gust_tau_s", sc.wind.gust_tau_s);
  w.finish();
  Section m = s.sub("motion_capture");
  m.boolean("enabled", sc.motion_capture.enabled);
  m.number("position_sigma_m", sc.motion_capture.position_sigma_m);
  m.number("velocity_sigma_mps", sc.motion_capture.velocity_sigma_mps);
  m.number("attitude_sigma_rad", sc.motion_capture.attitude_sigma_rad);
  m.number("latency_s", sc.motion_capture.latency_s);
  m.finish();
  Section mm = s.sub("mismatch");
  mm.number("mass_fraction", sc.mismatch.mass_fraction);
  mm.number("kf_fraction", sc.mismatch.kf_fraction);
  mm.finish();
  s.finish();
  check(sc.validate(), "environment.");
}

void parse_simulation(Section s, sim::SimulationParams& p, const TrajectoryConfig& t) {
  const double period = make_trajectory(t)->period_s();
  // Two laps of a periodic trajectory; a waypoint path once, then 5 s at the last point.
  p.duration_s = t.type == TrajectoryConfig::Type::kWaypoints ? period + 5.0
                 : period > 0.0                               ? 2.0 * period
                                                              : 30.0;
  double laps = 0.0;
  s.number("laps", laps);
  if (s.has("laps")) {
    if (!(laps > 0.0 && period > 0.0))
      fail(s.key("laps"), std::to_string(laps), "must be > 0, for a trajectory with a period");
    p.duration_s = laps * period;
    if (p.duration_s > sim::kMaxDuration_s)
      fail(s.key("laps"), scalar_text(s.raw("laps")),
           "laps of " + std::to_string(period) + " s must last at most 1e5 s");
  }
  s.number("duration_s", p.duration_s);
  if (s.has("laps") && s.has("duration_s"))
    fail(s.key("duration_s"), std::to_string(p.duration_s), "give laps or duration_s, not both");
  p.metrics_start_s = std::min(5.0, 0.25 * p.duration_s);  // a settling start, shorter if short
  s.number("physics_rate_hz", p.physics_rate_hz);
  s.number("control_rate_hz", p.control_rate_hz);
  s.number("metrics_start_s", p.metrics_start_s);
  s.seed("seed", p.seed);
  s.number("divergence_limit_m", p.divergence_limit_m);
  s.boolean("force", p.force);
  s.finish();
  // A path longer than a flight may be (a 100,000-waypoint plan) is still a valid trajectory
  // to plan and check: its defaulted duration is refused when it is flown (the simulator
  // validates again), not here.
  const bool defaulted = !s.has("duration_s") && !s.has("laps");
  const std::string problem = p.validate();
  if (!problem.empty() && !(defaulted && problem.rfind("duration_s", 0) == 0))
    check(problem, "simulation.");
}

// The link section's numbers: one table for parsing and for dump_config.
struct LinkNumber {
  const char* key;
  double& (*field)(offboard::OffboardParams&);
};
const LinkNumber kLinkNumbers[] = {
    {"telemetry_rate_hz",
     [](offboard::OffboardParams& p) -> double& { return p.telemetry_rate_hz; }},
    {"telemetry_timeout_s",
     [](offboard::OffboardParams& p) -> double& { return p.telemetry_timeout_s; }},
    {"connect_timeout_s",
     [](offboard::OffboardParams& p) -> double& { return p.connect_timeout_s; }},
    {"stream_before_mode_s",
     [](offboard::OffboardParams& p) -> double& { return p.stream_before_mode_s; }},
    {"command_timeout_s",
     [](offboard::OffboardParams& p) -> double& { return p.command_timeout_s; }},
    {"arm_wait_s", [](offboard::OffboardParams& p) -> double& { return p.arm_wait_s; }},
    {"max_start_distance_m",
     [](offboard::OffboardParams& p) -> double& { return p.max_start_distance_m; }},
    {"ramp_speed_mps", [](offboard::OffboardParams& p) -> double& { return p.ramp.max_speed_mps; }},
    {"ramp_accel_mps2",
     [](offboard::OffboardParams& p) -> double& { return p.ramp.max_accel_mps2; }},
    {"ramp_yaw_rate_radps",
     [](offboard::OffboardParams& p) -> double& { return p.ramp.max_yaw_rate_radps; }},
    {"hold_s", [](offboard::OffboardParams& p) -> double& { return p.hold_s; }},
    {"max_position_error_m",
     [](offboard::OffboardParams& p) -> double& { return p.max_position_error_m; }},
};

bridge::FlightMode parse_hand_over_mode(Section& s, const std::string& k, bridge::FlightMode m) {
  std::string t = bridge::to_string(m);
  s.text(k, t);
  if (t == "hold") return bridge::FlightMode::kHold;
  if (t == "land") return bridge::FlightMode::kLand;
  fail(s.key(k), t, "use hold or land");
}

void parse_link(Section s, offboard::OffboardParams& p) {
  std::string autopilot = bridge::to_string(p.autopilot);
  s.text("autopilot", autopilot);
  const auto a = bridge::parse_autopilot(autopilot);
  if (!a) fail(s.key("autopilot"), autopilot, "use px4 or ardupilot");
  p.autopilot = *a;
  for (const LinkNumber& n : kLinkNumbers) s.number(n.key, n.field(p));
  p.end_mode = parse_hand_over_mode(s, "end", p.end_mode);
  p.failsafe_mode = parse_hand_over_mode(s, "failsafe", p.failsafe_mode);
  s.boolean("hover_estimator", p.hover_estimator);
  Section t = s.sub("thrust");
  if (t.has("hover_throttle") && scalar_text(t.raw("hover_throttle")) != "auto") {
    t.number("hover_throttle", p.thrust.hover_throttle);
    p.hover_throttle_auto = false;
  }
  t.number("curve_factor", p.thrust.curve_factor);
  t.finish();
  s.finish();
  check(p.validate(), "link.");
}

// Sets root[a][b]...[z] = value, creating sections on the way.
void set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
              const YAML::Node& value, const std::string& full) {
  const std::string& k = parts[i];
  if (i + 1 == parts.size()) {
    node[k] = value;
    return;
  }
  if (!node[k] || node[k].IsNull()) node[k] = YAML::Node(YAML::NodeType::Map);
  YAML::Node child = node[k];
  if (!child.IsMap())
    throw ConfigError("--set " + full + ": '" + k + "' holds a value, not a section");
  set_path(child, parts, i + 1, value, full);
}

void apply_override(YAML::Node& root, const std::string& o) {
  const auto eq = o.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == o.size())
    throw ConfigError("--set '" + o + "' is not allowed: use section.key=value");
  const std::string path = o.substr(0, eq), value = o.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("--set '" + o + "': empty key in '" + path + "'");
    parts.push_back(part);
  }
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + path + " = '" + value + "' is not valid YAML: " + e.msg);
  }
  set_path(root, parts, 0, v, path);
}

}  // namespace

const HeadingProfile& TrajectoryConfig::heading() const {
  switch (type) {
    case Type::kCircle:
      return circle.heading;
    case Type::kHover:
      return hover.heading;
    case Type::kWaypoints:
      return waypoints.heading;
    case Type::kFigureEight:
      break;
  }
  return figure_eight.heading;
}

const char* to_string(ControllerType t) {
  switch (t) {
    case ControllerType::kFlatness:
      return "flatness";
    case ControllerType::kLqrNoFF:
      return "lqr_no_ff";
    case ControllerType::kPid:
      return "pid";
    case ControllerType::kPidFF:
      return "pid_ff";
    case ControllerType::kSe3:
      return "se3";
    case ControllerType::kSmallAngle:
      return "small_angle";
  }
  return "?";
}

const std::vector<ControllerType>& controller_types() {
  static const std::vector<ControllerType> all = {
      ControllerType::kFlatness, ControllerType::kLqrNoFF, ControllerType::kPid,
      ControllerType::kPidFF,    ControllerType::kSe3,     ControllerType::kSmallAngle};
  return all;
}

std::optional<ControllerType> parse_controller_type(const std::string& s) {
  for (auto t : controller_types())
    if (s == to_string(t)) return t;
  return std::nullopt;
}

void ControllerConfig::select(ControllerType t) {
  type = t;
  lqr.feed_forward = t != ControllerType::kLqrNoFF;
  lqr.inverse_map = t == ControllerType::kSmallAngle
                        ? ControllerParams::InverseMap::kSmallAngleZeroYaw
                        : ControllerParams::InverseMap::kExact;
  pid.feed_forward = t == ControllerType::kPidFF;
}

namespace {
YAML::Node load_root(const std::string& text, const std::string& source) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(source + ": " + std::to_string(text.size()) +
                      " bytes is not allowed: a configuration may have at most 1 MiB");
  YAML::Node root;
  try {
    root = text.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source + ": the top level must be a map of sections");
  return root;
}

Config parse_config_tree(YAML::Node root, const std::vector<std::string>& overrides,
                         const ConfigDefaults& defaults) {
  for (const auto& o : overrides) apply_override(root, o);

  Config c;
  Section top(root, "");
  std::string scenario = "paper";
  top.text("scenario", scenario);
  c.scenario = sim::scenario_preset(scenario);
  parse_vehicle(top.sub("vehicle"), c.vehicle);
  parse_trajectory(top.sub("trajectory"), c.trajectory, defaults);
  const bool latency_auto = parse_controller(top.sub("controller"), c.controller, c.vehicle);
  parse_environment(top.sub("environment"), c.scenario);
  // The latency the scenario declares is what the controller predicts over, unless told.
  if (latency_auto)
    c.controller.latency_compensation_s =
        c.scenario.motion_capture.enabled ? c.scenario.motion_capture.latency_s : 0.0;
  plan_trajectory(c);
  parse_simulation(top.sub("simulation"), c.simulation, c.trajectory);
  parse_link(top.sub("link"), c.link);
  Section ref = top.sub("reference");
  ref.number("rate_hz", c.reference.rate_hz);
  ref.number("duration_s", c.reference.duration_s);
  ref.finish();
  if (!(c.reference.rate_hz > 0.0 && c.reference.rate_hz <= 1e5))
    fail("reference.rate_hz", std::to_string(c.reference.rate_hz), "must be in (0, 1e5]");
  if (!(c.reference.duration_s >= 0.0 && c.reference.duration_s <= 1e5))
    fail("reference.duration_s", std::to_string(c.reference.duration_s),
         "must be in [0, 1e5] (0: one lap)");
  if (c.reference.rate_hz * c.reference.duration_s > kMaxReferenceRows)
    fail("reference.rate_hz", std::to_string(c.reference.rate_hz),
         "rate_hz * duration_s must be at most 1e7 rows (" +
             std::to_string(c.reference.duration_s) + " s)");
  top.finish();
  return c;
}

// The checks and the error channel shared by parse_config and ConfigTemplate, on the tree the
// overrides go onto.
Config parse_with_overrides(YAML::Node root, const std::vector<std::string>& overrides,
                            const ConfigDefaults& defaults, const std::string& source) {
  for (const auto& o : overrides)
    if (o.size() > kMaxConfigBytes)
      throw ConfigError("--set '" + echo(o) + "' is not allowed: at most 1 MiB");
  try {
    return parse_config_tree(std::move(root), overrides, defaults);
  } catch (const YAML::Exception& e) {
    // Anything yaml-cpp still objects to (a construct no rule above names) stays a config error.
    throw ConfigError(source + ": " + echo(e.what()));
  }
}

}  // namespace

Config parse_config(const std::string& text, const std::vector<std::string>& overrides,
                    const ConfigDefaults& defaults, const std::string& source) {
  return parse_with_overrides(load_root(text, source), overrides, defaults, source);
}

struct ConfigTemplate::Tree {
  YAML::Node root;
};

ConfigTemplate::ConfigTemplate(const std::string& text, const ConfigDefaults& defaults,
                               const std::string& source)
    : tree_(std::make_shared<const Tree>(Tree{load_root(text, source)})),
      defaults_(defaults),
      source_(source) {}

Config ConfigTemplate::parse(const std::vector<std::string>& overrides) const {
  return parse_with_overrides(YAML::Clone(tree_->root), overrides, defaults_, source_);
}

namespace {

// The file's text; at most one byte past the limit is read, so a huge file is refused without
// loading it.
std::string read_config_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("--config " + path + ": cannot read the file");
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigBytes)
    throw ConfigError("--config " + path +
                      ": the file is larger than the 1 MiB a configuration may have");
  return text;
}

// Later maps win key by key; anything else (a value, a list) replaces the earlier one whole.
void merge_into(YAML::Node dst, const YAML::Node& src, const std::string& source) {
  for (const auto& kv : src) {
    if (!kv.first.IsScalar()) throw ConfigError(source + ": every key must be a plain word");
    const std::string key = kv.first.Scalar();
    if (dst[key] && dst[key].IsMap() && kv.second.IsMap())
      merge_into(dst[key], kv.second, source);
    else
      dst[key] = YAML::Clone(kv.second);
  }
}

}  // namespace

Config load_config(const std::vector<std::string>& paths, const std::vector<std::string>& overrides,
                   const ConfigDefaults& defaults) {
  if (paths.empty()) return parse_config("", overrides, defaults, "config");
  if (paths.size() == 1)
    return parse_config(read_config_file(paths[0]), overrides, defaults, paths[0]);
  YAML::Node merged(YAML::NodeType::Map);
  std::string sources;
  for (const auto& path : paths) {
    const std::string text = read_config_file(path);
    YAML::Node node;
    try {
      node = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw ConfigError(path + ": not valid YAML: " + e.what());
    }
    if (node.IsNull()) continue;
    if (!node.IsMap()) throw ConfigError(path + ": the top level must be a map of sections");
    merge_into(merged, node, path);
    sources += (sources.empty() ? "" : " + ") + path;
  }
  YAML::Emitter e;
  e << merged;
  return parse_config(e.c_str(), overrides, defaults, sources);
}

std::unique_ptr<Trajectory> make_trajectory(const TrajectoryConfig& c) {
  switch (c.type) {
    case TrajectoryConfig::Type::kCircle:
      return std::make_unique<Circle>(c.circle);
    case TrajectoryConfig::Type::kHover:
      return std::make_unique<Hover>(c.hover);
    case TrajectoryConfig::Type::kWaypoints:
      return std::make_unique<MinSnapTrajectory>(c.waypoints);
    case TrajectoryConfig::Type::kFigureEight:
      break;
  }
  return std::make_unique<FigureEight>(c.figure_eight);
}

namespace {
std::unique_ptr<PositionController> make_bare_controller(const Config& c, const Trajectory& t,
                                                         TrackingLqrCache* lqr) {
  const VehicleParams believed = c.vehicle.controller_view(c.scenario.mismatch);
  switch (c.controller.type) {
    case ControllerType::kPid:
    case ControllerType::kPidFF:
      return std::make_unique<PidPositionController>(believed, c.controller.pid, t);
    case ControllerType::kSe3:
      return std::make_unique<Se3PositionController>(believed, c.controller.pid, t);
    case ControllerType::kFlatness:
    case ControllerType::kLqrNoFF:
    case ControllerType::kSmallAngle:
      break;
  }
  return std::make_unique<TrackingController>(believed, c.controller.lqr, t, lqr);
}
}  // namespace

std::unique_ptr<PositionController> make_controller(const Config& c, const Trajectory& t,
                                                    TrackingLqrCache* lqr) {
  auto bare = make_bare_controller(c, t, lqr);
  if (c.controller.latency_compensation_s == 0.0) return bare;
  return std::make_unique<LatencyCompensatedController>(
      std::move(bare), t, c.controller.latency_compensation_s, c.vehicle.body.gravity_mps2);
}

namespace {
// x rounded to 4 significant digits, up or down: a suggested time is never too short.
double round4(double x, bool up) {
  if (!(x > 0.0) || !std::isfinite(x)) return x;
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 3.0);
  return (up ? std::ceil(x / unit - 1e-9) : std::floor(x / unit + 1e-9)) * unit;
}
}  // namespace

std::string slower_trajectory(const TrajectoryConfig& c, double k) {
  std::ostringstream s;
  s.precision(4);
  switch (c.type) {
    case TrajectoryConfig::Type::kFigureEight:
      s << "trajectory.lap_s=" << round4(c.figure_eight.lap_s * k, true);
      break;
    case TrajectoryConfig::Type::kCircle:
      s << "trajectory.period_s=" << round4(c.circle.period_s * k, true);
      break;
    case TrajectoryConfig::Type::kWaypoints:
      if (!c.samples_file.empty()) return {};  // the file's times are the user's to change
      if (c.waypoints.segment_s.empty()) {
        s << "trajectory.speed_mps=" << round4(c.waypoints.speed_mps / k, false);
      } else {
        s << "trajectory.segment_s=[";
        for (std::size_t i = 0; i < c.waypoints.segment_s.size(); ++i)
          s << (i ? ", " : "") << round4(c.waypoints.segment_s[i] * k, true);
        s << "]";
      }
      break;
    case TrajectoryConfig::Type::kHover:
      return {};
  }
  return s.str();
}

StartedFlight start_flight(const Config& c, const std::function<void()>& poll,
                           FlightCaches* caches) {
  StartedFlight f;
  f.trajectory = make_trajectory(c.trajectory);
  f.controller = make_controller(c, *f.trajectory, caches ? &caches->lqr : nullptr);
  const sim::Simulator simulator(c.vehicle, c.scenario, c.simulation);
  try {
    f.session = std::make_unique<sim::FlightSession>(simulator, *f.trajectory, poll,
                                                     caches ? &caches->feasibility : nullptr);
  } catch (const InfeasibleTrajectoryError& e) {
    throw_with_fix(e, c.trajectory);
  }
  return f;
}

sim::FlightResult fly(const Config& c, const std::function<void()>& poll, bool keep_log) {
  StartedFlight f = start_flight(c, poll);
  f.session->set_logging(keep_log);
  return sim::fly_session(*f.session, *f.controller);
}

sim::FlightResult fly(const Config& c, const Trajectory& trajectory,
                      const std::function<void()>& poll) {
  const auto controller = make_controller(c, trajectory);
  return sim::Simulator(c.vehicle, c.scenario, c.simulation).run(*controller, trajectory, poll);
}

double default_duration_s(const Trajectory& trajectory) {
  const double period = trajectory.period_s();
  if (dynamic_cast<const MinSnapTrajectory*>(&trajectory)) return period + 5.0;
  return period > 0.0 ? 2.0 * period : 30.0;
}

void throw_with_fix(const InfeasibleTrajectoryError& e, const TrajectoryConfig& c) {
  const double k = e.time_scale();
  const std::string fix = std::isfinite(k) && k > 1.0 ? slower_trajectory(c, k) : "";
  if (fix.empty()) throw e;
  throw InfeasibleTrajectoryError(std::string(e.what()) + " (" + fix +
                                      ", or larger limits; simulation.force=true flies it anyway)",
                                  k);
}

namespace {
void emit_vec(YAML::Emitter& e, const char* k, const Vec3& v) {
  e << YAML::Key << k << YAML::Value << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z()
    << YAML::EndSeq;
}
template <class T>
void emit(YAML::Emitter& e, const char* k, const T& v) {
  e << YAML::Key << k << YAML::Value << v;
}
}  // namespace

std::string dump_config(const Config& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  emit(e, "scenario", c.scenario.name);
  e << YAML::Key << "vehicle" << YAML::Value << YAML::BeginMap;
  const auto& v = c.vehicle;
  const sim::VehicleDerived d = sim::derived_quantities(v);
  emit(e, "preset", v.preset);
  e << YAML::Comment(fmt::format(
      "derived: thrust-to-weight {:.3g}, hover rotor speed {:.4g} rad/s, hover throttle {:.3g} "
      "of max thrust ({:.3g} of max speed)",
      d.thrust_to_weight, d.hover_speed_radps, d.hover_thrust_fraction, d.hover_speed_fraction));
  emit(e, "mass_kg", v.body.mass_kg);
  emit(e, "gravity_mps2", v.body.gravity_mps2);
  emit(e, "Jx_kgm2", v.body.Jx_kgm2);
  emit(e, "Jy_kgm2", v.body.Jy_kgm2);
  emit(e, "Jz_kgm2", v.body.Jz_kgm2);
  emit(e, "Jxz_kgm2", v.body.Jxz_kgm2);
  e << YAML::Key << "rotors" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : v.airframe.rotors) {
    e << YAML::Flow << YAML::BeginMap;
    emit_vec(e, "position_b_m", r.position_b_m);
    emit(e, "spin", r.spin);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  emit(e, "kf_N_per_radps2", v.airframe.kf_N_per_radps2);
  emit(e, "km_Nm_per_radps2", v.airframe.km_Nm_per_radps2);
  emit(e, "motor_tau_s", v.airframe.motor_tau_s);
  emit(e, "min_speed_radps", v.airframe.min_speed_radps);
  emit(e, "max_speed_radps", v.airframe.max_speed_radps);
  emit(e, "mixer",
       v.airframe.mixer == sim::AirframeParams::MixerPriority::kAirmode ? "airmode"
                                                                        : "thrust_first");
  emit(e, "max_tilt_deg", v.max_tilt_rad / kDegToRad);
  emit(e, "max_yaw_rate_radps", v.max_yaw_rate_radps);
  emit(e, "max_body_rate_radps", v.max_body_rate_radps);
  e << YAML::Key << "attitude" << YAML::Value << YAML::BeginMap;
  emit(e, "type", sim::to_string(v.attitude.type));
  emit(e, "rate_hz", v.attitude.rate_hz);
  emit(e, "bandwidth_radps", v.attitude.bandwidth_radps);
  emit(e, "damping", v.attitude.damping);
  emit(e, "yaw_rate_bandwidth_radps", v.attitude.yaw_rate_bandwidth_radps);
  e << YAML::EndMap << YAML::EndMap;

  const auto& t = c.trajectory;
  e << YAML::Key << "trajectory" << YAML::Value << YAML::BeginMap;
  const char* type = t.type == TrajectoryConfig::Type::kCircle      ? "circle"
                     : t.type == TrajectoryConfig::Type::kHover     ? "hover"
                     : t.type == TrajectoryConfig::Type::kWaypoints ? "waypoints"
                                                                    : "figure_eight";
  const bool samples = !t.samples_file.empty();
  emit(e, "type", samples ? "samples" : type);
  if (samples) emit(e, "samples_file", t.samples_file);
  if (!samples) {
    emit(e, "heading", to_string(t.heading().mode));
    emit(e, "psi0_rad", t.heading().psi0_rad);
  }
  if (t.heading().mode == HeadingProfile::Mode::kRate)
    emit(e, "heading_rate_radps", t.heading().rate_radps);
  if (t.heading().mode == HeadingProfile::Mode::kAlongPath)
    emit(e, "heading_min_speed_mps", t.heading().min_speed_mps);
  const std::pair<const char*, double> limits[] = {
      {"max_speed_mps", t.limits.max_speed_mps},
      {"max_accel_mps2", t.limits.max_accel_mps2},
      {"max_body_rate_radps", t.limits.max_body_rate_radps}};
  for (const auto& [name, value] : limits)
    if (!std::isnan(value)) emit(e, name, value);
  if (t.type == TrajectoryConfig::Type::kFigureEight) {
    emit(e, "alpha_m", t.figure_eight.alpha_m);
    emit(e, "beta_m", t.figure_eight.beta_m);
    emit(e, "gamma_m", t.figure_eight.gamma_m);
    emit(e, "eta_m", t.figure_eight.eta_m);
    emit(e, "lap_s", t.figure_eight.lap_s);
  } else if (t.type == TrajectoryConfig::Type::kCircle) {
    emit_vec(e, "center_ned_m", t.circle.center_ned_m);
    emit(e, "radius_m", t.circle.radius_m);
    emit(e, "period_s", t.circle.period_s);
  } else if (samples) {
    // The path is the file's: nothing else to record.
  } else if (t.type == TrajectoryConfig::Type::kWaypoints) {
    e << YAML::Key << "waypoints_ned_m" << YAML::Value << YAML::BeginSeq;
    const auto& wp = t.waypoints;
    for (std::size_t i = 0; i < wp.waypoints_ned_m.size(); ++i) {
      const Vec3& p = wp.waypoints_ned_m[i];
      if (wp.constraints.empty()) {
        e << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << p.z() << YAML::EndSeq;
        continue;
      }
      const WaypointConstraint& wc = wp.constraints[i];
      e << YAML::Flow << YAML::BeginMap;
      emit_vec(e, "position_ned_m", p);
      emit(e, "stop", wc.stop);
      emit(e, "hold_s", wc.hold_s);
      if (wc.velocity_ned_mps) emit_vec(e, "velocity_ned_mps", *wc.velocity_ned_mps);
      if (wc.psi_rad) emit(e, "psi_rad", *wc.psi_rad);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
    if (!t.waypoints.segment_s.empty())
      e << YAML::Key << "segment_s" << YAML::Value << YAML::Flow << t.waypoints.segment_s;
    emit(e, "speed_mps", t.waypoints.speed_mps);
    if (!std::isnan(t.corridor_m)) emit(e, "corridor_m", t.corridor_m);
    if (!t.plan_note.empty()) emit(e, "planned", t.plan_note);
  } else {
    emit_vec(e, "position_ned_m", t.hover.p_ned_m);
  }
  e << YAML::EndMap;

  const auto& p = c.controller.lqr;
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  emit(e, "type", to_string(c.controller.type));
  emit(e, "output", to_string(p.output));
  emit(e, "rates_tilt_gain_per_s", p.rates_tilt_gain_per_s);
  emit(e, "rates_yaw_gain_per_s", p.rates_yaw_gain_per_s);
  emit_vec(e, "q_position", p.q_position);
  emit_vec(e, "q_velocity", p.q_velocity);
  emit(e, "q_heading", p.q_heading);
  emit_vec(e, "q_position_integral", p.q_position_integral);
  emit(e, "q_heading_integral", p.q_heading_integral);
  emit_vec(e, "r_acceleration", p.r_acceleration);
  emit(e, "r_yaw_rate", p.r_yaw_rate);
  emit_vec(e, "integrator_limit_position", p.integrator_limit_position);
  emit(e, "integrator_limit_heading", p.integrator_limit_heading);
  emit_vec(e, "drag_compensation_b_per_s", p.drag_compensation_b_per_s);
  emit(e, "drag_compensation_quadratic_per_m", p.drag_compensation_quadratic_per_m);
  emit(e, "thrust_adaptation_gain", p.thrust_adaptation_gain);
  emit(e, "latency_compensation_s", c.controller.latency_compensation_s);
  emit(e, "tilt_lead_s", p.tilt_lead_s);
  emit(e, "thrust_lead_s", p.thrust_lead_s);
  e << YAML::Key << "pid" << YAML::Value << YAML::BeginMap;
  emit_vec(e, "kp", c.controller.pid.kp);
  emit_vec(e, "ki", c.controller.pid.ki);
  emit_vec(e, "kd", c.controller.pid.kd);
  emit(e, "k_heading", c.controller.pid.k_heading);
  emit_vec(e, "integrator_limit", c.controller.pid.integrator_limit);
  e << YAML::EndMap << YAML::EndMap;

  const auto& sc = c.scenario;
  e << YAML::Key << "environment" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "drag" << YAML::Value << YAML::BeginMap;
  emit(e, "enabled", sc.drag.enabled);
  emit_vec(e, "rotor_drag_b_Nspm", sc.drag.rotor_drag_b_Nspm);
  emit(e, "body_cda_m2", sc.drag.body_cda_m2);
  emit(e, "air_density_kgpm3", sc.drag.air_density_kgpm3);
  e << YAML::EndMap;
  e << YAML::Key << "wind" << YAML::Value << YAML::BeginMap;
  emit(e, "enabled", sc.wind.enabled);
  emit_vec(e, "mean_ned_mps", sc.wind.mean_ned_mps);
  emit(e, "gust_sigma_mps", sc.wind.gust_sigma_mps);
  emit(e, "gust_tau_s", sc.wind.gust_tau_s);
  e << YAML::EndMap;
  e << YAML::Key << "motion_capture" << YAML::Value << YAML::BeginMap;
  emit(e, "enabled", sc.motion_capture.enabled);
  emit(e, "position_sigma_m", sc.motion_capture.position_sigma_m);
  emit(e, "velocity_sigma_mps", sc.motion_capture.velocity_sigma_mps);
  emit(e, "attitude_sigma_rad", sc.motion_capture.attitude_sigma_rad);
  emit(e, "latency_s", sc.motion_capture.latency_s);
  e << YAML::EndMap;
  e << YAML::Key << "mismatch" << YAML::Value << YAML::BeginMap;
  emit(e, "mass_fraction", sc.mismatch.mass_fraction);
  emit(e, "kf_fraction", sc.mismatch.kf_fraction);
  e << YAML::EndMap << YAML::EndMap;

  const auto& s = c.simulation;
  e << YAML::Key << "simulation" << YAML::Value << YAML::BeginMap;
  emit(e, "physics_rate_hz", s.physics_rate_hz);
  emit(e, "control_rate_hz", s.control_rate_hz);
  emit(e, "duration_s", s.duration_s);
  emit(e, "metrics_start_s", s.metrics_start_s);
  emit(e, "seed", s.seed);
  emit(e, "divergence_limit_m", s.divergence_limit_m);
  emit(e, "force", s.force);
  e << YAML::EndMap;
  offboard::OffboardParams link = c.link;
  e << YAML::Key << "link" << YAML::Value << YAML::BeginMap;
  emit(e, "autopilot", std::string(bridge::to_string(link.autopilot)));
  for (const LinkNumber& n : kLinkNumbers) emit(e, n.key, n.field(link));
  emit(e, "end", std::string(bridge::to_string(link.end_mode)));
  emit(e, "failsafe", std::string(bridge::to_string(link.failsafe_mode)));
  emit(e, "hover_estimator", link.hover_estimator);
  e << YAML::Key << "thrust" << YAML::Value << YAML::BeginMap;
  if (link.hover_throttle_auto)
    emit(e, "hover_throttle", std::string("auto"));
  else
    emit(e, "hover_throttle", link.thrust.hover_throttle);
  emit(e, "curve_factor", link.thrust.curve_factor);
  e << YAML::EndMap << YAML::EndMap;
  e << YAML::Key << "reference" << YAML::Value << YAML::BeginMap;
  emit(e, "rate_hz", c.reference.rate_hz);
  emit(e, "duration_s", c.reference.duration_s);
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace flatflight::io
