#include "flatflight/io/benchmark_suite.h"

#include "flatflight/core/errors.h"

namespace flatflight::io {
namespace {

struct Entry {
  const char* label;
  const char* type;
  const char* output;
  const char* tuning;  ///< extra override, or nullptr
};
// The flatness controller in each interface, then the baselines (attitude_yaw_rate only). The
// PID family is re-tuned for the racer by its own rule: each takes the bandwidth of
// 2, 2.5, ..., 5 rad/s with the smallest sum of the four rms errors of this suite and no
// divergence (pid_ff 4, pid 3.5; se3 2.5, the only one at which it flies the figure eight).
constexpr Entry kControllers[] = {
    {"flatness attitude_rates", "flatness", "attitude_rates", nullptr},
    {"flatness rates", "flatness", "rates", nullptr},
    {"flatness attitude_yaw_rate", "flatness", "attitude_yaw_rate", nullptr},
    {"pid_ff", "pid_ff", "attitude_yaw_rate", "controller.pid.bandwidth_radps=4"},
    {"se3", "se3", "attitude_yaw_rate", "controller.pid.bandwidth_radps=2.5"},
    {"pid", "pid", "attitude_yaw_rate", "controller.pid.bandwidth_radps=3.5"},
    {"lqr_no_ff", "lqr_no_ff", "attitude_yaw_rate", nullptr},
};

// The racer's motor time constant (20 ms) plus half of the 10 ms command period: what lies
// between a command and the force it asks for.
constexpr const char* kVehicle[] = {"vehicle.preset=racer_5in", "vehicle.attitude.type=quaternion",
                                    "controller.thrust_lead_s=0.025",
                                    "controller.rates_tilt_gain_per_s=15"};
// Scenario fast, as the racer's user would know it: rotor drag 0.15 / 0.15 / 0.05 N/(m/s) over
// 0.8 kg, airframe drag rho C_d A / (2 m) = 1.225 * 0.01 / 1.6, the 20 ms latency.
constexpr const char* kFastKnown[] = {"controller.latency_compensation_s=0.02"};
constexpr const char* kFastFlatnessKnown[] = {
    "controller.drag_compensation_b_per_s=[0.1875, 0.1875, 0.0625]",
    "controller.drag_compensation_quadratic_per_m=0.00765625",
    "controller.thrust_adaptation_gain=10"};

}  // namespace

std::vector<SuiteFlight> benchmark_suite(const std::string& name) {
  if (name != "aggressive")
    throw ConfigError("--suite = '" + name + "' is not allowed: use aggressive");
  const std::vector<std::pair<const char*, std::vector<std::string>>> paths = {
      {"figure eight 5 m at 11.2 m/s",
       {"trajectory.type=figure_eight", "trajectory.alpha_m=5", "trajectory.beta_m=5",
        "trajectory.gamma_m=0", "trajectory.lap_s=6.2832"}},
      {"circle 5 m at 10 m/s",
       {"trajectory.type=circle", "trajectory.radius_m=5", "trajectory.period_s=3.1416"}},
  };
  std::vector<SuiteFlight> flights;
  for (const auto& [path, path_overrides] : paths) {
    for (const char* scenario : {"ideal", "fast"}) {
      for (const Entry& e : kControllers) {
        SuiteFlight f{path, scenario, e.label, {}};
        f.overrides.assign(std::begin(kVehicle), std::end(kVehicle));
        f.overrides.insert(f.overrides.end(), path_overrides.begin(), path_overrides.end());
        f.overrides.push_back(std::string("scenario=") + scenario);
        f.overrides.push_back(std::string("controller.type=") + e.type);
        f.overrides.push_back(std::string("controller.output=") + e.output);
        if (e.tuning != nullptr) f.overrides.push_back(e.tuning);
        if (std::string(scenario) == "fast") {
          f.overrides.insert(f.overrides.end(), std::begin(kFastKnown), std::end(kFastKnown));
          if (std::string(e.type) == "flatness")
            f.overrides.insert(f.overrides.end(), std::begin(kFastFlatnessKnown),
                               std::end(kFastFlatnessKnown));
        }
        flights.push_back(std::move(f));
      }
    }
  }
  return flights;
}

}  // namespace flatflight::io
