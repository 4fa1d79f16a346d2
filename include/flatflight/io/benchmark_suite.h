#pragma once
// Named benchmark suites: the files config/suites/NAME.yaml (compiled in), each a table of
// flights, every flight a list of configuration overrides on top of the user's configuration
// (so `--set simulation.seed=2` reaches them all).
//
// `aggressive` (the fast-flight benchmark): the racer_5in preset with the quaternion attitude
// loop, on (a) a flat figure eight alpha = beta = 5 m, lap 2 pi s (peak 11.2 m/s, 2.07 g) and
// (b) a circle of radius 5 m at 10 m/s (period pi s, 2.04 g); in scenario `ideal` and `fast`
// (rotor and airframe drag, 1 m/s wind with 0.3 m/s gusts, motion-capture noise and 20 ms
// latency, 5% mass and thrust mismatch); flown by the flatness controller in its three command
// modes and by the baselines through the paper's interface. In scenario `fast` every
// controller is told the latency, and the flatness controller also the drag coefficients and
// given its thrust-scale adaptation: what a user who measured the vehicle would configure.

#include <string>
#include <vector>

namespace flatflight::io {

struct SuiteFlight {
  std::string trajectory;  ///< label of the path (no commas: it is a CSV field)
  std::string scenario;    ///< ideal or fast
  std::string controller;  ///< label: controller type and command mode
  std::vector<std::string> overrides;
};

/// The flights of the named suite; ConfigError naming the allowed names for another name.
std::vector<SuiteFlight> benchmark_suite(const std::string& name);

}  // namespace flatflight::io
