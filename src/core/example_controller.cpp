#include "flatflight/core/example_controller.h"

#include "flatflight/core/command_limits.h"

namespace flatflight {

ExamplePdController::ExamplePdController(const VehicleParams& vehicle, const PidParams& gains,
                                         const Trajectory& trajectory)
    : vehicle_(vehicle), gains_(gains), trajectory_(trajectory) {
  vehicle_.check();
  gains_.check();
  reset();
}

void ExamplePdController::reset() {
  memory_.reset(Command{vehicle_.mass_kg * vehicle_.gravity_mps2, 0.0, 0.0, 0.0});
}

ControlOutput ExamplePdController::step(double t_s, const ControlState& x) {
  // A non-finite time or state holds the last command (the contract of every controller).
  if (!StepMemory::valid(t_s, x)) return memory_.held();
  ControlOutput out;
  const FlatOutput y = trajectory_.sample(t_s);
  StepMemory::track(y, x, out);  // x_ref and the error x - x_ref
  memory_.advance(t_s, out.flags);
  // The law: u_p = a_r + g e_z + kp (p_r - p) + kd (v_r - v), psi' = psi_r' - k_psi e_psi.
  out.u_ref = reference_input(y, vehicle_.gravity_mps2);
  const Vec3 u_p = out.u_ref.head<3>() - gains_.kp.cwiseProduct(out.error.head<3>()) -
                   gains_.kd.cwiseProduct(out.error.segment<3>(3));
  // Thrust and tilt limits, then the exact inverse map to thrust, roll, pitch and yaw rate.
  const LimitedAcceleration lim = limit_thrust_acceleration(u_p, vehicle_);
  out.flags |= lim.flags;
  out.u << lim.u_p_mps2, out.u_ref(3) - gains_.k_heading * out.error(6);
  out.command = attitude_command(lim.u_p_mps2, x(6), out.u(3), 0.0, vehicle_,
                                 memory_.last_command(), out.flags);
  memory_.finish(out);
  return out;
}

}  // namespace flatflight
