#include "flatflight/core/pid_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "flatflight/core/command_limits.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/rotation.h"

namespace flatflight {

std::string PidParams::validate() const {
  struct Item {
    const char* name;
    const Vec3* v;
  };
  const Item items[] = {
      {"kp", &kp}, {"ki", &ki}, {"kd", &kd}, {"integrator_limit", &integrator_limit}};
  for (const auto& item : items)
    for (int i = 0; i < 3; ++i)
      if (!(std::isfinite((*item.v)(i)) && (*item.v)(i) >= 0.0)) {
        std::ostringstream s;
        s << item.name << "[" << i << "] = " << (*item.v)(i) << " is not allowed: must be >= 0";
        return s.str();
      }
  if (!(std::isfinite(k_heading) && k_heading > 0.0)) {
    std::ostringstream s;
    s << "k_heading = " << k_heading << " is not allowed: must be > 0";
    return s.str();
  }
  return {};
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
  has_prev_ = false;
  prev_saturated_ = false;
  last_command_ = AttitudeCommand{vehicle_.mass_kg * vehicle_.gravity_mps2, 0.0, 0.0, 0.0};
}

ControlOutput PidPositionController::step(double t_s, const ControlState& x) {
  ControlOutput out;
  const FlatOutput y = trajectory_.sample(t_s);
  out.x_ref << y.p_ned_m, y.v_ned_mps, y.psi_rad;
  out.error = x - out.x_ref;
  out.error(6) = wrap_angle(out.error(6));
  const double dt = has_prev_ ? std::max(0.0, t_s - t_prev_s_) : 0.0;
  t_prev_s_ = t_s;
  has_prev_ = true;
  const Vec3 e_p = -out.error.head<3>();
  const Vec3 e_v = -out.error.segment<3>(3);
  if (!prev_saturated_)
    integral_ = (integral_ + e_p * dt)
                    .cwiseMax(-params_.integrator_limit)
                    .cwiseMin(params_.integrator_limit);
  out.u_ref << 0.0, 0.0, -vehicle_.gravity_mps2, 0.0;
  const Vec3 u_p = out.u_ref.head<3>() + params_.kp.cwiseProduct(e_p) +
                   params_.ki.cwiseProduct(integral_) + params_.kd.cwiseProduct(e_v);
  const LimitedAcceleration lim = limit_thrust_acceleration(u_p, vehicle_);
  out.flags |= lim.flags;
  out.u << lim.u_p_mps2, -params_.k_heading * out.error(6);
  const ThrustAttitude att =
      thrust_attitude_from_acceleration(lim.u_p_mps2, x(6), vehicle_.mass_kg);
  if (att.status != MapStatus::kOk) {
    out.flags |= kFreeFallCommand;
    out.command = last_command_;
    out.command.thrust_N = vehicle_.min_thrust_N;
  } else {
    out.command.thrust_N = std::clamp(att.thrust_N, vehicle_.min_thrust_N, vehicle_.max_thrust_N);
    out.command.roll_rad = att.roll_rad;
    out.command.pitch_rad = att.pitch_rad;
    out.command.yaw_rate_radps =
        std::clamp(out.u(3), -vehicle_.max_yaw_rate_radps, vehicle_.max_yaw_rate_radps);
  }
  prev_saturated_ = out.saturated();
  last_command_ = out.command;
  return out;
}

}  // namespace flatflight
