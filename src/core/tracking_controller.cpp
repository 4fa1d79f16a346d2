#include "flatflight/core/tracking_controller.h"

#include <algorithm>
#include <cmath>

#include "flatflight/core/command_limits.h"
#include "flatflight/core/control_model.h"
#include "flatflight/core/rotation.h"

namespace flatflight {

Eigen::MatrixXd lqr_state_weight(const ControllerParams& p) {
  Eigen::VectorXd q(11);
  q << p.q_position, p.q_velocity, p.q_heading, p.q_position_integral, p.q_heading_integral;
  return q.asDiagonal();
}

Eigen::MatrixXd lqr_input_weight(const ControllerParams& p) {
  Eigen::VectorXd r(4);
  r << p.r_acceleration, p.r_yaw_rate;
  return r.asDiagonal();
}

LqrResult design_tracking_lqr(const ControllerParams& p) {
  const AugmentedModel m =
      augment_with_integrator(paper_control_model(), integrated_states_selector());
  return linear_quadratic_regulator(m.A_bar, m.B_bar, lqr_state_weight(p), lqr_input_weight(p));
}

TrackingController::TrackingController(const VehicleParams& vehicle, const ControllerParams& params,
                                       const Trajectory& trajectory)
    : vehicle_(vehicle), params_(params), trajectory_(trajectory) {
  vehicle_.check();
  params_.check();
  design_ = design_tracking_lqr(params_);
  K1_ = design_.K.leftCols(7);
  K2_ = design_.K.rightCols(4);
  integral_limit_ << params_.integrator_limit_position, params_.integrator_limit_heading;
  reset();
}

void TrackingController::reset() {
  integral_.setZero();
  memory_.reset(AttitudeCommand{vehicle_.mass_kg * vehicle_.gravity_mps2, 0.0, 0.0, 0.0});
}

ControlOutput TrackingController::step(double t_s, const ControlState& x) {
  if (!StepMemory::valid(t_s, x)) return memory_.held();
  ControlOutput out;
  const FlatOutput y = trajectory_.sample(t_s);
  const double g = vehicle_.gravity_mps2;
  StepMemory::track(y, x, out);  // x_r of eq. (13) and x~ = x - x_r
  const double dt = memory_.advance(t_s);
  // Conditional integration: the position integrators stop while the previous thrust
  // acceleration was clamped, the heading integrator while the yaw rate was.
  Vec4 De = Vec4::Zero();
  if (memory_.integrating()) De.head<3>() = out.error.head<3>();
  if (memory_.integrating_heading()) De(3) = out.error(6);
  integral_ = (integral_ + De * dt).cwiseMax(-integral_limit_).cwiseMin(integral_limit_);

  // Feed-forward u_r (eqs. 27-28) and its tilt rates for the yaw-rate command (eq. 23).
  double ff_pitch_rate = 0.0;
  if (params_.feed_forward) {
    FlatOutput y_ff = params_.tilt_lead_s > 0.0 ? trajectory_.sample(t_s + params_.tilt_lead_s) : y;
    if (params_.thrust_lead_s != params_.tilt_lead_s)
      y_ff.a_ned_mps2.z() = trajectory_.sample(t_s + params_.thrust_lead_s).a_ned_mps2.z();
    out.u_ref = reference_input(y_ff, g);
    ThrustAttitude ref_att =
        thrust_attitude_from_acceleration(out.u_ref.head<3>(), y_ff.psi_rad, vehicle_.mass_kg);
    if (ref_att.status == MapStatus::kOk && !params_.drag_compensation_b_per_s.isZero()) {
      const Mat3 R = rotation_ib({ref_att.roll_rad, ref_att.pitch_rad, y_ff.psi_rad});
      out.u_ref.head<3>() +=
          R * params_.drag_compensation_b_per_s.cwiseProduct(R.transpose() * y_ff.v_ned_mps);
      ref_att =
          thrust_attitude_from_acceleration(out.u_ref.head<3>(), y_ff.psi_rad, vehicle_.mass_kg);
    }
    const Vec3 u_r = out.u_ref.head<3>();
    if (ref_att.status == MapStatus::kOk) {
      ff_pitch_rate =
          tilt_rates(u_r, y_ff.j_ned_mps3, y_ff.psi_rad, y_ff.psi_rate_radps).pitch_rate_radps;
    } else {
      out.flags |= kReferenceSingular;
    }
  } else {
    out.u_ref << 0.0, 0.0, -g, 0.0;
  }

  // Eq. (36): u~ = -K1 x~ - K2 integral(D x~); u = u_r + u~.
  out.u = out.u_ref - K1_ * out.error - K2_ * integral_;
  const LimitedAcceleration lim = limit_thrust_acceleration(out.u.head<3>(), vehicle_);
  out.u.head<3>() = lim.u_p_mps2;
  out.flags |= lim.flags;

  if (params_.inverse_map == ControllerParams::InverseMap::kSmallAngleZeroYaw) {
    // Cowling-style small-angle map, heading assumed zero: the baseline the paper improves on.
    // Its own clamps set the same flags as the exact map's, so the integrators freeze alike.
    const auto clamp_flag = [&out](double v, double lo, double hi, std::uint32_t flag) {
      if (v < lo || v > hi) out.flags |= flag;
      return std::clamp(v, lo, hi);
    };
    const double tilt = vehicle_.max_tilt_rad;
    out.command.thrust_N = clamp_flag(-vehicle_.mass_kg * out.u(2), vehicle_.min_thrust_N,
                                      vehicle_.max_thrust_N, kThrustSaturated);
    out.command.roll_rad = clamp_flag(out.u(1) / g, -tilt, tilt, kTiltSaturated);
    out.command.pitch_rad = clamp_flag(-out.u(0) / g, -tilt, tilt, kTiltSaturated);
    out.command.yaw_rate_radps = limit_yaw_rate(out.u(3), vehicle_, out.flags);
    memory_.finish(out);
    return out;
  }
  out.command = attitude_command(lim.u_p_mps2, x(6), out.u(3), ff_pitch_rate, vehicle_,
                                 memory_.last_command(), out.flags);
  memory_.finish(out);
  return out;
}

}  // namespace flatflight
