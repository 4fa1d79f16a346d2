// The trajectory section: its type decides which keys apply; the figure eight's, the circle's
// and the planner limits' keys come from their field lists (config_fields.h).

#include <cmath>
#include <filesystem>
#include <sstream>

#include "config_sections.h"
#include "config_visitors.h"
#include "flatflight/core/assert.h"
#include "flatflight/io/input_file.h"
#include "flatflight/io/path_file.h"

namespace flatflight::io {
namespace {

// The trajectory keys read and written by hand, for whether each applies depends on the type
// and on the others: each spelled once, here, with its line of the reference; the reader, the
// writer and the lister below name them through these rows.
struct HandKey {
  const char* name;
  const char* kind;  // the reference's kind where the lister prints no default value
  const char* doc;
};
constexpr HandKey kType{"type", "",
                        "the path: the paper's figure eight (eq. 29), a circle, a hover, a "
                        "minimum-snap path through waypoints, or samples from a file"};
constexpr HandKey kHeading{"heading", "",
                           "constant, rotating (the paper's omega/2; the default of a periodic "
                           "path), rate, waypoints (each waypoint's psi_rad), along_path (faces "
                           "the horizontal velocity)"};
constexpr HandKey kPsi0{"psi0_rad", "", "heading at t = 0 [rad]"};
constexpr HandKey kHeadingRate{"heading_rate_radps", "number",
                               "heading=rate: the heading rate [rad/s]"};
constexpr HandKey kHeadingMinSpeed{
    "heading_min_speed_mps", "",
    "heading=along_path: below this speed the heading turns on a quintic [m/s]"};
constexpr HandKey kHoverPosition{"position_ned_m", "", "hover: the point, NED [m]"};
constexpr HandKey kWaypoints{"waypoints_ned_m", "list",
                             "waypoints: list of [n, e, d] or {position_ned_m, stop, hold_s, "
                             "velocity_ned_mps, psi_rad} (default a 1 m box)"};
constexpr HandKey kWaypointsFile{"waypoints_file", "file",
                                 "waypoints: a CSV of pn_m, pe_m, pd_m[, psi_rad] or a YAML list "
                                 "in the form of waypoints_ned_m"};
constexpr HandKey kSamplesFile{"samples_file", "file",
                               "samples: a CSV of t_s, pn_m, pe_m, pd_m, psi_rad"};
constexpr HandKey kSegments{"segment_s", "list", "waypoints: each segment's time [s]"};
constexpr HandKey kSpeed{
    "speed_mps", "", "waypoints: segment times from this speed when segment_s is not given [m/s]"};
constexpr HandKey kAllocation{"time_allocation", "",
                              "waypoints: segment times chosen by the planner (fastest: the first "
                              "limit reached; weighted: snap + time_weight x duration)"};
constexpr HandKey kTimeWeight{"time_weight", "number",
                              "time_allocation=weighted: weight of the duration [m^2/s^8]"};
constexpr HandKey kCorridor{"corridor_m", "",
                            "waypoints: largest distance from the straight polygon; points are "
                            "inserted to meet it [m] (none)"};
constexpr HandKey kPlanned{"planned", "text",
                           "written by the planner: what it did (replanning replaces it)"};

// trajectory.type's names: samples is a waypoint path whose points come from a file.
struct TypeName {
  TrajectoryConfig::Type type;
  bool samples;
  const char* name;
};
constexpr TypeName kTypes[] = {{TrajectoryConfig::Type::kFigureEight, false, "figure_eight"},
                               {TrajectoryConfig::Type::kCircle, false, "circle"},
                               {TrajectoryConfig::Type::kHover, false, "hover"},
                               {TrajectoryConfig::Type::kWaypoints, false, "waypoints"},
                               {TrajectoryConfig::Type::kWaypoints, true, "samples"}};
constexpr const char* kNoAllocation = "none";  // time_allocation's word for given times

const char* type_name(TrajectoryConfig::Type type, bool samples) {
  for (const TypeName& t : kTypes)
    if (t.type == type && t.samples == samples) return t.name;
  FF_DEMAND(false);  // every type has a row
  return "?";
}
// The names joined by sep: "figure_eight, circle, ..." for messages, " / " for the reference.
std::string type_names(const char* sep) {
  std::string out;
  for (const TypeName& t : kTypes) out += (out.empty() ? "" : sep) + std::string(t.name);
  return out;
}
std::string allocation_names(const char* sep) {
  return kNoAllocation + std::string(sep) + enum_choices<TimeAllocationParams::Objective>(sep);
}
// "only used with trajectory.<key>=<value>".
std::string only_with(const HandKey& key, const std::string& value) {
  return std::string("only used with trajectory.") + key.name + "=" + value;
}
std::string only_with_waypoints() {
  return only_with(kType, type_name(TrajectoryConfig::Type::kWaypoints, false));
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
  if (doc.IsMap() && doc[kWaypoints.name]) doc = doc[kWaypoints.name];
  parse_waypoint_list(doc, path, w);
}

void parse_trajectory(Section s, TrajectoryConfig& t, const ConfigDefaults& d) {
  std::string type = type_name(TrajectoryConfig::Type::kFigureEight, false);
  s.text(kType.name, type);
  const TypeName* named = nullptr;
  for (const TypeName& row : kTypes)
    if (type == row.name) named = &row;
  if (!named) fail(s.key(kType.name), type, "use one of " + type_names(", "));
  t.type = named->type;
  const bool samples = named->samples;
  const bool waypoints = t.type == TrajectoryConfig::Type::kWaypoints && !samples;

  HeadingProfile h;
  const bool periodic =
      t.type == TrajectoryConfig::Type::kFigureEight || t.type == TrajectoryConfig::Type::kCircle;
  h.mode = periodic ? d.heading : HeadingProfile::Mode::kConstant;
  std::string mode;
  s.text(kHeading.name, mode);
  if (!mode.empty()) {
    const auto parsed = parse_heading_mode(mode);
    if (!parsed)
      fail(s.key(kHeading.name), mode, "use one of " + enum_choices<HeadingProfile::Mode>());
    h.mode = *parsed;
  }
  s.number(kPsi0.name, h.psi0_rad);
  s.number(kHeadingRate.name, h.rate_radps);
  s.number(kHeadingMinSpeed.name, h.min_speed_mps);
  if (s.has(kHeadingMinSpeed.name) && h.mode != HeadingProfile::Mode::kAlongPath)
    fail(s.key(kHeadingMinSpeed.name), std::to_string(h.min_speed_mps),
         only_with(kHeading, enum_name(HeadingProfile::Mode::kAlongPath)));
  if (s.has(kHeadingRate.name) && h.mode != HeadingProfile::Mode::kRate)
    fail(s.key(kHeadingRate.name), std::to_string(h.rate_radps),
         only_with(kHeading, enum_name(HeadingProfile::Mode::kRate)));

  FieldReader fields(s);
  auto& f = t.figure_eight;
  visit_fields(fields, f);
  f.heading = h;
  auto& c = t.circle;
  visit_fields(fields, c);
  c.heading = h;
  s.vec3(kHoverPosition.name, t.hover.p_ned_m);
  t.hover.heading = h;
  auto& w = t.waypoints;
  if (s.has(kWaypointsFile.name) && s.has(kWaypoints.name))
    fail(s.key(kWaypointsFile.name), scalar_text(s.raw(kWaypointsFile.name)),
         std::string("give ") + kWaypointsFile.name + " or " + kWaypoints.name + ", not both");
  if (s.has(kWaypoints.name))
    parse_waypoint_list(s.raw(kWaypoints.name), s.key(kWaypoints.name), w);
  if (s.has(kWaypointsFile.name)) {
    std::string file;
    s.text(kWaypointsFile.name, file);
    if (!waypoints) fail(s.key(kWaypointsFile.name), file, only_with_waypoints());
    const bool yaml = file.size() > 5 && (file.ends_with(".yaml") || file.ends_with(".yml"));
    if (yaml) {
      // Bounded before parsing: 4 MiB holds 100,001 waypoints as [n, e, d] rows.
      parse_waypoints_yaml(read_input_file(file, s.key(kWaypointsFile.name), kMaxWaypointYamlBytes),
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
    if (!s.has(kSamplesFile.name))
      fail(s.key(kType.name), type,
           std::string("needs trajectory.") + kSamplesFile.name +
               " (a CSV of t_s, pn_m, pe_m, pd_m, psi_rad)");
    if (!mode.empty())
      fail(s.key(kHeading.name), mode,
           "is not used with " + std::string(kType.name) + "=" + type +
               ": the heading is the samples' psi_rad");
    s.text(kSamplesFile.name, t.samples_file);
    w = samples_path(read_samples_csv(t.samples_file), t.samples_file);
    h = w.heading;
    // Kept absolute, so that the run's config.yaml replays from any folder (the messages above
    // named the path as given).
    t.samples_file = std::filesystem::absolute(t.samples_file).lexically_normal().string();
  } else if (s.has(kSamplesFile.name)) {
    fail(s.key(kSamplesFile.name), scalar_text(s.raw(kSamplesFile.name)),
         only_with(kType, type_name(TrajectoryConfig::Type::kWaypoints, true)));
  }
  if (s.has(kSegments.name)) {
    const YAML::Node list = s.raw(kSegments.name);
    if (!list.IsSequence())
      fail(s.key(kSegments.name), scalar_text(list), "must be a list of numbers");
    w.segment_s.clear();
    for (std::size_t i = 0; i < list.size(); ++i)
      w.segment_s.push_back(
          parse_number(list[i], s.key(kSegments.name) + "[" + std::to_string(i) + "]"));
  }
  s.number(kSpeed.name, w.speed_mps);
  w.heading = h;
  visit_fields(fields, t.limits);
  check(t.limits.validate(""), "trajectory.");
  std::string allocation = kNoAllocation;
  s.text(kAllocation.name, allocation);
  if (allocation != kNoAllocation) {
    TimeAllocationParams a;
    const auto objective = parse_enum<TimeAllocationParams::Objective>(allocation);
    if (!objective)
      fail(s.key(kAllocation.name), allocation, "use one of " + allocation_names(", "));
    a.objective = *objective;
    if (!waypoints) fail(s.key(kAllocation.name), allocation, only_with_waypoints());
    if (s.has(kSegments.name))
      fail(s.key(kSegments.name), scalar_text(s.raw(kSegments.name)),
           std::string("is chosen by trajectory.") + kAllocation.name + "; give one or the other");
    a.limits = t.limits;
    t.allocation = a;
  }
  if (s.has(kTimeWeight.name)) {
    if (!t.allocation || t.allocation->objective != TimeAllocationParams::Objective::kWeighted)
      fail(s.key(kTimeWeight.name), scalar_text(s.raw(kTimeWeight.name)),
           only_with(kAllocation, enum_name(TimeAllocationParams::Objective::kWeighted)));
    s.number(kTimeWeight.name, t.allocation->time_weight);
  }
  if (t.allocation) check(t.allocation->validate(), "");
  s.number(kCorridor.name, t.corridor_m);
  s.text(kPlanned.name, t.plan_note);  // a record of what the planner did; replanning replaces it
  if (s.has(kCorridor.name) && t.type != TrajectoryConfig::Type::kWaypoints)
    fail(s.key(kCorridor.name), scalar_text(s.raw(kCorridor.name)), only_with_waypoints());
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
  w.field(kType.name, std::string(type_name(t.type, samples)), "");
  if (samples) w.field(kSamplesFile.name, t.samples_file, "");
  HeadingProfile heading = t.heading();
  if (!samples) {
    w.field(kHeading.name, heading.mode, "");
    w.field(kPsi0.name, heading.psi0_rad, "");
  }
  if (heading.mode == HeadingProfile::Mode::kRate)
    w.field(kHeadingRate.name, heading.rate_radps, "");
  if (heading.mode == HeadingProfile::Mode::kAlongPath)
    w.field(kHeadingMinSpeed.name, heading.min_speed_mps, "");
  visit_fields(w, t.limits);
  if (t.type == TrajectoryConfig::Type::kFigureEight) {
    visit_fields(w, t.figure_eight);
  } else if (t.type == TrajectoryConfig::Type::kCircle) {
    visit_fields(w, t.circle);
  } else if (samples) {
    // The path is the file's: nothing else to record.
  } else if (t.type == TrajectoryConfig::Type::kWaypoints) {
    e << YAML::Key << kWaypoints.name << YAML::Value << YAML::BeginSeq;
    const auto& wp = t.waypoints;
    for (std::size_t i = 0; i < wp.waypoints_ned_m.size(); ++i) {
      const Vec3& p = wp.waypoints_ned_m[i];
      if (wp.constraints.empty()) {
        e << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << p.z() << YAML::EndSeq;
        continue;
      }
      const WaypointConstraint& wc = wp.constraints[i];
      e << YAML::Flow << YAML::BeginMap;
      w.field(kEntryPosition, p, "");
      w.field(kEntryStop, wc.stop, "");
      w.field(kEntryHold, wc.hold_s, "");
      if (wc.velocity_ned_mps) w.field(kEntryVelocity, *wc.velocity_ned_mps, "");
      if (wc.psi_rad) w.field(kEntryPsi, *wc.psi_rad, "");
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
    if (!t.waypoints.segment_s.empty())
      e << YAML::Key << kSegments.name << YAML::Value << YAML::Flow << t.waypoints.segment_s;
    w.field(kSpeed.name, t.waypoints.speed_mps, "");
    w.field(kCorridor.name, OptionalNumber{t.corridor_m}, "");
    if (!t.plan_note.empty()) w.field(kPlanned.name, t.plan_note, "");
  } else {
    w.field(kHoverPosition.name, t.hover.p_ned_m, "");
  }
}

void list_trajectory_keys(std::vector<ConfigKey>& out) {
  TrajectoryConfig t;
  FieldLister l(out, "trajectory.");
  const auto input = [&](const HandKey& k) { l.input(k.name, k.kind, k.doc); };
  l.input(kType.name, type_names(" / ").c_str(), kType.doc);
  l.field(kHeading.name, HeadingProfile::Mode::kRotating, kHeading.doc);
  l.field(kPsi0.name, t.figure_eight.heading.psi0_rad, kPsi0.doc);
  input(kHeadingRate);
  l.field(kHeadingMinSpeed.name, t.waypoints.heading.min_speed_mps, kHeadingMinSpeed.doc);
  visit_fields(l, t.limits);
  visit_fields(l, t.figure_eight);
  visit_fields(l, t.circle);
  l.field(kHoverPosition.name, t.hover.p_ned_m, kHoverPosition.doc);
  input(kWaypoints);
  input(kWaypointsFile);
  input(kSamplesFile);
  input(kSegments);
  l.field(kSpeed.name, t.waypoints.speed_mps, kSpeed.doc);
  l.input(kAllocation.name, allocation_names(" / ").c_str(), kAllocation.doc);
  input(kTimeWeight);
  l.field(kCorridor.name, OptionalNumber{t.corridor_m}, kCorridor.doc);
  input(kPlanned);
}

}  // namespace flatflight::io
