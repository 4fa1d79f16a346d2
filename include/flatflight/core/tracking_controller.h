#pragma once
// The paper's Fig. 3 as one object: trajectory -> flatness feed-forward (x_r, u_r) -> LQR with
// integral action on x~ = x - x_r (eq. 36) -> limits -> inverse maps f_p^-1, f_psi^-1 (eqs.
// 18-23) -> nu = (T, phi, theta, r) for the on-board attitude controller.

#include <Eigen/Core>

#include "flatflight/core/controller_params.h"
#include "flatflight/core/lqr.h"
#include "flatflight/core/position_controller.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

/// Builds Q_z and R of eq. (35) from the diagonal weights (11 x 11 and 4 x 4).
Eigen::MatrixXd lqr_state_weight(const ControllerParams& p);
Eigen::MatrixXd lqr_input_weight(const ControllerParams& p);

/// Designs the 11-state LQR of eqs. (32)-(35) for the paper's model. Throws LqrError.
LqrResult design_tracking_lqr(const ControllerParams& p);

class TrackingController final : public PositionController {
 public:
  /// Validates the parameters (ConfigError) and designs the gain (LqrError). The trajectory
  /// must outlive the controller.
  TrackingController(const VehicleParams& vehicle, const ControllerParams& params,
                     const Trajectory& trajectory);

  ControlOutput step(double t_s, const ControlState& x) override;
  void reset() override;

  const LqrResult& design() const { return design_; }
  /// Integrated errors (pn, pe, pd [m s], psi [rad s]).
  const Vec4& integrator() const { return integral_; }

 private:
  VehicleParams vehicle_;
  ControllerParams params_;
  const Trajectory& trajectory_;
  LqrResult design_;
  Eigen::Matrix<double, 4, 7> K1_;  ///< gain on x~
  Eigen::Matrix<double, 4, 4> K2_;  ///< gain on the integral of D x~
  Vec4 integral_ = Vec4::Zero();
  Vec4 integral_limit_;
  StepMemory memory_;
};

}  // namespace flatflight
