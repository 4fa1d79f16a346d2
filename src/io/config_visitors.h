#pragma once
// Internal to flatflight (not installed): the three walks of the field lists (config_fields.h).
// FieldReader reads a section's keys from YAML, FieldWriter prints them, FieldLister collects
// the reference of every key (config_keys()).

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "config_fields.h"
#include "yaml_reader.h"

namespace flatflight::io {

class FieldReader {
 public:
  explicit FieldReader(Section& s) : s_(s) {}

  void field(const char* k, double& x, const char*) { s_.number(k, x); }
  void field(const char* k, Vec3& x, const char*) { s_.vec3(k, x); }
  void field(const char* k, bool& x, const char*) { s_.boolean(k, x); }
  void field(const char* k, std::uint64_t& x, const char*) { s_.whole(k, x); }
  void field(const char* k, std::string& x, const char*) { s_.text(k, x); }
  template <class E>
  requires std::is_enum_v<E>
  void field(const char* k, E& x, const char*) { s_.enumeration(k, x); }
  void field(const char* k, Degrees x, const char*) {
    double degrees = x.radians / kDegToRad;
    s_.number(k, degrees);
    x.radians = degrees * kDegToRad;
  }
  void field(const char* k, AutoNumber x, const char*) {
    if (!s_.has(k)) return;
    if (scalar_text(s_.raw(k)) == "auto") {
      x.is_auto = true;
      return;
    }
    s_.number(k, x.value);
    x.is_auto = false;
  }
  void field(const char* k, OptionalNumber x, const char*) { s_.number(k, x.value); }
  void field(const char* k, HandOverMode x, const char*) {
    std::string t = bridge::to_string(x.mode);
    s_.text(k, t);
    if (t == "hold")
      x.mode = bridge::FlightMode::kHold;
    else if (t == "land")
      x.mode = bridge::FlightMode::kLand;
    else
      fail(s_.key(k), t, "use hold or land");
  }
  void field(const char* k, std::vector<sim::Rotor>& rotors, const char*);

  template <class F>
  void section(const char* k, const char*, F&& f) {
    Section sub = s_.sub(k);
    FieldReader r(sub);
    f(r);
    sub.finish();
  }
  void input(const char* k, const char*, const char*) { s_.has(k); }
  template <class F>
  void comment(F&&) {}

 private:
  Section& s_;
};

class FieldWriter {
 public:
  explicit FieldWriter(YAML::Emitter& e) : e_(e) {}

  template <class T>
  requires(std::is_arithmetic_v<T> ||
           std::is_same_v<T, std::string>) void field(const char* k, const T& x, const char*) {
    e_ << YAML::Key << k << YAML::Value << x;
  }
  void field(const char* k, const Vec3& x, const char*) {
    e_ << YAML::Key << k << YAML::Value << YAML::Flow << YAML::BeginSeq << x.x() << x.y() << x.z()
       << YAML::EndSeq;
  }
  template <class E>
  requires std::is_enum_v<E>
  void field(const char* k, const E& x, const char*) {
    e_ << YAML::Key << k << YAML::Value << enum_name(x);
  }
  void field(const char* k, Degrees x, const char* doc) { field(k, x.radians / kDegToRad, doc); }
  void field(const char* k, AutoNumber x, const char* doc) {
    if (x.print_auto && x.is_auto)
      field(k, std::string("auto"), doc);
    else
      field(k, x.value, doc);
  }
  void field(const char* k, OptionalNumber x, const char* doc) {
    if (!std::isnan(x.value)) field(k, x.value, doc);
  }
  void field(const char* k, HandOverMode x, const char* doc) {
    field(k, std::string(bridge::to_string(x.mode)), doc);
  }
  void field(const char* k, const std::vector<sim::Rotor>& rotors, const char*);

  template <class F>
  void section(const char* k, const char*, F&& f) {
    e_ << YAML::Key << k << YAML::Value << YAML::BeginMap;
    f(*this);
    e_ << YAML::EndMap;
  }
  void input(const char*, const char*, const char*) {}
  template <class F>
  void comment(F&& f) {
    e_ << YAML::Comment(f());
  }

