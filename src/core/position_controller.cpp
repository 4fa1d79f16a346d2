#include "flatflight/core/position_controller.h"

#include <algorithm>

#include "flatflight/core/rotation.h"

namespace flatflight {

void StepMemory::reset(const Command& hold) {
  has_prev_ = false;
  prev_saturated_ = false;
  prev_heading_saturated_ = false;
  actuator_saturated_ = false;
  last_command_ = hold;
}

ControlOutput StepMemory::held() const {
  ControlOutput out;
  out.command = last_command_;
  out.flags = kInvalidMeasurement;
  return out;
}

void StepMemory::track(const FlatOutput& y, const ControlState& x, ControlOutput& out) {
  out.x_ref = reference_state(y);
  out.error = x - out.x_ref;
  out.error(6) = wrap_angle(out.error(6));
}

double StepMemory::advance(double t_s, std::uint32_t& flags) {
  if (actuator_saturated_) flags |= kActuatorSaturated;
  const double dt = has_prev_ ? std::max(0.0, t_s - t_prev_s_) : 0.0;
  t_prev_s_ = t_s;
  has_prev_ = true;
  return dt;
}

void StepMemory::finish(const ControlOutput& out) {
  prev_saturated_ = out.saturated();
  prev_heading_saturated_ = out.heading_saturated();
  last_command_ = out.command;
}

}  // namespace flatflight
