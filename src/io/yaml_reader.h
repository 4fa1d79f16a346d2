#pragma once
// Internal to flatflight (not installed): the one reader of YAML values for the configuration,
// the campaign spec and command-line values. Every value is checked as it is read and a bad one
// throws ConfigError naming the dotted key, the value (cut to 80 characters) and the rule.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <string>

#include "flatflight/core/enum_names.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/types.h"

namespace flatflight::io {

/// A value echoed in a message is cut to this many characters (a 4 MB list must not give a
/// 4 MB message).
constexpr std::size_t kEchoLimit = 80;

/// `value` cut to kEchoLimit characters, with its length when cut.
std::string echo(const std::string& value);

/// Throws ConfigError "KEY = 'VALUE' is not allowed: RULE" (key and value echoed).
[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& rule);

/// A node as the text it was written as (a scalar's own text, anything else in flow style).
std::string scalar_text(const YAML::Node& n);

/// A finite number written as a YAML scalar (the whole text, nothing after it); ConfigError
/// naming `key` otherwise.
double parse_number(const YAML::Node& n, const std::string& key);

/// Throws ConfigError(prefix + message) when message is not empty (a validate() result).
void check(const std::string& message, const std::string& prefix);

/// A map of the YAML tree at a dotted path; remembers which keys were read so that the rest can
/// be reported as unknown by finish(). A key absent from the map leaves its value as it was.
class Section {
 public:
  Section(const YAML::Node& node, std::string path);

  /// The dotted path of key k in this section.
  std::string key(const std::string& k) const;
  /// True when the key holds a value. An explicit null (`key: ~`, `key:`, Python None) is an
  /// error rather than a silent default.
  bool has(const std::string& k);
  /// The key's node (empty when absent).
  YAML::Node raw(const std::string& k);
  /// The section under key k (an absent key gives an empty section).
  Section sub(const std::string& k);

  void number(const std::string& k, double& out);
  void vec3(const std::string& k, Vec3& out);
  /// Exactly `true` or `false`.
  void boolean(const std::string& k, bool& out);
  /// A scalar.
  void text(const std::string& k, std::string& out);
  /// A whole number >= 0.
  void whole(const std::string& k, std::uint64_t& out);
  /// One of the names in E's table (enum_names.h).
  template <class E>
  void enumeration(const std::string& k, E& out) {
    if (!has(k)) return;
    const YAML::Node n = node_[k];
    const std::string t = scalar_text(n);
    const auto v = n.IsScalar() ? parse_enum<E>(t) : std::nullopt;
    if (!v) fail(key(k), t, "use one of " + enum_choices<E>());
    out = *v;
  }

  /// Every key of the map must have been read.
  void finish() const;

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> known_;
};

}  // namespace flatflight::io
