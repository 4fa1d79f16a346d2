// A campaign's drawn values applied to the resolved configuration instead of to its YAML text
// (ConfigTemplate::parse_drawn, config.h): the field lists name the member each key sets
// (FieldSetter, config_visitors.h); what the text would resolve differently is sent back to the
// text.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "config_fields.h"
#include "config_sections.h"
#include "config_visitors.h"
#include "flatflight/io/config.h"

namespace flatflight::io {

namespace {

constexpr std::size_t kResolvedKept = 16;  // a campaign's controllers, with room

// A finite number, read as the configuration's reader reads one (yaml_reader.cpp's
// parse_number on the scalar's text); false for anything it would read otherwise or refuse.
bool plain_number(std::string_view t, double& out) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(out);
}

// The values of "a", or of "[a, b, c]" (a flow list of three, as a campaign writes one).
bool plain_values(std::string_view t, std::vector<double>& out) {
  out.clear();
  double x = 0.0;
  if (t.size() < 2 || t.front() != '[' || t.back() != ']') {
    if (!plain_number(t, x)) return false;
    out.push_back(x);
    return true;
  }
  t = t.substr(1, t.size() - 2);
  for (;;) {
    const std::size_t comma = t.find(',');
    std::string_view item = t.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (out.size() == 3 || !plain_number(item, x)) return false;
    out.push_back(x);
    if (comma == std::string_view::npos) break;
    t.remove_prefix(comma + 1);
  }
  return out.size() == 3;
}

// The controller's rules that read the vehicle (config_controller.cpp, parse_simulation) left
// to derive: then a drawn vehicle value would change the controller too.
bool controller_reads_vehicle(const ControllerConfig& c) {
  return c.thrust_lead_auto || c.disturbance_bandwidth_auto || c.disturbance_lag_auto ||
         c.rates_lead_auto || c.weights_bandwidth_auto;
}

}  // namespace

// Every key a rule of the configuration resolves from vehicle or environment keys is given in
// the text (a dump_config's, as a campaign's resolved base is): the inertia (else a drawn mass
// takes the point-mass model's), kf (not max_thrust_N: that follows max_speed_radps) and the
// controller's latency (else the motion capture's).
bool every_rule_input_given(const YAML::Node& root) {
  const YAML::Node v = root["vehicle"], c = root["controller"];
  if (!v || !c || !v.IsMap() || !c.IsMap() || v["max_thrust_N"]) return false;
  for (const char* k : {"Jx_kgm2", "Jy_kgm2", "Jz_kgm2", "Jxz_kgm2"})
    if (!v[k]) return false;
  const YAML::Node latency = c["latency_compensation_s"];
  return latency && latency.IsScalar() && latency.Scalar() != "auto";
}

Config ConfigTemplate::parse_drawn(const std::vector<std::string>& draws,
                                   const std::vector<std::string>& overrides,
                                   Refusal refusal) const {
  const auto from_text = [&] {
    std::vector<std::string> all = draws;
    all.insert(all.end(), overrides.begin(), overrides.end());
    return parse(all);
  };
  if (!explicit_) return from_text();
  // Overrides of controller keys only; the latency's `auto` is not kept in the resolved
  // configuration (the other keys' are: controller_reads_vehicle), so it is left out whole.
  for (const std::string& o : overrides)
    if (o.rfind("controller.", 0) != 0 || o.rfind("controller.latency_compensation_s=", 0) == 0)
      return from_text();
  struct Set {
    std::vector<std::string> path;  // below its section
    std::vector<double> values;
    bool vehicle = false;
  };
  std::vector<Set> sets;
  for (const std::string& d : draws) {
    const std::size_t eq = d.find('=');
    if (eq == std::string::npos) return from_text();
    Set s;
    std::string_view key(d.data(), eq);
    s.vehicle = key.starts_with("vehicle.");
    if (!s.vehicle && !key.starts_with("environment.")) return from_text();
    key.remove_prefix(key.find('.') + 1);
    for (std::size_t dot; (dot = key.find('.')) != std::string_view::npos;
         key.remove_prefix(dot + 1))
      s.path.emplace_back(key.substr(0, dot));
    s.path.emplace_back(key);
    if (!plain_values(std::string_view(d).substr(eq + 1), s.values)) return from_text();
    sets.push_back(std::move(s));
  }
  auto kept = std::find_if(resolved_.begin(), resolved_.end(),
                           [&](const Resolved& r) { return r.overrides == overrides; });
  if (kept == resolved_.end()) {
    if (resolved_.size() == kResolvedKept) resolved_.clear();
    Resolved r{overrides, std::nullopt};
    try {
      Config c = parse(overrides);
      if (!controller_reads_vehicle(c.controller)) r.config = std::move(c);
    } catch (const ConfigError&) {
      // the base refused: the text gives the error, with the draws
    }
    resolved_.push_back(std::move(r));
    kept = resolved_.end() - 1;
  }
  if (!kept->config) return from_text();
  Config c = *kept->config;
  bool vehicle = false, environment = false;
  for (const Set& s : sets) {
    bool found = false;
    FieldSetter setter(s.path, 0, s.values, found);
    if (s.vehicle)
      visit_fields(setter, c.vehicle);
    else
      visit_fields(setter, c.scenario);
    if (!found) return from_text();
    (s.vehicle ? vehicle : environment) = true;
  }
  // The sections' own validations, in the text's order; a refusal is the text's to word, unless
  // no words are wanted.
  std::string refused;
  if (vehicle && !(refused = c.vehicle.validate()).empty())
    refused = "vehicle." + refused;
  else if (environment && !(refused = c.scenario.validate()).empty())
    refused = "environment." + refused;
  if (!refused.empty()) {
    if (refusal == Refusal::kWorded) return from_text();
    ++drawn_onto_resolved_;
    throw ConfigError(refused);
  }
  if (c.link.thrust_lag_auto) c.link.thrust_lag_s = c.vehicle.airframe.motor_tau_s;
  ++drawn_onto_resolved_;
  return c;
}

}  // namespace flatflight::io
