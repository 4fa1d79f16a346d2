#include "flatflight/offboard/offboard_params.h"

#include "flatflight/core/validation.h"

namespace flatflight::offboard {

std::string OffboardParams::validate() const {
  using bridge::FlightMode;
  if (auto m = first_error(
          {check_range("telemetry_rate_hz", telemetry_rate_hz, 2.0, 1000.0,
                       "must be in [2, 1000] Hz"),
           check_range("telemetry_timeout_s", telemetry_timeout_s, 0.01, 10.0,
                       "must be in [0.01, 10] s"),
           check_range("connect_timeout_s", connect_timeout_s, 0.1, 3600.0,
                       "must be in [0.1, 3600] s"),
           check_range("stream_before_mode_s", stream_before_mode_s, 0.5, 60.0,
                       "must be in [0.5, 60] s (PX4 wants setpoints before the switch)"),
           check_range("command_timeout_s", command_timeout_s, 0.1, 60.0, "must be in [0.1, 60] s"),
           check_range("arm_wait_s", arm_wait_s, 0.1, 3600.0, "must be in [0.1, 3600] s"),
           check_positive("max_start_distance_m", max_start_distance_m),
           check_positive("ramp_speed_mps", ramp.max_speed_mps),
           check_positive("ramp_accel_mps2", ramp.max_accel_mps2),
           check_positive("ramp_yaw_rate_radps", ramp.max_yaw_rate_radps),
           check_range("hold_s", hold_s, 0.0, 3600.0, "must be in [0, 3600] s"),
           check_positive("max_position_error_m", max_position_error_m),
           check_range("state_delay_s", state_delay_s, 0.0, 1.0, "must be in [0, 1] s"),
           check_range("thrust.lag_s", thrust_lag_s, 0.0, 1.0, "must be in [0, 1] s")});
      !m.empty())
    return m;
  if (end_mode != FlightMode::kHold && end_mode != FlightMode::kLand)
    return "end is not allowed: use hold or land";
  if (failsafe_mode != FlightMode::kHold && failsafe_mode != FlightMode::kLand)
    return "failsafe is not allowed: use hold or land";
  if (auto m = thrust.validate(); !m.empty()) return "thrust." + m;
  if (autopilot == bridge::Autopilot::kArduPilot && thrust.curve_factor != 0.0)
    return rule_broken("thrust.curve_factor", thrust.curve_factor,
                       "must be 0 with autopilot = ardupilot: ArduPilot takes a thrust and "
                       "linearises its motors itself (MOT_THST_EXPO)");
  if (auto m = estimator.validate(); !m.empty()) return "hover_estimator." + m;
  if (auto m = mocap.validate(); !m.empty()) return "mocap." + m;
  return {};
}

std::string MocapParams::validate() const {
  if (source != "none" && source.rfind("vrpn://", 0) != 0 && source.rfind("udpin://", 0) != 0)
    return "source = '" + source.substr(0, 80) +
           "' is not allowed: use none, vrpn://TRACKER@HOST[:PORT] or udpin://HOST:PORT";
  if (sensor > 1000)
    return "sensor = " + std::to_string(sensor) + " is not allowed: must be in [0, 1000]";
  if (auto m = first_error({check_range("latency_s", latency_s, 0.0, 0.5, "must be in [0, 0.5] s"),
                            check_range("forward_rate_hz", forward_rate_hz, 1.0, 1000.0,
                                        "must be in [1, 1000] Hz")});
      !m.empty())
    return m;
  return filter.validate();
}

}  // namespace flatflight::offboard
