#include "flatflight/core/pid_controller.h"

#include <algorithm>
#include <cmath>

#include "flatflight/core/command_limits.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/validation.h"

namespace flatflight {

std::string PidParams::validate() const {
  return first_error({check_nonnegative("kp", kp), check_nonnegative("ki", ki),
                      check_nonnegative("kd", kd), check_positive("k_heading", k_heading),
                      check_nonnegative("integrator_limit", integrator_limit)});
}

PidParams PidParams::tuned(double w, double authority) {
  PidParams p;
  p.kp = Vec3::Constant(3.0 * w * w);
  p.kd = Vec3::Constant(3.0 * w);
  p.ki = Vec3::Constant(w * w * w);
  p.integrator_limit = Vec3::Constant(authority / (w * w * w));
  return p;
}

void PidParams::check() const {
  if (auto m = validate(); !m.empty()) throw ConfigError("controller.pid: " + m);
}

PidPositionController::PidPositionController(const VehicleParams& vehicle, const PidParams& params,
                                             const Trajectory& trajectory)
    : vehicle_(vehicle), params_(params), trajectory_(trajectory) {
  vehicle_.check();
  params_.check();
  reset();
}

void PidPositionController::reset() {
  integral_.setZero();
  memory_.reset(Command{vehicle_.mass_kg * vehicle_.gravity_mps2, 0.0, 0.0, 0.0});
}

ControlOutput PidPositionController::step(double t_s, const ControlState& x) {
  if (!StepMemory::valid(t_s, x)) return memory_.held();
  ControlOutput out;
  const FlatOutput y = trajectory_.sample(t_s);
  StepMemory::track(y, x, out);
  const double dt = memory_.advance(t_s, out.flags);
  const Vec3 e_p = -out.error.head<3>();
  const Vec3 e_v = -out.error.segment<3>(3);
  if (memory_.integrating())
    integral_ = (integral_ + e_p * dt)
                    .cwiseMax(-params_.integrator_limit)
                    .cwiseMin(params_.integrator_limit);
  if (params_.feed_forward)
    out.u_ref = reference_input(y, vehicle_.gravity_mps2);
  else
    out.u_ref << 0.0, 0.0, -vehicle_.gravity_mps2, 0.0;
  const Vec3 u_p = out.u_ref.head<3>() + params_.kp.cwiseProduct(e_p) +
                   params_.ki.cwiseProduct(integral_) + params_.kd.cwiseProduct(e_v);
  const LimitedAcceleration lim = limit_thrust_acceleration(u_p, vehicle_);
  out.flags |= lim.flags;
  out.u << lim.u_p_mps2, out.u_ref(3) - params_.k_heading * out.error(6);
  out.command = attitude_command(lim.u_p_mps2, x(6), out.u(3), 0.0, vehicle_,
                                 memory_.last_command(), out.flags);
  memory_.finish(out);
  return out;
}

}  // namespace flatflight
