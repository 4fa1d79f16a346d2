#pragma once
// Named vehicles (`vehicle.preset`): the files config/vehicles/NAME.yaml, each a `vehicle`
// section in the configuration's own schema (its airframe, arm length, rotor constants,
// limits and attitude loop), compiled into the library so that a preset never depends on where
// the program runs. A configuration's other vehicle keys change the preset.

#include <string>

#include "flatflight/sim/simulator.h"

namespace flatflight::io {

/// The named vehicle, read from its file with the configuration's rules (config_vehicle.cpp);
/// ConfigError naming the allowed presets for an unknown name.
sim::VehicleModel vehicle_preset(const std::string& name);
/// "hexa_paper, racer_5in, crazyflie, hummingbird, px4_sih": the files, in the order CMake lists
/// them.
std::string vehicle_preset_names();

}  // namespace flatflight::io
