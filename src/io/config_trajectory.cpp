// The trajectory section: its type decides which keys apply; the figure eight's, the circle's
// and the planner limits' keys come from their field lists (config_fields.h).

#include <cmath>
#include <filesystem>
#include <sstream>

#include "config_sections.h"
#include "config_visitors.h"
#include "flatflight/io/input_file.h"
#include "flatflight/io/path_file.h"

namespace flatflight::io {
namespace {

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
          p(static_cast<int>(k)) = parse_number(list[i][k], key + "[" + std::to_string(k) + "]");
      }
      w.waypoints_ned_m.push_back(p);
      constraints.push_back(wc);
    }
    if (any) w.constraints = constraints;
  }
}

}  // namespace

void parse_waypoints_yaml(const std::string& text, const std::string& path, WaypointParams& w) {
  if (text.size() > kMaxWaypointYamlBytes)
    throw ConfigError(path + ": " + std::to_string(text.size()) +
                      " bytes is not allowed: at most " + std::to_string(kMaxWaypointYamlBytes));
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  if (doc.IsMap() && doc["waypoints_ned_m"]) doc = doc["waypoints_ned_m"];
  parse_waypoint_list(doc, path, w);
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
    if (!parsed) fail(s.key("heading"), mode, "use one of " + enum_choices<HeadingProfile::Mode>());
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

  FieldReader fields(s);
  auto& f = t.figure_eight;
  visit_fields(fields, f);
  f.heading = h;
  auto& c = t.circle;
  visit_fields(fields, c);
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
      // Bounded before parsing: 4 MiB holds 100,001 waypoints as [n, e, d] rows.
      parse_waypoints_yaml(read_input_file(file, s.key("waypoints_file"), kMaxWaypointYamlBytes),
                           file, w);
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
    // Kept absolute, so that the run's config.yaml replays from any folder (the messages above
    // named the path as given).
    t.samples_file = std::filesystem::absolute(t.samples_file).lexically_normal().string();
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
          parse_number(list[i], s.key("segment_s") + "[" + std::to_string(i) + "]"));
  }
  s.number("speed_mps", w.speed_mps);
  w.heading = h;
  visit_fields(fields, t.limits);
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
      check(w.validate(t.allocation.has_value()), "trajectory.");
      break;
  }
}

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
      if (c.waypoints.segment_s.empty() || c.times_from_speed) {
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

void write_trajectory(YAML::Emitter& e, const TrajectoryConfig& config) {
  TrajectoryConfig t = config;  // the field lists take the values they read or print by reference
  FieldWriter w(e);
  const bool samples = !t.samples_file.empty();
  const char* type = t.type == TrajectoryConfig::Type::kCircle      ? "circle"
                     : t.type == TrajectoryConfig::Type::kHover     ? "hover"
                     : t.type == TrajectoryConfig::Type::kWaypoints ? "waypoints"
                                                                    : "figure_eight";
  w.field("type", std::string(samples ? "samples" : type), "");
  if (samples) w.field("samples_file", t.samples_file, "");
  HeadingProfile heading = t.heading();
  if (!samples) {
    w.field("heading", heading.mode, "");
    w.field("psi0_rad", heading.psi0_rad, "");
  }
  if (heading.mode == HeadingProfile::Mode::kRate)
    w.field("heading_rate_radps", heading.rate_radps, "");
  if (heading.mode == HeadingProfile::Mode::kAlongPath)
    w.field("heading_min_speed_mps", heading.min_speed_mps, "");
  visit_fields(w, t.limits);
  if (t.type == TrajectoryConfig::Type::kFigureEight) {
    visit_fields(w, t.figure_eight);
  } else if (t.type == TrajectoryConfig::Type::kCircle) {
    visit_fields(w, t.circle);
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
      w.field("position_ned_m", p, "");
      w.field("stop", wc.stop, "");
      w.field("hold_s", wc.hold_s, "");
      if (wc.velocity_ned_mps) w.field("velocity_ned_mps", *wc.velocity_ned_mps, "");
      if (wc.psi_rad) w.field("psi_rad", *wc.psi_rad, "");
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
    if (!t.waypoints.segment_s.empty())
      e << YAML::Key << "segment_s" << YAML::Value << YAML::Flow << t.waypoints.segment_s;
    w.field("speed_mps", t.waypoints.speed_mps, "");
    w.field("corridor_m", OptionalNumber{t.corridor_m}, "");
    if (!t.plan_note.empty()) w.field("planned", t.plan_note, "");
  } else {
    w.field("position_ned_m", t.hover.p_ned_m, "");
  }
}

void list_trajectory_keys(std::vector<ConfigKey>& out) {
  TrajectoryConfig t;
  FieldLister l(out, "trajectory.");
  l.input("type", "figure_eight / circle / hover / waypoints / samples",
          "the path: the paper's figure eight (eq. 29), a circle, a hover, a minimum-snap path "
          "through waypoints, or samples from a file");
  l.field("heading", HeadingProfile::Mode::kRotating,
          "constant, rotating (the paper's omega/2; the default of a periodic path), rate, "
          "waypoints (each waypoint's psi_rad), along_path (faces the horizontal velocity)");
  l.field("psi0_rad", t.figure_eight.heading.psi0_rad, "heading at t = 0 [rad]");
  l.input("heading_rate_radps", "number", "heading=rate: the heading rate [rad/s]");
  l.field("heading_min_speed_mps", t.waypoints.heading.min_speed_mps,
          "heading=along_path: below this speed the heading turns on a quintic [m/s]");
  visit_fields(l, t.limits);
  visit_fields(l, t.figure_eight);
  visit_fields(l, t.circle);
  l.field("position_ned_m", t.hover.p_ned_m, "hover: the point, NED [m]");
  l.input("waypoints_ned_m", "list",
          "waypoints: list of [n, e, d] or {position_ned_m, stop, hold_s, velocity_ned_mps, "
          "psi_rad} (default a 1 m box)");
  l.input("waypoints_file", "file",
          "waypoints: a CSV of pn_m, pe_m, pd_m[, psi_rad] or a YAML list in the form of "
          "waypoints_ned_m");
  l.input("samples_file", "file", "samples: a CSV of t_s, pn_m, pe_m, pd_m, psi_rad");
  l.input("segment_s", "list", "waypoints: each segment's time [s]");
  l.field("speed_mps", t.waypoints.speed_mps,
          "waypoints: segment times from this speed when segment_s is not given [m/s]");
  l.input("time_allocation", "none / fastest / weighted",
          "waypoints: segment times chosen by the planner (fastest: the first limit reached; "
          "weighted: snap + time_weight x duration)");
  l.input("time_weight", "number", "time_allocation=weighted: weight of the duration [m^2/s^8]");
  l.field("corridor_m", OptionalNumber{t.corridor_m},
          "waypoints: largest distance from the straight polygon; points are inserted to meet "
          "it [m] (none)");
  l.input("planned", "text", "written by the planner: what it did (replanning replaces it)");
}

}  // namespace flatflight::io
