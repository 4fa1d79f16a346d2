#pragma once
// The template for a new position controller (controller.type = pd_ff): a PD law on the
// position and velocity error with the reference acceleration and heading rate as
// feed-forward, through the exact inverse map. No integrator, so a constant disturbance leaves
// a constant error (a test shows it). It reads the PID family's kp, kd and k_heading.
//
// To add a controller, copy this header and example_controller.cpp, change the law in step(),
// add an enumerator to ControllerType and a row to controller_kinds()
// (controller_registry.cpp). Nothing else names controllers.

#include "flatflight/core/pid_controller.h"
#include "flatflight/core/position_controller.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

class ExamplePdController final : public PositionController {
 public:
  /// `gains`: kp, kd and k_heading are read; the rest is not used.
  ExamplePdController(const VehicleParams& vehicle, const PidParams& gains,
                      const Trajectory& trajectory);
  ControlOutput step(double t_s, const ControlState& x) override;
  void reset() override;
  void report_actuator_saturation(bool s) override { memory_.set_actuator_saturated(s); }

 private:
  VehicleParams vehicle_;
  PidParams gains_;
  const Trajectory& trajectory_;
  StepMemory memory_;
};

}  // namespace flatflight
