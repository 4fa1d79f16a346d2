#include "flatflight/campaign/campaign_spec.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "flatflight/campaign/counter_rng.h"
#include "flatflight/core/errors.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/input_file.h"
#include "io/yaml_reader.h"

namespace flatflight::campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTruncationTries = 64;

[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& rule) {
  throw ConfigError("campaign: " + key + " = '" + value.substr(0, 80) +
                    "' is not allowed: " + rule);
}

std::string text_of(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// The configuration's reader of numbers and words (io/yaml_reader.h), with this file's prefix.
double number(const YAML::Node& n, const std::string& key) {
  try {
    return io::parse_number(n, key);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("campaign: ") + e.what());
  }
}

bool boolean(const YAML::Node& n, const std::string& key) {
  const std::string t = text_of(n);
  if (t != "true" && t != "false") fail(key, t, "must be true or false");
  return t == "true";
}

// A parameter must be one value of the configuration: a listed key (docs/configuration.md)
// that holds a number, a list of 3, a switch or a word, not a section, a list or a file.
void check_parameter_key(const std::string& key) {
  static const std::vector<io::ConfigKey> keys = io::config_keys();
  for (const io::ConfigKey& k : keys)
    if (k.path == key) {
      if (k.kind == "list" || k.kind == "file" || k.kind == "text")
        fail("parameters." + key, "", "is a " + k.kind + ", not a value a campaign can draw");
      return;
    }
  fail("parameters." + key, "",
       "is not a configuration key (a dotted key such as vehicle.mass_kg; every key is in "
       "docs/configuration.md and `flatflight config --reference`)");
}

// A number or a list of 3: per-axis values (size 1 or 3).
std::vector<double> per_axis(const YAML::Node& n, const std::string& key) {
  if (n.IsSequence()) {
    if (n.size() != 3) fail(key, text_of(n), "must be a number or a list of 3 numbers");
    return {number(n[0], key + "[0]"), number(n[1], key + "[1]"), number(n[2], key + "[2]")};
  }
  return {number(n, key)};
}

// The base configuration's value of a dotted key, per axis (empty if not a number or vector).
std::vector<double> base_value(const YAML::Node& root, const std::string& key) {
  YAML::Node n = YAML::Clone(root);
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (!n.IsMap() || !n[part]) return {};
    n = n[part];
  }
  try {
    if (n.IsSequence() && n.size() == 3)
      return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
    if (n.IsScalar()) return {n.as<double>()};
  } catch (const YAML::Exception&) {
  }
  return {};
}

std::string format_value(const std::vector<double>& v) {
  if (v.size() == 1) return fmt::format("{}", v[0]);
  return fmt::format("[{}, {}, {}]", v[0], v[1], v[2]);
}

Parameter parse_parameter(const std::string& key, const YAML::Node& n, const YAML::Node& base) {
  const std::string where = "parameters." + key;
  if (!n.IsMap()) fail(where, text_of(n), "must be a map with dist and its values");
  Parameter p;
  p.key = key;
  Distribution& d = p.dist;
  static const char* const kKeys[] = {"dist", "low", "high", "mean", "std", "values", "scale_base"};
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    if (std::find(std::begin(kKeys), std::end(kKeys), k) == std::end(kKeys))
      fail(where + "." + k, text_of(kv.second),
           "unknown key (use dist, low, high, mean, std, values, scale_base)");
  }
  if (!n["dist"]) fail(where + ".dist", "", "is required: uniform, normal, log_uniform or choice");
  const std::string dist = text_of(n["dist"]);
  if (dist == "uniform")
    d.kind = Distribution::Kind::kUniform;
  else if (dist == "normal")
    d.kind = Distribution::Kind::kNormal;
  else if (dist == "log_uniform")
    d.kind = Distribution::Kind::kLogUniform;
  else if (dist == "choice")
    d.kind = Distribution::Kind::kChoice;
  else
    fail(where + ".dist", dist, "use uniform, normal, log_uniform or choice");
  if (n["scale_base"]) d.scale_base = boolean(n["scale_base"], where + ".scale_base");
  if (d.kind == Distribution::Kind::kChoice) {
    const YAML::Node v = n["values"];
    if (!v || !v.IsSequence() || v.size() == 0)
      fail(where + ".values", v ? text_of(v) : "", "must be a non-empty list");
    for (const auto& c : v) d.choices.push_back(text_of(c));
    if (d.scale_base) fail(where + ".scale_base", "true", "does not apply to a choice");
    return p;
  }
  const auto get = [&](const char* k, bool required) -> std::vector<double> {
    if (!n[k]) {
      if (required) fail(where + "." + k, "", std::string("is required for dist ") + dist);
      return {};
    }
    return per_axis(n[k], where + "." + k);
  };
  const bool normal = d.kind == Distribution::Kind::kNormal;
  d.low = get("low", !normal);
  d.high = get("high", !normal);
  d.mean = get("mean", normal);
  d.std_dev = get("std", normal);
  for (const auto* v : {&d.low, &d.high, &d.mean, &d.std_dev}) d.axes = std::max(d.axes, v->size());
  for (auto* v : {&d.low, &d.high, &d.mean, &d.std_dev}) {
    if (v->empty()) v->assign(d.axes, kNaN);
    if (v->size() == 1 && d.axes == 3) v->assign(3, (*v)[0]);
  }
  for (std::size_t i = 0; i < d.axes; ++i) {
    const std::string ax = d.axes == 3 ? fmt::format("[{}]", i) : "";
    if (!std::isnan(d.low[i]) && !std::isnan(d.high[i]) && d.low[i] > d.high[i])
      fail(where + ".low" + ax, fmt::format("{}", d.low[i]),
           fmt::format("must be <= high ({})", d.high[i]));
    if (normal && !(d.std_dev[i] >= 0.0))
      fail(where + ".std" + ax, fmt::format("{}", d.std_dev[i]), "must be >= 0");
    if (d.kind == Distribution::Kind::kLogUniform && !(d.low[i] > 0.0))
      fail(where + ".low" + ax, fmt::format("{}", d.low[i]), "must be > 0 for log_uniform");
  }
  if (d.scale_base) {
    p.base = base_value(base, key);
    if (p.base.size() != d.axes)
      fail(where + ".scale_base", "true",
           "needs a base value of the key with " + std::to_string(d.axes) + " number(s)");
  }
  return p;
}

}  // namespace

