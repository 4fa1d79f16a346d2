// The configuration's top level: the sections in order, the overrides, merging files, and the
// writer and reference of every key. The sections with rules between their keys have files of
// their own (config_vehicle.cpp, config_trajectory.cpp, config_controller.cpp); the rest are
// their field lists (config_fields.h) and a validation.

#include "flatflight/io/config.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "config_sections.h"
#include "config_visitors.h"
#include "flatflight/io/input_file.h"

namespace flatflight::io {
namespace {

void parse_environment(Section s, sim::ScenarioParams& sc) {
  FieldReader r(s);
  visit_fields(r, sc);
  s.finish();
  check(sc.validate(), "environment.");
}

// What was given is kept (length_given) so that planning can resolve the defaults again.
void parse_simulation(Section s, Config& c) {
  FlightLengthGiven& g = c.length_given;
  g = {};
  const auto given = [&](const char* k, std::optional<double>& out) {
    if (!s.has(k)) return;
    double v = 0.0;
    s.number(k, v);
    out = v;
  };
  given("laps", g.laps);
  if (g.laps) g.laps_text = scalar_text(s.raw("laps"));
  given("duration_s", g.duration_s);
  given("metrics_start_s", g.metrics_start_s);
  given("metrics_end_s", g.metrics_end_s);
  if (g.laps && g.duration_s)
    fail(s.key("duration_s"), std::to_string(*g.duration_s), "give laps or duration_s, not both");
  FieldReader r(s);
  visit_fields(r, c.simulation);
  s.finish();
  resolve_flight_length(c);
  if (c.controller.thrust_lead_auto)
    c.controller.lqr.thrust_lead_s =
        c.vehicle.airframe.motor_tau_s + 0.5 / c.simulation.control_rate_hz;
  DisturbanceParams& d = c.controller.lqr.disturbance;
  if (c.controller.disturbance_bandwidth_auto) {
    const double delay_s = c.controller.latency_compensation_s + d.thrust_lag_s;
    if (delay_s > 0.0)
      d.bandwidth_radps = std::min(d.bandwidth_radps, kDisturbanceDelayPhase_rad / delay_s);
    d.bandwidth_radps = std::min(d.bandwidth_radps, 0.5 * c.simulation.control_rate_hz);
  }
  if (d.enabled && d.bandwidth_radps > 0.5 * c.simulation.control_rate_hz)
    fail("controller.disturbance.bandwidth_radps", std::to_string(d.bandwidth_radps),
         "must be at most half of simulation.control_rate_hz (" +
             std::to_string(c.simulation.control_rate_hz) +
             " Hz) in rad/s: the observer steps "
             "once per control period");
}

void parse_link(Section s, offboard::OffboardParams& p) {
  FieldReader r(s);
  visit_fields(r, p);
  s.finish();
  check(p.validate(), "link.");
}

void parse_reference(Section s, ReferenceConfig& ref) {
  FieldReader r(s);
  visit_fields(r, ref);
  s.finish();
  if (!(ref.rate_hz > 0.0 && ref.rate_hz <= 1e5))
    fail("reference.rate_hz", std::to_string(ref.rate_hz), "must be in (0, 1e5]");
  if (!(ref.duration_s >= 0.0 && ref.duration_s <= 1e5))
    fail("reference.duration_s", std::to_string(ref.duration_s),
         "must be in [0, 1e5] (0: one lap)");
  if (ref.rate_hz * ref.duration_s > kMaxReferenceRows)
    fail(
        "reference.rate_hz", std::to_string(ref.rate_hz),
        "rate_hz * duration_s must be at most 1e7 rows (" + std::to_string(ref.duration_s) + " s)");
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
  parse_simulation(top.sub("simulation"), c);
  parse_link(top.sub("link"), c.link);
  if (c.link.thrust_lag_auto) c.link.thrust_lag_s = c.vehicle.airframe.motor_tau_s;
  if (c.link.state_delay_auto) c.link.state_delay_s = c.controller.latency_compensation_s;
  parse_reference(top.sub("reference"), c.reference);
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
      source_(source),
      explicit_(every_rule_input_given(tree_->root)) {}

Config ConfigTemplate::parse(const std::vector<std::string>& overrides) const {
  return parse_with_overrides(YAML::Clone(tree_->root), overrides, defaults_, source_);
}

namespace {

// The file's text, refused by type or size before it is loaded (io/input_file.h).
std::string read_config_file(const std::string& path) {
  return read_input_file(path, "--config", kMaxConfigBytes);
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

std::string merged_config_text(const std::vector<std::string>& paths) {
  if (paths.size() == 1) return read_config_file(paths[0]);
  YAML::Node merged(YAML::NodeType::Map);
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
  }
  if (merged.size() == 0) return "";
  YAML::Emitter e;
  e << merged;
  return e.c_str();
}

Config load_config(const std::vector<std::string>& paths, const std::vector<std::string>& overrides,
                   const ConfigDefaults& defaults) {
  if (paths.empty()) return parse_config("", overrides, defaults, "config");
  std::string sources;
  for (const auto& path : paths) sources += (sources.empty() ? "" : " + ") + path;
  return parse_config(merged_config_text(paths), overrides, defaults, sources);
}

Vec3 parse_vec3_value(const std::string& text, const std::string& what) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception&) {
    fail(what, text, "must be a list of 3 numbers");
  }
  YAML::Node wrapper(YAML::NodeType::Map);
  wrapper[what] = n;
  Section s(wrapper, "");
  Vec3 v = Vec3::Zero();
  if (!s.has(what)) fail(what, text, "must be a list of 3 numbers");
  s.vec3(what, v);
  return v;
}

std::string dump_config(const Config& config) {
  Config c = config;  // the field lists take the values they read or print by reference
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  FieldWriter w(e);
  bool latency_auto = false;
  e << YAML::BeginMap;
  w.field("scenario", c.scenario.name, "");
  w.section("vehicle", "", [&](auto& s) { visit_fields(s, c.vehicle); });
  e << YAML::Key << "trajectory" << YAML::Value << YAML::BeginMap;
  write_trajectory(e, c.trajectory);
  e << YAML::EndMap;
  w.section("controller", "", [&](auto& s) { visit_fields(s, c.controller, latency_auto); });
  w.section("environment", "", [&](auto& s) { visit_fields(s, c.scenario); });
  w.section("simulation", "", [&](auto& s) { visit_fields(s, c.simulation); });
  w.section("link", "", [&](auto& s) { visit_fields(s, c.link); });
  w.section("reference", "", [&](auto& s) { visit_fields(s, c.reference); });
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::vector<ConfigKey> config_keys() {
  Config c = parse_config("", {});
  bool latency_auto = true;
  std::vector<ConfigKey> keys;
  FieldLister top(keys, "");
  top.field("scenario", c.scenario.name,
            "the world flown in, setting environment: paper (the indoor lab), fast (the racer "
            "outdoors), unknown (fast's air on a vehicle the controller does not know: rotor "
            "aerodynamics, 10% heavier) or ideal");
  top.section("vehicle", "", [&](auto& s) { visit_fields(s, c.vehicle); });
  list_trajectory_keys(keys);
  top.section("controller", "", [&](auto& s) { visit_fields(s, c.controller, latency_auto); });
  top.section("environment", "", [&](auto& s) { visit_fields(s, c.scenario); });
  top.section("simulation", "", [&](auto& s) { visit_fields(s, c.simulation); });
  top.section("link", "", [&](auto& s) { visit_fields(s, c.link); });
  top.section("reference", "", [&](auto& s) { visit_fields(s, c.reference); });
  return keys;
}

std::string config_reference_markdown() {
  std::string s =
      "| key | kind | default | what it is |\n"
      "| --- | --- | --- | --- |\n";
  for (const ConfigKey& k : config_keys())
    s += fmt::format("| `{}` | {} | {} | {} |\n", k.path, k.kind,
                     k.default_value.empty() ? "" : "`" + k.default_value + "`", k.doc);
  return s;
}

}  // namespace flatflight::io
