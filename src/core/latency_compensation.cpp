#include "flatflight/core/latency_compensation.h"

#include <cmath>
#include <string>

#include "flatflight/core/errors.h"
#include "flatflight/core/full_flatness_map.h"
#include "flatflight/core/rotation.h"

namespace flatflight {

LatencyCompensatedController::LatencyCompensatedController(
    std::unique_ptr<PositionController> inner, const Trajectory& reference, double latency_s,
    double gravity_mps2)
    : inner_(std::move(inner)),
      reference_(reference),
      latency_s_(latency_s),
      gravity_mps2_(gravity_mps2) {
  if (!(latency_s >= 0.0 && latency_s <= 1.0))
    throw ConfigError("controller.latency_compensation_s = " + std::to_string(latency_s) +
                      " is not allowed: must be in [0, 1] s");
}

ControlState LatencyCompensatedController::predicted(const ControlState& x, const FlatOutput& now,
                                                     const FlatOutput& then) {
  ControlState shift = reference_state(now) - reference_state(then);
  shift(6) = wrap_angle(shift(6));  // the heading turned by less than half a turn in L
  return x + shift;
}

ControlOutput LatencyCompensatedController::step(double t_s, const ControlState& x) {
  if (latency_s_ == 0.0 || !StepMemory::valid(t_s, x)) return inner_->step(t_s, x);
  return inner_->step(t_s,
                      predicted(x, reference_.sample(t_s), reference_.sample(t_s - latency_s_)));
}

ControlOutput LatencyCompensatedController::step_with_attitude(double t_s, const ControlState& x,
                                                               const EulerAngles& attitude) {
  if (latency_s_ == 0.0 || !StepMemory::valid(t_s, x))
    return inner_->step_with_attitude(t_s, x, attitude);
  const FlatOutput y_now = reference_.sample(t_s);
  const FlatOutput y_then = reference_.sample(t_s - latency_s_);
  // The attitude turns by the reference's body-frame rotation over the latency:
  // R_pred = R_meas R_r(t - L)^T R_r(t), the reference attitudes of the full flatness map.
  const ReferenceAttitude now = reference_attitude(y_now, gravity_mps2_);
  const ReferenceAttitude then = reference_attitude(y_then, gravity_mps2_);
  EulerAngles a = attitude;
  if (now.status == MapStatus::kOk && then.status == MapStatus::kOk &&
      std::isfinite(attitude.roll_rad) && std::isfinite(attitude.pitch_rad) &&
      std::isfinite(attitude.yaw_rad))
    a = euler_from_rotation(rotation_ib(attitude) * then.R_ib.transpose() * now.R_ib);
  return inner_->step_with_attitude(t_s, predicted(x, y_now, y_then), a);
}

}  // namespace flatflight
