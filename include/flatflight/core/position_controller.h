#pragma once
// Interface shared by the flatness tracking controller and the baselines: measured 7-state and
// time in, attitude-controller command out.

#include <cmath>
#include <cstdint>

#include "flatflight/core/flat_output.h"
#include "flatflight/core/flatness_map.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/types.h"

namespace flatflight {

/// Bit flags describing what happened in one controller step.
enum ControlFlags : std::uint32_t {
  kControlOk = 0,
  kThrustSaturated = 1u << 0,     ///< thrust clamped to [min_thrust_N, max_thrust_N]
  kTiltSaturated = 1u << 1,       ///< tilt clamped to max_tilt_rad
  kYawRateSaturated = 1u << 2,    ///< yaw rate clamped to max_yaw_rate_radps
  kFreeFallCommand = 1u << 3,     ///< the feedback asked for (near) zero thrust: attitude held
  kReferenceSingular = 1u << 4,   ///< the reference itself is singular (free fall or roll 90 deg)
  kInvalidMeasurement = 1u << 5,  ///< the measured state had NaN or Inf: last command held
  kBodyRateSaturated = 1u << 6,   ///< a body-rate command clamped to max_body_rate_radps
  kActuatorSaturated = 1u << 7    ///< the vehicle reported that its mixer could not deliver
};

struct ControlOutput {
  Command command;                            ///< sent to the on-board attitude controller
  ControlState x_ref = ControlState::Zero();  ///< reference state x_r
  ControlState error = ControlState::Zero();  ///< x - x_r, heading wrapped to (-pi, pi]
  ControlInput u_ref = ControlInput::Zero();  ///< feed-forward input u_r
  ControlInput u = ControlInput::Zero();      ///< total input after limits
  std::uint32_t flags = kControlOk;
  /// The thrust acceleration was clamped: the position integrators must not wind up.
  /// Every saturation counts: thrust, tilt, body rate, and the vehicle's mixer.
  bool saturated() const {
    return (flags &
            (kThrustSaturated | kTiltSaturated | kBodyRateSaturated | kActuatorSaturated)) != 0;
  }
  /// The yaw-rate command was clamped: the heading integrator must not wind up.
  bool heading_saturated() const { return (flags & kYawRateSaturated) != 0; }
};

/// What a position controller remembers between steps: the previous time (for dt), whether
/// the previous command saturated (the matching integrators freeze then: position on thrust or
/// tilt saturation, heading on yaw-rate saturation) and the last command (held on a non-finite
/// measurement).
class StepMemory {
 public:
  void reset(const Command& hold);
  /// False for a non-finite time or state; then `held()` is the step's output.
  static bool valid(double t_s, const ControlState& x) {
    return std::isfinite(t_s) && x.allFinite();
  }
  ControlOutput held() const;
  /// Fills out.x_ref from the flat output and out.error = x - x_ref, heading wrapped.
  static void track(const FlatOutput& y, const ControlState& x, ControlOutput& out);
  /// Time since the previous step [s] (0 on the first step or when time runs backwards); flags
  /// kActuatorSaturated when the vehicle reported it since.
  double advance(double t_s, std::uint32_t& flags);
  /// What the vehicle reported of its mixer (PositionController::report_actuator_saturation).
  void set_actuator_saturated(bool s) { actuator_saturated_ = s; }
  bool integrating() const { return !prev_saturated_ && !actuator_saturated_; }
  bool integrating_heading() const { return !prev_heading_saturated_; }
  const Command& last_command() const { return last_command_; }
  /// Records the step's output.
  void finish(const ControlOutput& out);

 private:
  double t_prev_s_ = 0.0;
  bool has_prev_ = false;
  bool prev_saturated_ = false;
  bool prev_heading_saturated_ = false;
  bool actuator_saturated_ = false;
  Command last_command_;
};

class PositionController {
 public:
  virtual ~PositionController() = default;
  /// One control step at time t_s [s] with the measured state x (heading may be wrapped or not).
  /// Never allocates and never returns NaN: a non-finite x or t_s holds the last command and
  /// sets kInvalidMeasurement.
  virtual ControlOutput step(double t_s, const ControlState& x) = 0;
  /// The same step for a controller that also uses the measured attitude (the SE(3)
  /// controller projects its thrust on the measured body axis); the others ignore it.
  virtual ControlOutput step_with_attitude(double t_s, const ControlState& x,
                                           const EulerAngles& /*attitude*/) {
    return step(t_s, x);
  }
  /// Clears integrators and the memory of the previous step.
  virtual void reset() = 0;
  /// The vehicle's report that its mixer could not deliver the last command in full (PX4's
  /// control-allocator status, the simulator's mixer): the next step freezes the integrators
  /// and flags kActuatorSaturated. Controllers without integrators ignore it.
  virtual void report_actuator_saturation(bool /*saturated*/) {}
};

}  // namespace flatflight
