#include "flatflight/core/se3_controller.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "flatflight/core/command_limits.h"
#include "flatflight/core/rotation.h"

namespace flatflight {

Se3PositionController::Se3PositionController(const VehicleParams& vehicle, const PidParams& gains,
                                             const Trajectory& trajectory)
    : vehicle_(vehicle), gains_(gains), trajectory_(trajectory) {
  vehicle_.check();
  gains_.check();
  reset();
}

void Se3PositionController::reset() {
  integral_.setZero();
  memory_.reset(Command{vehicle_.mass_kg * vehicle_.gravity_mps2, 0.0, 0.0, 0.0});
}

ControlOutput Se3PositionController::step(double t_s, const ControlState& x) {
  return run(t_s, x, nullptr);
}

ControlOutput Se3PositionController::step_with_attitude(double t_s, const ControlState& x,
                                                        const EulerAngles& attitude) {
  const bool finite = std::isfinite(attitude.roll_rad) && std::isfinite(attitude.pitch_rad) &&
                      std::isfinite(attitude.yaw_rad);
  if (!finite) return memory_.held();
  return run(t_s, x, &attitude);
}

ControlOutput Se3PositionController::run(double t_s, const ControlState& x,
                                         const EulerAngles* attitude) {
  if (!StepMemory::valid(t_s, x)) return memory_.held();
  ControlOutput out;
  const FlatOutput y = trajectory_.sample(t_s);
  StepMemory::track(y, x, out);
  const double dt = memory_.advance(t_s, out.flags);
  const Vec3 e_x = out.error.head<3>();
  const Vec3 e_v = out.error.segment<3>(3);
  if (memory_.integrating())
    integral_ =
        (integral_ + e_x * dt).cwiseMax(-gains_.integrator_limit).cwiseMin(gains_.integrator_limit);
  const double g = vehicle_.gravity_mps2;
  out.u_ref = reference_input(y, g);
  // A / m: the desired thrust acceleration, NED (u_p of the paper's notation).
  const Vec3 a_des = out.u_ref.head<3>() - gains_.kp.cwiseProduct(e_x) -
                     gains_.kd.cwiseProduct(e_v) - gains_.ki.cwiseProduct(integral_);
  const LimitedAcceleration lim = limit_thrust_acceleration(a_des, vehicle_);
  out.flags |= lim.flags;
  const Vec3 A = lim.u_p_mps2;
  if (A.norm() < kFreeFallAccel_mps2) {
    out.flags |= kFreeFallCommand;
    out.command = memory_.last_command();
    out.command.thrust_N = vehicle_.min_thrust_N;
    memory_.finish(out);
    return out;
  }
  const Vec3 b3d = -A.normalized();
  const Vec3 b1d(std::cos(y.psi_rad), std::sin(y.psi_rad), 0.0);
  Vec3 b2d = b3d.cross(b1d);
  if (b2d.norm() < 1e-6) {  // b1d along the thrust axis: heading undefined, keep the last one
    out.flags |= kReferenceSingular;
    b2d = b3d.cross(Vec3(std::cos(x(6)), std::sin(x(6)), 0.0));
  }
  b2d.normalize();
  Mat3 Rd;
  Rd.col(0) = b2d.cross(b3d);
  Rd.col(1) = b2d;
  Rd.col(2) = b3d;
  const EulerAngles ed = euler_from_rotation(Rd);
  // f = -A . R e3 on the measured body axis; ||A|| when the attitude is not measured.
  double accel = A.norm();
  if (attitude) accel = std::max(0.0, -A.dot(rotation_ib(*attitude).col(2)));
  out.command.thrust_N =
      std::clamp(vehicle_.mass_kg * accel, vehicle_.min_thrust_N, vehicle_.max_thrust_N);
  out.command.roll_rad = ed.roll_rad;
  out.command.pitch_rad = ed.pitch_rad;
  const double u_psi = y.psi_rate_radps + gains_.k_heading * wrap_angle(ed.yaw_rad - x(6));
  out.u << A, u_psi;
  out.command.yaw_rate_radps =
      limit_yaw_rate(yaw_rate_command(u_psi, ed.roll_rad, ed.pitch_rad, 0.0), vehicle_, out.flags);
  memory_.finish(out);
  return out;
}

}  // namespace flatflight