CampaignSpec parse_campaign(const std::string& text, const std::string& base_dir,
                            const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("campaign " + name + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError("campaign " + name + ": the top level must be a map");
  static const char* const kKeys[] = {"base",       "base_config",  "set",
                                      "flights",    "seed",         "controllers",
                                      "parameters", "max_attempts", "failure"};
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    if (std::find(std::begin(kKeys), std::end(kKeys), k) == std::end(kKeys))
      fail(k, text_of(kv.second),
           "unknown key (use base, base_config, set, flights, seed, controllers, parameters, "
           "max_attempts, failure)");
  }
  CampaignSpec s;
  s.name = name;
  std::vector<std::string> files, overrides;
  if (root["base"]) {
    const YAML::Node b = root["base"];
    const auto add = [&](const std::string& f) {
      const std::filesystem::path p(f);
      files.push_back(p.is_absolute() ? f : (std::filesystem::path(base_dir) / p).string());
    };
    if (b.IsSequence())
      for (const auto& f : b) add(text_of(f));
    else
      add(text_of(b));
  }
  if (root["set"]) {
    if (!root["set"].IsSequence()) fail("set", text_of(root["set"]), "must be a list of key=value");
    for (const auto& o : root["set"]) overrides.push_back(text_of(o));
  }
  if (root["base"] && root["base_config"])
    fail("base_config", "", "give base or base_config, not both");
  io::Config base;
  if (root["base_config"]) {
    if (!root["base_config"].IsMap())
      fail("base_config", text_of(root["base_config"]), "must be a map");
    YAML::Emitter e;
    e << root["base_config"];
    base = flight::parse_config(e.c_str(), overrides, {}, name + " base_config");
  } else {
    base = flight::load_config(files, overrides);
  }
  s.base_yaml = io::dump_config(base);
  s.base_controller = base.controller;
  if (root["flights"]) {
    const double f = number(root["flights"], "flights");
    if (!(f >= 1 && f <= static_cast<double>(kMaxCampaignFlights) && f == std::floor(f)))
      fail("flights", text_of(root["flights"]), "must be a whole number in [1, 1e6]");
    s.flights = static_cast<std::size_t>(f);
  }
  if (root["seed"]) {
    const std::string t = text_of(root["seed"]);
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 19)
      fail("seed", t, "must be a whole number >= 0");
    s.seed = std::stoull(t);
  }
  if (root["max_attempts"]) {
    const double a = number(root["max_attempts"], "max_attempts");
    if (!(a >= 1 && a <= 100 && a == std::floor(a)))
      fail("max_attempts", text_of(root["max_attempts"]), "must be a whole number in [1, 100]");
    s.max_attempts = static_cast<int>(a);
  }
  // A planned path's corridor is the default bound: a flight outside it failed the course.
  if (!std::isnan(base.trajectory.corridor_m)) s.failure.max_error_m = base.trajectory.corridor_m;
  if (root["failure"]) {
    const YAML::Node f = root["failure"];
    if (!f.IsMap()) fail("failure", text_of(f), "must be a map: {max_error_m: M}");
    for (const auto& kv : f)
      if (kv.first.Scalar() != "max_error_m")
        fail("failure." + kv.first.Scalar(), text_of(kv.second), "unknown key (use max_error_m)");
    if (f["max_error_m"]) {
      const double m = number(f["max_error_m"], "failure.max_error_m");
      if (!(m > 0.0 && m <= 1e3))
        fail("failure.max_error_m", text_of(f["max_error_m"]), "must be in (0, 1000] m");
      s.failure.max_error_m = m;
    }
  }
  if (root["controllers"]) {
    const YAML::Node c = root["controllers"];
    if (!c.IsSequence() || c.size() == 0)
      fail("controllers", text_of(c), "must be a non-empty list of controller types");
    for (const auto& t : c) {
      if (!io::parse_controller_type(text_of(t)))
        fail("controllers", text_of(t), "use one of " + enum_choices<ControllerType>());
      s.controllers.push_back(text_of(t));
    }
  } else {
    s.controllers.push_back(io::to_string(base.controller.type));
  }
  const YAML::Node base_tree = YAML::Load(s.base_yaml);
  if (root["parameters"]) {
    const YAML::Node ps = root["parameters"];
    if (!ps.IsMap()) fail("parameters", text_of(ps), "must be a map of configuration keys");
    YAML::Emitter e;
    e << ps;
    s.parameters_yaml = e.c_str();
    for (const auto& kv : ps) {
      if (!kv.first.IsScalar()) fail("parameters", text_of(kv.first), "keys must be plain words");
      check_parameter_key(kv.first.Scalar());
      Parameter p = parse_parameter(kv.first.Scalar(), kv.second, base_tree);
      s.parameters.push_back(std::move(p));
    }
  }
  // Every key must be one the configuration has: one draw of flight 0 is parsed (a value the
  // configuration refuses is fine here; an unknown key is not).
  for (const Parameter& p : s.parameters) {
    CampaignSpec one = s;
    one.parameters = {p};
    try {
      flight::parse_config(s.base_yaml, draw(one, 0, 0).overrides);
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      if (m.find("unknown key") != std::string::npos ||
          m.find("holds a value, not a section") != std::string::npos)
        fail("parameters." + p.key, "", "is not a configuration key: " + m);
    }
  }
  return s;
}

