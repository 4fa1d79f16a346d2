#include "flatflight/core/tracking_controller.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "flatflight/core/command_limits.h"
#include "flatflight/core/control_model.h"
#include "flatflight/core/full_flatness_map.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/tilt_prioritized_attitude.h"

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

const LqrResult& TrackingLqrCache::design(const ControllerParams& p) {
  const Eigen::VectorXd q = lqr_state_weight(p).diagonal(), r = lqr_input_weight(p).diagonal();
  std::vector<double> key(q.data(), q.data() + q.size());
  key.insert(key.end(), r.data(), r.data() + r.size());
  // Bit for bit (-0 is not 0); a NaN weight is refused by the design, so never stored.
  reused_ = key.size() == key_.size() &&
            std::memcmp(key.data(), key_.data(), key.size() * sizeof(double)) == 0;
  if (reused_) return result_;
  result_ = design_tracking_lqr(p);  // a throw leaves the stored key and design as they were
  key_ = std::move(key);
  return result_;
}

TrackingController::TrackingController(const VehicleParams& vehicle, const ControllerParams& params,
                                       const Trajectory& trajectory, TrackingLqrCache* lqr)
    : vehicle_(vehicle), params_(params), trajectory_(trajectory), observer_(params.disturbance) {
  vehicle_.check();
  params_.check();
  design_ = lqr ? lqr->design(params_) : design_tracking_lqr(params_);
  K1_ = design_.K.leftCols(7);
  K2_ = design_.K.rightCols(4);
  integral_limit_ << params_.integrator_limit_position, params_.integrator_limit_heading;
  reset();
}

void TrackingController::reset() {
  integral_.setZero();
  thrust_scale_ = 1.0;
  observer_.reset();
  memory_.reset(Command{vehicle_.mass_kg * vehicle_.gravity_mps2, 0.0, 0.0, 0.0});
}

ControlOutput TrackingController::step(double t_s, const ControlState& x) {
  return run(t_s, x, nullptr);
}

ControlOutput TrackingController::step_with_attitude(double t_s, const ControlState& x,
                                                     const EulerAngles& attitude) {
  if (!(std::isfinite(attitude.roll_rad) && std::isfinite(attitude.pitch_rad) &&
        std::isfinite(attitude.yaw_rad)))
    return memory_.held();
  return run(t_s, x, &attitude);
}

Vec3 TrackingController::rotor_drag(const Mat3& R, const Vec3& v) const {
  return R * params_.drag_compensation_b_per_s.cwiseProduct(R.transpose() * v);
}

Vec3 TrackingController::quadratic_drag(const Vec3& v) const {
  return params_.drag_compensation_quadratic_per_m * v.norm() * v;
}

Vec3 TrackingController::drag_acceleration(const FlatOutput& y) const {
  const Vec3& v = y.v_ned_mps;
  const Vec3 d = quadratic_drag(v);
  if (params_.drag_compensation_b_per_s.isZero()) return d;
  // The rotor drag depends on the attitude it tilts: two fixed-point steps from the drag-free
  // attitude (the second changes the result by the square of the first's tilt change).
  const Vec3 u = y.a_ned_mps2 - vehicle_.gravity_mps2 * Vec3::UnitZ() + d;
  Vec3 rotor = Vec3::Zero();
  for (int i = 0; i < 2; ++i) {
    const ThrustAttitude att =
        thrust_attitude_from_acceleration(u + rotor, y.psi_rad, vehicle_.mass_kg);
    if (att.status != MapStatus::kOk) break;
    const Mat3 R = rotation_ib({att.roll_rad, att.pitch_rad, y.psi_rad});
    rotor = rotor_drag(R, v);
  }
  return d + rotor;
}

FlatOutput TrackingController::with_drag(double t_s, FlatOutput y) const {
  if (params_.drag_compensation_b_per_s.isZero() &&
      params_.drag_compensation_quadratic_per_m == 0.0)
    return y;
  // Five-point central differences over +-2h; h = 10 ms is far below the time scale of any
  // feasible reference and far above the rounding of the samples.
  constexpr double h = 0.01;
  const Vec3 d0 = drag_acceleration(y);
  const Vec3 dm1 = drag_acceleration(trajectory_.sample(t_s - h));
  const Vec3 dp1 = drag_acceleration(trajectory_.sample(t_s + h));
  const Vec3 dm2 = drag_acceleration(trajectory_.sample(t_s - 2.0 * h));
  const Vec3 dp2 = drag_acceleration(trajectory_.sample(t_s + 2.0 * h));
  y.a_ned_mps2 += d0;
  y.j_ned_mps3 += (dm2 - 8.0 * dm1 + 8.0 * dp1 - dp2) / (12.0 * h);
  y.s_ned_mps4 += (-dm2 + 16.0 * dm1 - 30.0 * d0 + 16.0 * dp1 - dp2) / (12.0 * h * h);
  return y;
}

