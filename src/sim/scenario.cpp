#include "flatflight/sim/scenario.h"

#include <cmath>

#include "flatflight/core/errors.h"
#include "flatflight/core/validation.h"

namespace flatflight::sim {

std::string ModelMismatchParams::validate() const {
  const char* rule = "must be in (-0.5, 0.5)";
  return first_error({check_range("mass_fraction", mass_fraction, -0.4999, 0.4999, rule),
                      check_range("kf_fraction", kf_fraction, -0.4999, 0.4999, rule)});
}

std::string ScenarioParams::validate() const {
  if (auto m = drag.validate(); !m.empty()) return "drag." + m;
  if (auto m = rotor_aero.validate(); !m.empty()) return "rotor_aero." + m;
  if (auto m = wind.validate(); !m.empty()) return "wind." + m;
  if (auto m = motion_capture.validate(); !m.empty()) return "motion_capture." + m;
  if (auto m = mismatch.validate(); !m.empty()) return "mismatch." + m;
  return {};
}

ScenarioParams scenario_preset(const std::string& name) {
  ScenarioParams s;
  s.name = name;
  if (name == "ideal") return s;
  if (name != "paper" && name != "fast" && name != "unknown")
    throw ConfigError("scenario = '" + name +
                      "' is not allowed: use 'paper', 'fast', 'unknown' or 'ideal'");
  s.drag.enabled = true;
  s.wind.enabled = true;
  s.wind.mean_ned_mps = Vec3(0.1, 0.0, 0.0);
  s.wind.gust_sigma_mps = 0.15;
  s.wind.gust_tau_s = 2.0;
  s.motion_capture.enabled = true;
  s.mismatch.mass_fraction = -0.05 / 1.05;  // plant 5% heavier than believed
  s.mismatch.kf_fraction = 0.05 / 0.95;     // plant constant 5% below the mixer's belief
  if (name == "fast" || name == "unknown") {
    // A 5-inch racer outdoors: its smaller rotors and frame drag less than the paper's
    // hexacopter, in a steady breeze with gusts.
    s.drag.rotor_drag_b_Nspm = Vec3(0.15, 0.15, 0.05);
    s.drag.body_cda_m2 = 0.01;
    s.wind.mean_ned_mps = Vec3(1.0, 0.0, 0.0);
    s.wind.gust_sigma_mps = 0.3;
  }
  if (name == "unknown") {
    s.aero = AeroModel::kRotor;
    s.mismatch.mass_fraction = -0.10 / 1.10;  // plant 10% heavier than believed
  }
  return s;
}

}  // namespace flatflight::sim
