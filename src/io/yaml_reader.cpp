#include "yaml_reader.h"

#include <charconv>
#include <cmath>

namespace flatflight::io {

std::string echo(const std::string& value) {
  if (value.size() <= kEchoLimit) return value;
  return value.substr(0, kEchoLimit) + "... (" + std::to_string(value.size()) + " characters)";
}

void fail(const std::string& key, const std::string& value, const std::string& rule) {
  throw ConfigError(echo(key) + " = '" + echo(value) + "' is not allowed: " + rule);
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

double parse_number(const YAML::Node& n, const std::string& key) {
  const std::string t = n.IsScalar() ? n.Scalar() : scalar_text(n);
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (!n.IsScalar() || t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() ||
      !std::isfinite(v))
    fail(key, t, "must be a finite number");
  return v;
}

void check(const std::string& message, const std::string& prefix) {
  if (!message.empty()) throw ConfigError(prefix + message);
}

Section::Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    fail(path_.empty() ? "config" : path_, scalar_text(node_), "must be a section (a map of keys)");
}

std::string Section::key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

bool Section::has(const std::string& k) {
  known_.insert(k);
  if (!(node_ && node_.IsMap() && node_[k])) return false;
  if (node_[k].IsNull())
    fail(key(k), "null", "must have a value (leave the key out to use the default)");
  return true;
}

YAML::Node Section::raw(const std::string& k) { return has(k) ? node_[k] : YAML::Node(); }

Section Section::sub(const std::string& k) {
  known_.insert(k);
  return Section(node_ && node_.IsMap() ? node_[k] : YAML::Node(), key(k));
}

void Section::number(const std::string& k, double& out) {
  if (!has(k)) return;
  out = parse_number(node_[k], key(k));
}

void Section::vec3(const std::string& k, Vec3& out) {
  if (!has(k)) return;
  const YAML::Node n = node_[k];
  if (!n.IsSequence() || n.size() != 3) fail(key(k), scalar_text(n), "must be a list of 3 numbers");
  for (std::size_t i = 0; i < 3; ++i)
    out(static_cast<int>(i)) = parse_number(n[i], key(k) + "[" + std::to_string(i) + "]");
}

void Section::boolean(const std::string& k, bool& out) {
  if (!has(k)) return;
  const std::string t = scalar_text(node_[k]);
  if (t == "true")
    out = true;
  else if (t == "false")
    out = false;
  else
    fail(key(k), t, "must be true or false");
}

void Section::text(const std::string& k, std::string& out) {
  if (!has(k)) return;
  const YAML::Node n = node_[k];
  if (!n.IsScalar()) fail(key(k), scalar_text(n), "must be a single word");
  out = n.Scalar();
}

void Section::whole(const std::string& k, std::uint64_t& out) {
  if (!has(k)) return;
  const std::string t = scalar_text(node_[k]);
  std::uint64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
    fail(key(k), t, "must be a whole number >= 0");
  out = v;
}

void Section::finish() const {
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

}  // namespace flatflight::io
