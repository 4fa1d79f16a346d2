#pragma once
// A scenario: which departures from the ideal model are switched on, and how large they are.

#include <string>

#include "flatflight/sim/environment.h"
#include "flatflight/sim/motion_capture.h"

namespace flatflight::sim {

/// The controller's (and firmware's) beliefs differ from the plant by these fractions:
/// believed = true * (1 + fraction).
struct ModelMismatchParams {
  double mass_fraction = 0.0;  ///< controller's mass vs the plant's [-]
  double kf_fraction = 0.0;    ///< mixer's thrust constant vs the plant's [-]
  std::string validate() const;
};

struct ScenarioParams {
  std::string name = "ideal";
  DragParams drag;  ///< drag.enabled switches either aerodynamics on
  AeroModel aero = AeroModel::kLinear;
  RotorAeroParams rotor_aero;  ///< aero = rotor: its coefficients
  WindParams wind;
  MotionCaptureParams motion_capture;
  ModelMismatchParams mismatch;
  std::string validate() const;
};

/// "ideal": every departure off (perfect state, no drag, no wind, exact model).
/// "paper": an indoor motion-capture lab as in the paper's Sec. VI:
///   drag on (rotor drag 0.3 N/(m/s) horizontal, 0.1 vertical; CdA 0.05 m^2);
///   air moving from rotor recirculation: 0.1 m/s mean, 0.15 m/s gusts with 2 s correlation;
///   motion capture 0.5 mm / 1 cm/s / 0.3 deg noise and 20 ms latency;
///   mass 5% heavier than the controller believes, thrust constant 5% lower than the mixer
///   believes (battery sag and prop wear).
/// "fast": a 5-inch racer outdoors (the aggressive suite's): paper's but the linear drag 0.15 /
///   0.15 / 0.05 N/(m/s) and CdA 0.01 m^2, wind 1 m/s mean with 0.3 m/s gusts.
/// "unknown": fast's air and sensors on a vehicle the controller does not know: the rotor
///   aerodynamics (RotorAeroParams' defaults) in place of the linear drag, and the vehicle 10%
///   heavier than believed (the thrust constant 5% below, as in paper).
/// Throws ConfigError for any other name.
ScenarioParams scenario_preset(const std::string& name);

}  // namespace flatflight::sim
