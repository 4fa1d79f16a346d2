#pragma once
// Baseline: the position part of the geometric tracking controller on SE(3) of Lee, Leok and
// McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)", CDC 2010, in the NED
// frame it is written in (e3 points down, thrust along -b3):
//
//   A   = -kx e_x - kv e_v - ki integral(e_x) - m g e3 + m x_d''   (e_x = x - x_d, e_v = v - v_d)
//   f   = -A . R e3               thrust projected on the *measured* body axis b3 = R e3
//   b3d = -A / ||A||, b2d = (b3d x b1d) / ||b3d x b1d||, R_d = [b2d x b3d, b2d, b3d]
//
// with b1d = (cos psi_d, sin psi_d, 0) the desired heading direction. The integral term is the
// extension of Goodarzi, Lee and Lee (2013); gains are mass-normalised (kx/m, kv/m, ki/m) and
// taken from PidParams so that `se3` and `pid_ff` share a tuning. Lee's SO(3) moment controller
// is replaced by the vehicle's on-board attitude loop: the controller sends R_d as roll and
// pitch and a yaw rate r = psi_d' + k_heading wrap(yaw(R_d) - psi) through eq. (23).

#include "flatflight/core/pid_controller.h"
#include "flatflight/core/position_controller.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

class Se3PositionController final : public PositionController {
 public:
  /// Validates (ConfigError). The trajectory must outlive the controller.
  Se3PositionController(const VehicleParams& vehicle, const PidParams& gains,
                        const Trajectory& trajectory);
  /// Without a measured attitude the thrust is not projected (f = ||A||).
  ControlOutput step(double t_s, const ControlState& x) override;
  ControlOutput step_with_attitude(double t_s, const ControlState& x,
                                   const EulerAngles& attitude) override;
  void reset() override;
  void report_actuator_saturation(bool s) override { memory_.set_actuator_saturated(s); }

 private:
  ControlOutput run(double t_s, const ControlState& x, const EulerAngles* attitude);
  VehicleParams vehicle_;
  PidParams gains_;
  const Trajectory& trajectory_;
  Vec3 integral_ = Vec3::Zero();
  StepMemory memory_;
};

}  // namespace flatflight
