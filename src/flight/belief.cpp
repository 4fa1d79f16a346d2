#include "flatflight/flight/belief.h"

namespace flatflight::flight {

Belief simulated_belief(const io::Config& c) {
  return {c.vehicle.controller_view(c.scenario.mismatch)};
}

Belief real_vehicle_belief(const io::Config& c) { return {c.vehicle.controller_view({})}; }

}  // namespace flatflight::flight
