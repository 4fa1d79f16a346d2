#pragma once
// The paper's Fig. 3 as one object: trajectory -> flatness feed-forward (x_r, u_r) -> LQR with
// integral action on x~ = x - x_r (eq. 36) -> limits -> inverse maps f_p^-1, f_psi^-1 (eqs.
// 18-23) -> nu = (T, phi, theta, r) for the on-board attitude controller.
//
// Beyond the paper (ControllerParams::output): the attitude_rates mode sends the attitude of
// the commanded thrust direction at the reference heading with the reference's body rates and
// torque (full_flatness_map.h) as feed-forward; the rates mode closes that attitude itself
// with the tilt-prioritised law and sends body rates. In both, the vehicle's attitude loop (or
// the controller's) holds the heading, so the LQR's heading channel goes unused.

#include <Eigen/Core>
#include <vector>

#include "flatflight/core/controller_params.h"
#include "flatflight/core/disturbance_observer.h"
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

/// The last design_tracking_lqr result, given again while the weights (the diagonals of Q_z and
/// R) stay the same bit for bit: the design depends on nothing else, and a campaign's flights
/// vary the vehicle, not the weights. One per thread (not synchronised).
class TrackingLqrCache {
 public:
  /// design_tracking_lqr(p), computed or reused. Throws LqrError as it does.
  const LqrResult& design(const ControllerParams& p);
  /// Whether the last design() reused the stored result.
  bool reused() const { return reused_; }

 private:
  std::vector<double> key_;
  LqrResult result_;
  bool reused_ = false;
};

class TrackingController final : public PositionController {
 public:
  /// Validates the parameters (ConfigError) and designs the gain (LqrError), through `lqr` when
  /// given. The trajectory must outlive the controller.
  TrackingController(const VehicleParams& vehicle, const ControllerParams& params,
                     const Trajectory& trajectory, TrackingLqrCache* lqr = nullptr);

  /// In rates mode without the measured attitude, the body-rate setpoint is the feed-forward
  /// alone (no attitude feedback): use step_with_attitude there.
  ControlOutput step(double t_s, const ControlState& x) override;
  ControlOutput step_with_attitude(double t_s, const ControlState& x,
                                   const EulerAngles& attitude) override;
  void reset() override;
  void report_actuator_saturation(bool s) override { memory_.set_actuator_saturated(s); }

  const LqrResult& design() const { return design_; }
  /// Integrated errors (pn, pe, pd [m s], psi [rad s]).
  const Vec4& integrator() const { return integral_; }
  /// The thrust-scale estimate theta (1 without adaptation).
  double thrust_scale() const { return thrust_scale_; }
  /// The external-acceleration estimate (zero with controller.disturbance off).
  const DisturbanceEstimate& disturbance() const { return observer_.estimate(); }

 private:
  ControlOutput run(double t_s, const ControlState& x, const EulerAngles* attitude);
  /// The attitude_rates and rates commands from the limited thrust acceleration u_p.
  Command full_command(double t_s, const Vec3& u_p_mps2, const FlatOutput& y_ff,
                       const EulerAngles* attitude, std::uint32_t& flags) const;
  /// The told drag's two parts at attitude R and velocity v [m/s^2]: R d R^T v and k |v| v.
  Vec3 rotor_drag(const Mat3& R, const Vec3& v) const;
  Vec3 quadratic_drag(const Vec3& v) const;
  /// The mass-normalised drag the thrust must cancel on the reference y [m/s^2]: rotor drag
  /// R d R^T v (R the drag-free attitude, to first order) plus the quadratic k |v| v.
  Vec3 drag_acceleration(const FlatOutput& y) const;
  /// y (the reference at t_s) with the drag added to its acceleration and, by central
  /// differences, to its jerk and snap: the flat output the thrust has to fly. y itself when
  /// no drag compensation is configured.
  FlatOutput with_drag(double t_s, FlatOutput y) const;
  /// y, the reference ahead_s ahead of now, with the estimated disturbance there (taken
  /// disturbance.lead_s further) out of its acceleration and jerk; y itself with the
  /// estimation off.
  FlatOutput against_disturbance(FlatOutput y, double ahead_s) const;
  /// Feeds the observer the step: the last command's thrust along the measured (or last
  /// commanded) body axis, and the measured velocity.
  void observe(double dt_s, const ControlState& x, const EulerAngles* attitude);
  VehicleParams vehicle_;
  ControllerParams params_;
  const Trajectory& trajectory_;
  LqrResult design_;
  Eigen::Matrix<double, 4, 7> K1_;  ///< gain on x~
  Eigen::Matrix<double, 4, 4> K2_;  ///< gain on the integral of D x~
  Vec4 integral_ = Vec4::Zero();
  DisturbanceObserver observer_;
  double thrust_scale_ = 1.0;  ///< theta, the estimated believed-to-true thrust ratio
  static constexpr double kThrustAdaptationLambda_per_s = 1.0;
  Vec4 integral_limit_;
  StepMemory memory_;
};

}  // namespace flatflight
