#include "flatflight/offboard/telemetry.h"

#include <algorithm>

#include "flatflight/bridge/mavlink_messages.h"

namespace flatflight::offboard {
namespace {

Eigen::Quaterniond quaternion(const std::array<float, 4>& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

// A finite attitude far enough from the zero quaternion to normalise, and finite rates.
bool attitude_usable(const VehicleState& v) {
  return v.q_ib.coeffs().allFinite() && v.q_ib.norm() > 0.5 && v.omega_b_radps.allFinite();
}

}  // namespace

StampOrder::Verdict StampOrder::take(double stamp_s, double now_s) {
  if (has_last_) {
    if (!(stamp_s > last_stamp_s_)) return Verdict::kStale;
    if (stamp_s - last_stamp_s_ > std::max(0.0, now_s - last_wall_s_) + kMaxClockLead_s)
      return Verdict::kJumped;
  }
  has_last_ = true;
  last_stamp_s_ = stamp_s;
  last_wall_s_ = now_s;
  return Verdict::kTaken;
}

std::optional<VehicleState> TelemetryDecoder::push(const bridge::MavlinkFrame& f, double now_s) {
  using namespace bridge;
  std::optional<VehicleState> s;
  const bool odometry = source_ == StateSource::kOdometry;
  if (!odometry && f.message_id == Odometry::kId) return std::nullopt;
  if (odometry &&
      (f.message_id == AttitudeQuaternion::kId || f.message_id == LocalPositionNed::kId))
    return std::nullopt;
  if (auto m = unpack<Odometry>(f)) {
    VehicleState v;
    v.time_s = static_cast<double>(m->time_usec) * 1e-6;
    v.q_ib = quaternion(m->q);
    Vec3 vel(m->vx_mps, m->vy_mps, m->vz_mps);
    if (m->frame_id != 1 || (m->child_frame_id != 12 && m->child_frame_id != 1)) {
      ++rejected_;
      return std::nullopt;
    }
    if (m->child_frame_id == 12) vel = v.q_ib.normalized() * vel;
    v.x << m->x_m, m->y_m, m->z_m, vel, 0.0;
    v.omega_b_radps << m->rollspeed_radps, m->pitchspeed_radps, m->yawspeed_radps;
    s = v;
  } else if (auto a = unpack<AttitudeQuaternion>(f)) {
    VehicleState v;
    v.time_s = a->time_boot_ms * 1e-3;
    v.q_ib = quaternion(a->q);
    v.omega_b_radps << a->rollspeed_radps, a->pitchspeed_radps, a->yawspeed_radps;
    if (attitude_usable(v))
      attitude_ = v;
    else
      ++rejected_;
    return std::nullopt;
  } else if (auto p = unpack<LocalPositionNed>(f)) {
    if (!attitude_) return std::nullopt;
    VehicleState v = *attitude_;
    v.time_s = p->time_boot_ms * 1e-3;
    v.x << p->x_m, p->y_m, p->z_m, p->vx_mps, p->vy_mps, p->vz_mps, 0.0;
    s = v;
  } else {
    return std::nullopt;
  }
  if (!(s->x.allFinite() && attitude_usable(*s))) {
    ++rejected_;
    return std::nullopt;
  }
  switch (order_.take(s->time_s, now_s)) {
    case StampOrder::Verdict::kStale:
      ++stale_;
      return std::nullopt;
    case StampOrder::Verdict::kJumped:
      ++clock_jumps_;
      return std::nullopt;
    case StampOrder::Verdict::kTaken:
      break;
  }
  s->q_ib.normalize();
  s->attitude = euler_from_rotation(s->q_ib.toRotationMatrix());
  s->x(6) = s->attitude.yaw_rad;
  return s;
}

}  // namespace flatflight::offboard