CampaignSpec load_campaign(const std::string& path) {
  const std::string text = io::read_input_file(path, "campaign", io::kMaxConfigBytes);
  const std::filesystem::path p(path);
  return parse_campaign(text, p.has_parent_path() ? p.parent_path().string() : ".",
                        p.filename().string());
}

std::string resolved_yaml(const CampaignSpec& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "base_config" << YAML::Value << YAML::Load(s.base_yaml);
  e << YAML::Key << "flights" << YAML::Value << s.flights;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  e << YAML::Key << "max_attempts" << YAML::Value << s.max_attempts;
  if (!std::isnan(s.failure.max_error_m))
    e << YAML::Key << "failure" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "max_error_m" << YAML::Value << s.failure.max_error_m << YAML::EndMap;
  e << YAML::Key << "controllers" << YAML::Value << YAML::Flow << s.controllers;
  if (!s.parameters_yaml.empty())
    e << YAML::Key << "parameters" << YAML::Value << YAML::Load(s.parameters_yaml);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

Draw draw(const CampaignSpec& spec, std::size_t flight, int attempt) {
  Draw d;
  for (const Parameter& p : spec.parameters) {
    const CounterRng rng{spec.seed, flight,
                         stream_of(p.key) ^ mix64(static_cast<std::uint64_t>(attempt))};
    const Distribution& dist = p.dist;
    if (dist.kind == Distribution::Kind::kChoice) {
      const auto n = dist.choices.size();
      const auto i = static_cast<std::size_t>(rng.uniform(0) * static_cast<double>(n));
      const std::size_t k = std::min(i, n - 1);
      d.values.push_back(static_cast<double>(k));
      d.texts.push_back(dist.choices[k]);
      d.overrides.push_back(p.key + "=" + dist.choices[k]);
      continue;
    }
    std::vector<double> v(dist.axes);
    for (std::size_t a = 0; a < dist.axes; ++a) {
      const std::uint64_t base_counter = a * 1024;
      const double lo = dist.low[a], hi = dist.high[a];
      double x = 0.0;
      switch (dist.kind) {
        case Distribution::Kind::kUniform:
          x = lo + (hi - lo) * rng.uniform(base_counter);
          break;
        case Distribution::Kind::kLogUniform:
          x = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * rng.uniform(base_counter));
          break;
        case Distribution::Kind::kNormal: {
          int k = 0;
          do {
            x = dist.mean[a] + dist.std_dev[a] * rng.normal(base_counter / 2 + k);
          } while (++k < kTruncationTries &&
                   ((!std::isnan(lo) && x < lo) || (!std::isnan(hi) && x > hi)));
          if (!std::isnan(lo)) x = std::max(x, lo);
          if (!std::isnan(hi)) x = std::min(x, hi);
          break;
        }
        case Distribution::Kind::kChoice:
          break;
      }
      if (dist.scale_base) x *= p.base[a];
      v[a] = x;
    }
    d.values.insert(d.values.end(), v.begin(), v.end());
    const std::string text = format_value(v);
    d.texts.push_back(text);
    d.overrides.push_back(p.key + "=" + text);
  }
  return d;
}

std::vector<std::string> value_columns(const CampaignSpec& spec) {
  std::vector<std::string> c;
  for (const Parameter& p : spec.parameters) {
    if (p.dist.axes == 1)
      c.push_back(p.key);
    else
      for (std::size_t i = 0; i < p.dist.axes; ++i) c.push_back(fmt::format("{}[{}]", p.key, i));
  }
  return c;
}

}  // namespace flatflight::campaign
