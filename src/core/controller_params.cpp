#include "flatflight/core/controller_params.h"

#include <cmath>
#include <sstream>

#include "flatflight/core/errors.h"

namespace flatflight {
namespace {
std::string check_nonneg(const char* field, double v, bool strict) {
  if (std::isfinite(v) && (strict ? v > 0.0 : v >= 0.0)) return {};
  std::ostringstream s;
  s << field << " = " << v << " is not allowed: must be " << (strict ? "> 0" : ">= 0");
  return s.str();
}
}  // namespace

std::string ControllerParams::validate() const {
  const char* axes[3] = {"[0]", "[1]", "[2]"};
  struct Item {
    const char* name;
    const Vec3* v;
    bool strict;
  };
  const Item vectors[] = {{"q_position", &q_position, false},
                          {"q_velocity", &q_velocity, false},
                          {"q_position_integral", &q_position_integral, false},
                          {"r_acceleration", &r_acceleration, true},
                          {"integrator_limit_position", &integrator_limit_position, false}};
  for (const auto& item : vectors)
    for (int i = 0; i < 3; ++i)
      if (auto m =
              check_nonneg((std::string(item.name) + axes[i]).c_str(), (*item.v)(i), item.strict);
          !m.empty())
        return m;
  if (auto m = check_nonneg("q_heading", q_heading, false); !m.empty()) return m;
  if (auto m = check_nonneg("q_heading_integral", q_heading_integral, false); !m.empty()) return m;
  if (auto m = check_nonneg("r_yaw_rate", r_yaw_rate, true); !m.empty()) return m;
  if (auto m = check_nonneg("integrator_limit_heading", integrator_limit_heading, false);
      !m.empty())
    return m;
  for (const auto& [name, lead] :
       {std::pair{"tilt_lead_s", tilt_lead_s}, std::pair{"thrust_lead_s", thrust_lead_s}})
    if (!(std::isfinite(lead) && lead >= 0.0 && lead <= 1.0)) {
      std::ostringstream s;
      s << name << " = " << lead << " is not allowed: must be in [0, 1] s";
      return s.str();
    }
  return {};
}

void ControllerParams::check() const {
  if (auto m = validate(); !m.empty()) throw ConfigError("controller: " + m);
}

}  // namespace flatflight