FlatOutput TrackingController::against_disturbance(FlatOutput y, double ahead_s) const {
  if (!params_.disturbance.enabled) return y;
  // The thrust flies a = a_r - d, and its jerk and snap those of d's quadratic.
  const double ahead = params_.disturbance.lead_s + ahead_s;
  const DisturbanceEstimate& d = observer_.estimate();
  y.a_ned_mps2 -= observer_.predicted(ahead);
  y.j_ned_mps3 -= d.rate_ned_mps3 + ahead * d.rate2_ned_mps4;
  y.s_ned_mps4 -= d.rate2_ned_mps4;
  return y;
}

void TrackingController::observe(double dt_s, const ControlState& x, const EulerAngles* attitude) {
  if (!params_.disturbance.enabled) return;
  const Command& last = memory_.last_command();
  // The thrust axis: measured when the attitude is given, else the one last commanded (at the
  // measured heading in the paper's interface, whose command carries no heading).
  Mat3 R;
  if (attitude != nullptr)
    R = rotation_ib(*attitude);
  else if (params_.output == CommandMode::kAttitudeYawRate)
    R = rotation_ib({last.roll_rad, last.pitch_rad, x(6)});
  else
    R = last.q_ib.toRotationMatrix();
  // The drag the feed-forward was told of, at the measured state, is known: the observer
  // estimates what is left beyond it.
  const Vec3 v = x.segment<3>(3);
  observer_.update(dt_s, last.thrust_N, R, v, vehicle_.mass_kg, vehicle_.gravity_mps2,
                   !memory_.integrating(), -(rotor_drag(R, v) + quadratic_drag(v)));
}

Command TrackingController::full_command(double t_s, const Vec3& u_p, const FlatOutput& y_ff,
                                         const EulerAngles* attitude, std::uint32_t& flags) const {
  const ThrustAttitude att = thrust_attitude_from_acceleration(u_p, y_ff.psi_rad, vehicle_.mass_kg);
  if (att.status != MapStatus::kOk) {
    flags |= kFreeFallCommand;
    Command c = memory_.last_command();
    c.thrust_N = vehicle_.min_thrust_N;
    c.omega_b_radps.setZero();
    c.torque_b_Nm.setZero();
    return c;
  }
  const double m = vehicle_.mass_kg, g = vehicle_.gravity_mps2;
  const FullFeedForward ff = full_feed_forward(y_ff, m, g, vehicle_.inertia_b_kgm2);
  // What passes through the motors (thrust, torque) is taken thrust_lead_s ahead.
  const double t_motor = t_s + params_.thrust_lead_s;
  const FullFeedForward ff_motor =
      params_.thrust_lead_s > 0.0
          ? full_feed_forward(against_disturbance(with_drag(t_motor, trajectory_.sample(t_motor)),
                                                  params_.thrust_lead_s),
                              m, g, vehicle_.inertia_b_kgm2)
          : ff;
  const bool use_ff =
      params_.feed_forward && ff.status == MapStatus::kOk && ff_motor.status == MapStatus::kOk;
  Command c;
  c.mode = params_.output;
  const double thrust_lead_N = use_ff ? ff_motor.thrust_N - ff.thrust_N : 0.0;
  const double thrust_N = att.thrust_N + thrust_lead_N;
  c.thrust_N = std::clamp(thrust_N, vehicle_.min_thrust_N, vehicle_.max_thrust_N);
  if (c.thrust_N != thrust_N) flags |= kThrustSaturated;  // the lead asked for more or less
  c.roll_rad = att.roll_rad;
  c.pitch_rad = att.pitch_rad;
  c.q_ib = Eigen::Quaterniond(rotation_ib({att.roll_rad, att.pitch_rad, y_ff.psi_rad}));
  Vec3 w = Vec3::Zero();
  if (use_ff) {
    w = ff.omega_b_radps;
    c.torque_b_Nm = ff_motor.torque_b_Nm;
  }
  if (params_.output == CommandMode::kRates) {
    c.torque_b_Nm.setZero();  // the CTBR interface carries no torque
    if (use_ff && params_.rates_lead_s > 0.0) {
      // The angular acceleration of the torque feed-forward (at the motors' lead), J^-1 (tau -
      // w x J w), through a rate loop of gain 1 / rates_lead_s: the same torque.
      const Mat3& J = vehicle_.inertia_b_kgm2;
      const Vec3& w_m = ff_motor.omega_b_radps;
      const Vec3 alpha = J.ldlt().solve(ff_motor.torque_b_Nm - w_m.cross(J * w_m));
      w += params_.rates_lead_s * alpha;
    }
    if (attitude != nullptr) {
      const Eigen::Quaterniond q(rotation_ib(*attitude));
      w = tilt_prioritized_rate_setpoint(q, c.q_ib, params_.rates_tilt_gain_per_s,
                                         params_.rates_yaw_gain_per_s) +
          desired_to_current_body(q, c.q_ib, w);
    }
  }
  const double w_max = vehicle_.max_body_rate_radps;
  if (std::abs(w.x()) > w_max || std::abs(w.y()) > w_max) flags |= kBodyRateSaturated;
  w.head<2>() = w.head<2>().cwiseMax(-w_max).cwiseMin(w_max);
  w.z() = limit_yaw_rate(w.z(), vehicle_, flags);
  c.omega_b_radps = w;
  c.yaw_rate_radps = w.z();
  return c;
}

