#include "flatflight/core/validation.h"

#include <cmath>
#include <sstream>

namespace flatflight {

std::string rule_broken(const std::string& name, double value, const std::string& rule) {
  std::ostringstream s;
  s << name << " = " << value << " is not allowed: " << rule;
  return s.str();
}

std::string check_positive(const std::string& name, double v) {
  return std::isfinite(v) && v > 0.0 ? std::string() : rule_broken(name, v, "must be > 0");
}

std::string check_nonnegative(const std::string& name, double v) {
  return std::isfinite(v) && v >= 0.0 ? std::string() : rule_broken(name, v, "must be >= 0");
}

std::string check_range(const std::string& name, double v, double lo, double hi,
                        const std::string& rule) {
  return std::isfinite(v) && v >= lo && v <= hi ? std::string() : rule_broken(name, v, rule);
}

namespace {
template <class Check>
std::string each(const std::string& name, const Vec3& v, Check check) {
  for (int i = 0; i < 3; ++i)
    if (auto m = check(name + "[" + std::to_string(i) + "]", v(i)); !m.empty()) return m;
  return {};
}
}  // namespace

std::string check_positive(const std::string& name, const Vec3& v) {
  return each(name, v, [](const std::string& n, double x) { return check_positive(n, x); });
}

std::string check_nonnegative(const std::string& name, const Vec3& v) {
  return each(name, v, [](const std::string& n, double x) { return check_nonnegative(n, x); });
}

std::string first_error(std::initializer_list<std::string> messages) {
  for (const auto& m : messages)
    if (!m.empty()) return m;
  return {};
}

}  // namespace flatflight
