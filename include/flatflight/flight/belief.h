#pragma once
// What a controller knows of the vehicle it flies, kept apart from what the vehicle is.
//
// A configuration's `vehicle` describes the vehicle. In a simulation it is also the truth the
// plant flies, and the scenario's `mismatch` says how far the controller's belief is off it
// (sim::VehicleModel::controller_view). A real vehicle has no scenario: its belief is the
// description itself. The two are different functions returning one type, so a flight set up
// for a real vehicle (offboard) cannot pick up a simulation's mismatch by accident, and the
// planner, which needs a belief, is told which one.

#include "flatflight/core/vehicle_params.h"
#include "flatflight/io/config.h"

namespace flatflight::flight {

/// The vehicle as the controller and the planner believe it.
struct Belief {
  VehicleParams vehicle;
};

/// A simulated flight: the described vehicle with the scenario's mismatch applied (what the
/// controller of `flatflight fly`, `compare` and campaigns believes).
Belief simulated_belief(const io::Config& c);

/// A real vehicle (`flatflight offboard`): the described vehicle as it is; the scenario and
/// environment sections are not read.
Belief real_vehicle_belief(const io::Config& c);

}  // namespace flatflight::flight
