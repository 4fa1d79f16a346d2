#pragma once
// Baseline: a cascaded-style PID position controller with gravity compensation and no
// trajectory feed-forward (the decoupled PID approach the paper's authors used before).

#include <string>

#include "flatflight/core/position_controller.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

/// u_p = (0, 0, -g) + kp (p_r - p) + ki integral(p_r - p) + kd (v_r - v);
/// r = k_heading wrap(psi_r - psi). Defaults: per-axis natural frequency 2 rad/s, damping 0.75.
struct PidParams {
  Vec3 kp = Vec3(4.0, 4.0, 4.0);                ///< [1/s^2]
  Vec3 ki = Vec3(1.0, 1.0, 1.0);                ///< [1/s^3]
  Vec3 kd = Vec3(3.0, 3.0, 3.0);                ///< [1/s]
  double k_heading = 3.0;                       ///< [1/s]
  Vec3 integrator_limit = Vec3(0.5, 0.5, 0.5);  ///< [m s]
  std::string validate() const;
  void check() const;
};

class PidPositionController final : public PositionController {
 public:
  PidPositionController(const VehicleParams& vehicle, const PidParams& params,
                        const Trajectory& trajectory);
  ControlOutput step(double t_s, const ControlState& x) override;
  void reset() override;

 private:
  VehicleParams vehicle_;
  PidParams params_;
  const Trajectory& trajectory_;
  Vec3 integral_ = Vec3::Zero();
  StepMemory memory_;
};

}  // namespace flatflight
