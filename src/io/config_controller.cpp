// The controller section: its field list (config_fields.h), the controller types' names and the
// rules between its keys (an output the type or the attitude loop cannot fly, the PID tuning
// rule before explicit gains).

#include "config_sections.h"
#include "config_visitors.h"
#include "flatflight/sim/attitude_controller.h"

namespace flatflight::io {

const std::vector<ControllerType>& controller_types() {
  static const std::vector<ControllerType> compared = [] {
    std::vector<ControllerType> v;
    for (const ControllerKind& k : controller_kinds())
      if (k.compared) v.push_back(k.type);
    return v;
  }();
  return compared;
}

std::optional<ControllerType> parse_controller_type(const std::string& s) {
  return parse_enum<ControllerType>(s);
}

void ControllerConfig::select(ControllerType t) {
  type = t;
  controller_kind(t).configure(lqr, pid);
}

bool parse_controller(Section s, ControllerConfig& c, const sim::VehicleModel& v) {
  // The tuning rule first: explicit gains override what it sets.
  Section pid = s.sub("pid");
  if (pid.has("bandwidth_radps")) {
    double w = PidParams::kDefaultBandwidth_radps;
    pid.number("bandwidth_radps", w);
    if (!(w > 0.0 && w <= 100.0))
      fail(pid.key("bandwidth_radps"), scalar_text(pid.raw("bandwidth_radps")),
           "must be in (0, 100] rad/s");
    c.pid = PidParams::tuned(w, PidParams::kDefaultIntegratorAuthority_mps2);
  }
  bool latency_auto = true;
  const char* weights[] = {"q_position", "q_velocity", "q_heading", "q_position_integral",
                           "q_heading_integral"};
  bool absent[5];
  for (int i = 0; i < 5; ++i) absent[i] = !s.has(weights[i]);
  FieldReader r(s);
  visit_fields(r, c, latency_auto);
  s.finish();
  if (c.weights_bandwidth_auto)
    c.weights_bandwidth_radps = ControllerParams::kDefaultWeightsBandwidth_radps *
                                v.attitude.bandwidth_radps /
                                ControllerParams::kPaperAttitudeBandwidth_radps;
  if (!(c.weights_bandwidth_radps >= 0.0 && c.weights_bandwidth_radps <= 50.0))
    fail(s.key("weights_bandwidth_radps"), std::to_string(c.weights_bandwidth_radps),
         "must be in [0, 50] rad/s (0: the q_* weights as listed), or auto");
  if (c.weights_bandwidth_radps > 0.0)
    c.lqr.scale_weights_to_bandwidth(c.weights_bandwidth_radps, absent);
  const std::string output = to_string(c.lqr.output);
  if (c.lqr.output != CommandMode::kAttitudeYawRate && !controller_kind(c.type).attitude_modes) {
    std::string flying;
    for (const ControllerKind& k : controller_kinds())
      if (k.attitude_modes) flying += std::string(flying.empty() ? "" : " or ") + k.name;
    fail(s.key("output"), output,
         "only controller.type = " + flying + " flies it; the others send attitude_yaw_rate");
  }
  if (!v.attitude.accepts(c.lqr.output))
    fail(s.key("output"), output,
         std::string("vehicle.attitude.type = ") + sim::to_string(v.attitude.type) +
             " accepts only attitude_yaw_rate; set vehicle.attitude.type = quaternion");
  if (!(c.latency_compensation_s >= 0.0 && c.latency_compensation_s <= 1.0))
    fail(s.key("latency_compensation_s"), std::to_string(c.latency_compensation_s),
         "must be in [0, 1] s (0: none)");
  c.select(c.type);
  if (c.disturbance_bandwidth_auto)
    c.lqr.disturbance.bandwidth_radps =
        kDisturbanceBandwidthOfAttitudeLoop * v.attitude.bandwidth_radps;
  if (c.disturbance_lag_auto) c.lqr.disturbance.thrust_lag_s = v.airframe.motor_tau_s;
  if (c.rates_lead_auto) {
    const sim::AttitudeGains gains = sim::design_attitude_gains(v.attitude, v.airframe.motor_tau_s);
    if (gains.ok) c.lqr.rates_lead_s = v.airframe.motor_tau_s + 1.0 / gains.k_rate;
  }
  if (c.lqr.disturbance.enabled &&
      controller_kind(c.type).make != controller_kind(ControllerType::kFlatness).make)
    fail(s.key("disturbance.enabled"), "true",
         "only the LQR controllers (flatness, lqr_no_ff, small_angle) estimate the disturbance; "
         "controller.type = " +
             std::string(controller_kind(c.type).name) + " does not");
  check(c.lqr.validate(), "controller.");
  check(c.pid.validate(), "controller.pid.");
  return latency_auto;
}

}  // namespace flatflight::io
