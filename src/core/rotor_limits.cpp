#include "flatflight/core/rotor_limits.h"

#include <cmath>

#include "flatflight/core/assert.h"
#include "flatflight/core/validation.h"

namespace flatflight {

std::string RotorLimits::validate() const {
  if (!known()) return {};
  const auto n = thrust_from_wrench.rows();
  if (n < 4 || n > kMaxRotors || !thrust_from_wrench.allFinite())
    return "the allocation must have 4 to 8 finite rows, one per rotor";
  if (auto m = first_error({check_positive("kf_N_per_radps2", kf_N_per_radps2),
                            check_nonnegative("min_speed_radps", min_speed_radps),
                            check_positive("max_speed_radps", max_speed_radps)});
      !m.empty())
    return m;
  if (!(max_speed_radps > min_speed_radps))
    return rule_broken("max_speed_radps", max_speed_radps, "must be > min_speed_radps");
  return {};
}

RotorVector RotorLimits::thrusts_N(double thrust_N, const Vec3& torque_b_Nm) const {
  FF_DEMAND(known());
  return thrust_from_wrench *
         Eigen::Vector4d(thrust_N, torque_b_Nm.x(), torque_b_Nm.y(), torque_b_Nm.z());
}

double RotorLimits::speed_radps(double f) const {
  const double w = std::sqrt(std::abs(f) / kf_N_per_radps2);
  return f < 0.0 ? -w : w;
}

double RotorLimits::lowest_speed_radps(double margin) const {
  FF_DEMAND(margin >= 0.0 && margin < 0.5);
  return min_speed_radps + margin * (max_speed_radps - min_speed_radps);
}

double RotorLimits::highest_speed_radps(double margin) const {
  FF_DEMAND(margin >= 0.0 && margin < 0.5);
  return max_speed_radps - margin * (max_speed_radps - min_speed_radps);
}

}  // namespace flatflight
