#include "flatflight/core/controller_params.h"

#include <cmath>

#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight {

std::string ControllerParams::validate() const {
  if (auto m = disturbance.validate(); !m.empty()) return "disturbance." + m;
  return first_error(
      {check_nonnegative("q_position", q_position), check_nonnegative("q_velocity", q_velocity),
       check_nonnegative("q_heading", q_heading),
       check_nonnegative("q_position_integral", q_position_integral),
       check_nonnegative("q_heading_integral", q_heading_integral),
       check_positive("r_acceleration", r_acceleration), check_positive("r_yaw_rate", r_yaw_rate),
       check_nonnegative("integrator_limit_position", integrator_limit_position),
       check_nonnegative("integrator_limit_heading", integrator_limit_heading),
       check_range("tilt_lead_s", tilt_lead_s, 0.0, 1.0, "must be in [0, 1] s"),
       check_range("thrust_lead_s", thrust_lead_s, 0.0, 1.0, "must be in [0, 1] s"),
       check_nonnegative("drag_compensation_b_per_s", drag_compensation_b_per_s),
       check_range("drag_compensation_quadratic_per_m", drag_compensation_quadratic_per_m, 0.0,
                   10.0, "must be in [0, 10] 1/m"),
       check_range("thrust_adaptation_gain", thrust_adaptation_gain, 0.0, 100.0,
                   "must be in [0, 100] 1/s^2 (0: off)"),
       check_range("rates_tilt_gain_per_s", rates_tilt_gain_per_s, 1e-3, 100.0,
                   "must be in [0.001, 100] 1/s"),
       check_range("rates_yaw_gain_per_s", rates_yaw_gain_per_s, 1e-3, 100.0,
                   "must be in [0.001, 100] 1/s"),
       check_range("rates_lead_s", rates_lead_s, 0.0, 1.0, "must be in [0, 1] s")});
}

void ControllerParams::scale_weights_to_bandwidth(double w, const bool which[5]) {
  const double l = w / kDefaultWeightsBandwidth_radps, l2 = l * l, l4 = l2 * l2;
  if (which[0]) q_position *= l4;
  if (which[1]) q_velocity *= l2;
  if (which[2]) q_heading *= l2;
  if (which[3]) q_position_integral *= l4 * l2;
  if (which[4]) q_heading_integral *= l4;
}

void ControllerParams::check() const {
  if (auto m = validate(); !m.empty()) throw ConfigError("controller: " + m);
}

}  // namespace flatflight