ControlOutput TrackingController::run(double t_s, const ControlState& x,
                                      const EulerAngles* attitude) {
  if (!StepMemory::valid(t_s, x)) return memory_.held();
  ControlOutput out;
  const FlatOutput y = trajectory_.sample(t_s);
  const double g = vehicle_.gravity_mps2;
  StepMemory::track(y, x, out);  // x_r of eq. (13) and x~ = x - x_r
  const double dt = memory_.advance(t_s, out.flags);
  observe(dt, x, attitude);
  // Conditional integration: the position integrators stop while the previous thrust
  // acceleration was clamped, the heading integrator while the yaw rate was.
  Vec4 De = Vec4::Zero();
  if (memory_.integrating()) De.head<3>() = out.error.head<3>();
  if (memory_.integrating_heading()) De(3) = out.error(6);
  integral_ = (integral_ + De * dt).cwiseMax(-integral_limit_).cwiseMin(integral_limit_);

  // Feed-forward u_r (eqs. 27-28) and its tilt rates for the yaw-rate command (eq. 23).
  double ff_pitch_rate = 0.0;
  FlatOutput y_ff = y;
  if (params_.feed_forward) {
    if (params_.tilt_lead_s > 0.0) y_ff = trajectory_.sample(t_s + params_.tilt_lead_s);
    if (params_.output == CommandMode::kAttitudeYawRate &&
        params_.thrust_lead_s != params_.tilt_lead_s)
      y_ff.a_ned_mps2.z() = trajectory_.sample(t_s + params_.thrust_lead_s).a_ned_mps2.z();
    y_ff = against_disturbance(with_drag(t_s + params_.tilt_lead_s, y_ff), params_.tilt_lead_s);
    out.u_ref = reference_input(y_ff, g);
    const Vec3 u_r = out.u_ref.head<3>();
    if (thrust_attitude_status(u_r, y_ff.psi_rad) == MapStatus::kOk) {
      ff_pitch_rate =
          tilt_rates(u_r, y_ff.j_ned_mps3, y_ff.psi_rad, y_ff.psi_rate_radps).pitch_rate_radps;
    } else {
      out.flags |= kReferenceSingular;
    }
  } else {
    out.u_ref << 0.0, 0.0, -g, 0.0;
    if (params_.disturbance.enabled)
      out.u_ref.head<3>() -= observer_.predicted(params_.disturbance.lead_s);
  }

  // Eq. (36): u~ = -K1 x~ - K2 integral(D x~); u = u_r + u~.
  out.u = out.u_ref - K1_ * out.error - K2_ * integral_;
  if (params_.thrust_adaptation_gain > 0.0) {
    // Thrust-scale adaptation (gradient law): with a = eta theta u + g e3 and theta* = 1/eta,
    // the error accelerates along -(1 - eta theta) u_r; s = e_v + lambda e_p projected on u_r
    // tells the sign. theta stays in [0.5, 2] and freezes with the integrators.
    const Vec3 u_r = out.u_ref.head<3>();
    const double u2 = u_r.squaredNorm();
    if (memory_.integrating() && u2 > 1e-6) {
      const Vec3 s = out.error.segment<3>(3) + kThrustAdaptationLambda_per_s * out.error.head<3>();
      thrust_scale_ -= params_.thrust_adaptation_gain * s.dot(u_r) / u2 * dt;
      thrust_scale_ = std::clamp(thrust_scale_, 0.5, 2.0);
    }
    out.u.head<3>() *= thrust_scale_;
  }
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
  if (params_.output == CommandMode::kAttitudeYawRate) {
    out.command = attitude_command(lim.u_p_mps2, x(6), out.u(3), ff_pitch_rate, vehicle_,
                                   memory_.last_command(), out.flags);
  } else {
    out.command = full_command(t_s, lim.u_p_mps2, y_ff, attitude, out.flags);
  }
  memory_.finish(out);
  return out;
}

}  // namespace flatflight
