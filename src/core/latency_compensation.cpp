#include "flatflight/core/latency_compensation.h"

#include <cmath>
#include <string>

#include "flatflight/core/errors.h"
#include "flatflight/core/rotation.h"

namespace flatflight {

LatencyCompensatedController::LatencyCompensatedController(
    std::unique_ptr<PositionController> inner, const Trajectory& reference, double latency_s)
    : inner_(std::move(inner)), reference_(reference), latency_s_(latency_s) {
  if (!(latency_s >= 0.0 && latency_s <= 1.0))
    throw ConfigError("controller.latency_compensation_s = " + std::to_string(latency_s) +
                      " is not allowed: must be in [0, 1] s");
}

ControlState LatencyCompensatedController::predicted(double t_s, const ControlState& x) const {
  if (latency_s_ == 0.0 || !StepMemory::valid(t_s, x)) return x;
  const ControlState now = reference_state(reference_.sample(t_s));
  const ControlState then = reference_state(reference_.sample(t_s - latency_s_));
  ControlState shift = now - then;
  shift(6) = wrap_angle(shift(6));  // the heading turned by less than half a turn in L
  return x + shift;
}

ControlOutput LatencyCompensatedController::step(double t_s, const ControlState& x) {
  return inner_->step(t_s, predicted(t_s, x));
}

ControlOutput LatencyCompensatedController::step_with_attitude(double t_s, const ControlState& x,
                                                               const EulerAngles& attitude) {
  return inner_->step_with_attitude(t_s, predicted(t_s, x), attitude);
}

}  // namespace flatflight
