// The controller section: its field list (config_fields.h), the controller types' names and the
// rules between its keys (an output the type or the attitude loop cannot fly, the PID tuning
// rule before explicit gains).

#include <fmt/format.h>
#include <fmt/ranges.h>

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

namespace {
// The disturbance estimate lives in the LQR controllers (flatness' factory builds them all).
bool estimates_disturbance(ControllerType t) {
  return controller_kind(t).make == controller_kind(ControllerType::kFlatness).make;
}
// The configuration asks body rates (or torque) of a law that gives none.
bool output_beyond_law(const ControllerConfig& c, ControllerType t) {
  return c.lqr.output != CommandMode::kAttitudeYawRate && !controller_kind(t).attitude_modes;
}
// The configuration enables a disturbance estimate the controller does not have.
bool estimate_beyond_law(const ControllerConfig& c, ControllerType t) {
  return c.lqr.disturbance.enabled && !estimates_disturbance(t);
}
}  // namespace

std::vector<std::string> fallback_overrides(const ControllerConfig& c, ControllerType t) {
  std::vector<std::string> o;
  if (output_beyond_law(c, t)) o.push_back("controller.output=attitude_yaw_rate");
  if (estimate_beyond_law(c, t)) o.push_back("controller.disturbance.enabled=false");
  return o;
}

std::string controller_interfaces_text(const ControllerConfig& c,
                                       const std::vector<ControllerType>& types) {
  std::vector<std::string> as_asked, attitude, no_estimate;
  for (ControllerType t : types) {
    const std::string name = controller_kind(t).name;
    (output_beyond_law(c, t) ? attitude : as_asked).push_back(name);
    if (estimate_beyond_law(c, t)) no_estimate.push_back(name);
  }
  std::string out = fmt::format("  interface: controller.output = {}", to_string(c.lqr.output));
  if (!as_asked.empty()) out += fmt::format(", flown by {}", fmt::join(as_asked, ", "));
  const auto fly = [](const std::vector<std::string>& v) {
    return v.size() == 1 ? "flies" : "fly";
  };
  if (!attitude.empty())
    out += fmt::format(
        "; {} {} attitude and yaw rate instead: their laws give no body rates or torque",
        fmt::join(attitude, ", "), fly(attitude));
  if (!no_estimate.empty())
    out +=
        fmt::format("; {} {} without the disturbance estimate (only the LQR controllers have one)",
                    fmt::join(no_estimate, ", "), fly(no_estimate));
  return out + "\n";
}

std::string controller_gains_text(const ControllerConfig& c,
                                  const std::vector<ControllerType>& types) {
  std::vector<std::string> lqr, pid;
  for (ControllerType t : types)
    (estimates_disturbance(t) ? lqr : pid).push_back(controller_kind(t).name);
  std::vector<std::string> gains;
  if (!lqr.empty())
    gains.push_back(fmt::format(
        "{}: the LQR of controller.q_* ({})", fmt::join(lqr, ", "),
        c.weights_bandwidth_radps > 0.0
            ? fmt::format("scaled to {:.3g} rad/s by controller.weights_bandwidth_radps",
                          c.weights_bandwidth_radps)
            : std::string("as listed")));
  if (!pid.empty()) {
    const PidParams& g = c.pid;
    const PidParams d;
    const bool default_pid =
        g.kp == d.kp && g.ki == d.ki && g.kd == d.kd && g.k_heading == d.k_heading;
    const auto vec = [](const Vec3& v) {
      return fmt::format("[{:.4g}, {:.4g}, {:.4g}]", v.x(), v.y(), v.z());
    };
    gains.push_back(
        fmt::format("{}: kp {}, ki {}, kd {}, k_heading {} ({})", fmt::join(pid, ", "), vec(g.kp),
                    vec(g.ki), vec(g.kd), g.k_heading,
                    default_pid ? "the default tuning, 2.5 rad/s, made for the paper's hexacopter: "
                                  "controller.pid.bandwidth_radps retunes them for another vehicle"
                                : "as configured"));
  }
  return fmt::format("  gains: {}\n", fmt::join(gains, "; "));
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
  if (output_beyond_law(c, c.type)) {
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
  if (estimate_beyond_law(c, c.type))
    fail(s.key("disturbance.enabled"), "true",
         "only the LQR controllers (flatness, lqr_no_ff, small_angle) estimate the disturbance; "
         "controller.type = " +
             std::string(controller_kind(c.type).name) + " does not");
  check(c.lqr.validate(), "controller.");
  check(c.pid.validate(), "controller.pid.");
  return latency_auto;
}

}  // namespace flatflight::io