 private:
  YAML::Emitter& e_;
};

class FieldLister {
 public:
  FieldLister(std::vector<ConfigKey>& out, std::string prefix)
      : out_(out), prefix_(std::move(prefix)) {}

  void field(const char* k, double x, const char* doc) { add(k, "number", number(x), doc); }
  void field(const char* k, const Vec3& x, const char* doc) {
    add(k, "3 numbers", fmt::format("[{}, {}, {}]", x.x(), x.y(), x.z()), doc);
  }
  void field(const char* k, bool x, const char* doc) {
    add(k, "true / false", x ? "true" : "false", doc);
  }
  void field(const char* k, std::uint64_t x, const char* doc) {
    add(k, "whole number", std::to_string(x), doc);
  }
  void field(const char* k, const std::string& x, const char* doc) { add(k, "name", x, doc); }
  template <class E>
  requires std::is_enum_v<E>
  void field(const char* k, E x, const char* doc) {
    add(k, enum_choices<E>(" / "), enum_name(x), doc);
  }
  void field(const char* k, Degrees x, const char* doc) {
    add(k, "number", number(x.radians / kDegToRad), doc);
  }
  void field(const char* k, AutoNumber x, const char* doc) {
    add(k, "number or auto", x.is_auto ? "auto" : number(x.value), doc);
  }
  void field(const char* k, OptionalNumber x, const char* doc) {
    add(k, "number", std::isnan(x.value) ? "none" : number(x.value), doc);
  }
  void field(const char* k, HandOverMode x, const char* doc) {
    add(k, "hold / land", bridge::to_string(x.mode), doc);
  }
  void field(const char* k, const std::vector<sim::Rotor>&, const char* doc) {
    add(k, "list", "the preset's", doc);
  }

  template <class F>
  void section(const char* k, const char*, F&& f) {
    FieldLister sub(out_, prefix_ + k + ".");
    f(sub);
  }
  void input(const char* k, const char* kind, const char* doc) { add(k, kind, "", doc); }
  template <class F>
  void comment(F&&) {}

 private:
  static std::string number(double x) { return fmt::format("{}", x); }
  void add(const char* k, std::string kind, std::string value, const char* doc) {
    out_.push_back({prefix_ + k, std::move(kind), std::move(value), doc});
  }
  std::vector<ConfigKey>& out_;
  std::string prefix_;
};

/// Sets the plain field (a number or 3 numbers in the list: not a tilt in degrees, an `auto`,
/// an optional limit, a word, a switch) that `path` names below the walked section to `values`
/// (1 or 3 of them); `found` says whether there was one of that size. What campaigns' drawn
/// values go through (ConfigTemplate::parse_drawn), keeping every other kind to the reader.
class FieldSetter {
 public:
  FieldSetter(const std::vector<std::string>& path, std::size_t depth,
              const std::vector<double>& values, bool& found)
      : path_(path), depth_(depth), values_(values), found_(found) {}

  void field(const char* k, double& x, const char*) {
    if (!leaf(k) || values_.size() != 1) return;
    x = values_[0];
    found_ = true;
  }
  void field(const char* k, Vec3& x, const char*) {
    if (!leaf(k) || values_.size() != 3) return;
    x = Vec3(values_[0], values_[1], values_[2]);
    found_ = true;
  }
  template <class T>
  void field(const char*, T&&, const char*) {}

  template <class F>
  void section(const char* k, const char*, F&& f) {
    if (depth_ + 1 >= path_.size() || path_[depth_] != k) return;
    FieldSetter sub(path_, depth_ + 1, values_, found_);
    f(sub);
  }
  void input(const char*, const char*, const char*) {}
  template <class F>
  void comment(F&&) {}

 private:
  bool leaf(const char* k) const { return depth_ + 1 == path_.size() && path_[depth_] == k; }
  const std::vector<std::string>& path_;
  std::size_t depth_;
  const std::vector<double>& values_;
  bool& found_;
};

}  // namespace flatflight::io
