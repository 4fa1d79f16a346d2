#pragma once
// Baselines: a PID position controller with gravity compensation, without (`pid`) or with
// (`pid_ff`) the trajectory's acceleration and heading-rate feed-forward. Both track the
// reference position and velocity (the derivative term acts on v_r - v).

#include <string>

#include "flatflight/core/position_controller.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

/// u_p = a_ff - (0, 0, g) + kp (p_r - p) + ki integral(p_r - p) + kd (v_r - v);
/// u_psi = psi'_ff + k_heading wrap(psi_r - psi); a_ff = p_r'' and psi'_ff = psi_r' with
/// feed-forward, 0 without.
///
/// Tuning rule (`tuned`): per axis the closed loop of the double integrator,
/// s^3 + kd s^2 + kp s + ki, has a triple pole at -w: kp = 3 w^2, kd = 3 w, ki = w^3, and the
/// integrator clamp gives the integral term an authority of a_i: limit = a_i / ki. The
/// defaults are w = 2.5 rad/s (pid's best rms error of w = 2, 2.5, 3, 3.5, 4, 5 rad/s in
/// scenario `paper`; from 3 rad/s on the commands saturate in most steps) and a_i = 3 m/s^2
/// (scenario `paper`'s 10% thrust deficit needs about 1 m/s^2).
struct PidParams {
  Vec3 kp = Vec3::Constant(18.75);                ///< [1/s^2]
  Vec3 ki = Vec3::Constant(15.625);               ///< [1/s^3]
  Vec3 kd = Vec3::Constant(7.5);                  ///< [1/s]
  double k_heading = 3.0;                         ///< [1/s]
  Vec3 integrator_limit = Vec3::Constant(0.192);  ///< [m s], 3 m/s^2 / ki
  bool feed_forward = false;  ///< add the reference acceleration and heading rate (pid_ff)
  static constexpr double kDefaultBandwidth_radps = 2.5;
  static constexpr double kDefaultIntegratorAuthority_mps2 = 3.0;
  /// The tuning rule above for bandwidth w [rad/s] and integrator authority a_i [m/s^2];
  /// k_heading and feed_forward keep their defaults.
  static PidParams tuned(double w_radps, double integrator_authority_mps2);
  std::string validate() const;
  void check() const;
};

class PidPositionController final : public PositionController {
 public:
  PidPositionController(const VehicleParams& vehicle, const PidParams& params,
                        const Trajectory& trajectory);
  ControlOutput step(double t_s, const ControlState& x) override;
  void reset() override;
  void report_actuator_saturation(bool s) override { memory_.set_actuator_saturated(s); }

 private:
  VehicleParams vehicle_;
  PidParams params_;
  const Trajectory& trajectory_;
  Vec3 integral_ = Vec3::Zero();
  StepMemory memory_;
};

}  // namespace flatflight
