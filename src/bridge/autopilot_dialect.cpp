#include "flatflight/bridge/autopilot_dialect.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "flatflight/core/assert.h"
#include "flatflight/core/rotation.h"

namespace flatflight::bridge {

namespace {
constexpr DialectTraits kDialects[] = {
    {Autopilot::kPx4,
     "px4",
     {kPx4MainModeOffboard, 0},
     {kPx4MainModeAuto, kPx4AutoSubModeLoiter},
     {kPx4MainModeAuto, kPx4AutoSubModeLand},
     true,
     false,
     true,
     true,
     false,
     true},
    {Autopilot::kArduPilot,
     "ardupilot",
     {kArduCopterModeGuided, 0},
     {kArduCopterModeLoiter, 0},
     {kArduCopterModeLand, 0},
     false,
     true,
     false,
     false,
     true,
     false},
};
}  // namespace

std::span<const DialectTraits> dialect_traits() { return kDialects; }

Payload vision_estimate(Autopilot a, const VisionSample& v) {
  if (dialect(a).vision_as_odometry) {
    Odometry o;
    o.time_usec = v.time_usec;
    o.x_m = static_cast<float>(v.p_ned_m.x());
    o.y_m = static_cast<float>(v.p_ned_m.y());
    o.z_m = static_cast<float>(v.p_ned_m.z());
    o.q = {static_cast<float>(v.q_ned_frd.w()), static_cast<float>(v.q_ned_frd.x()),
           static_cast<float>(v.q_ned_frd.y()), static_cast<float>(v.q_ned_frd.z())};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    o.vx_mps = o.vy_mps = o.vz_mps = nan;
    o.rollspeed_radps = o.pitchspeed_radps = o.yawspeed_radps = nan;
    o.frame_id = kFrameLocalNed;
    o.child_frame_id = kFrameBodyFrd;
    o.reset_counter = v.reset_counter;
    o.estimator_type = kEstimatorVision;
    o.quality = 100;
    o.position_variance_m2 = static_cast<float>(v.position_variance_m2);
    o.attitude_variance_rad2 = static_cast<float>(v.attitude_variance_rad2);
    return pack(o);
  }
  VisionPositionEstimate e;
  e.usec = v.time_usec;
  e.x_m = static_cast<float>(v.p_ned_m.x());
  e.y_m = static_cast<float>(v.p_ned_m.y());
  e.z_m = static_cast<float>(v.p_ned_m.z());
  const EulerAngles att = euler_from_rotation(v.q_ned_frd.toRotationMatrix());
  e.roll_rad = static_cast<float>(att.roll_rad);
  e.pitch_rad = static_cast<float>(att.pitch_rad);
  e.yaw_rad = static_cast<float>(att.yaw_rad);
  e.position_variance_m2 = static_cast<float>(v.position_variance_m2);
  e.attitude_variance_rad2 = static_cast<float>(v.attitude_variance_rad2);
  e.reset_counter = v.reset_counter;
  return pack(e);
}

const DialectTraits& dialect(Autopilot a) {
  const DialectTraits* d = find_row(kDialects, &DialectTraits::autopilot, a);
  FF_DEMAND(d != nullptr);  // every Autopilot has a row
  return *d;
}

std::span<const EnumName<Autopilot>> enum_names(Autopilot) {
  static const auto names =
      names_of_rows(kDialects, &DialectTraits::autopilot, &DialectTraits::name);
  return names;
}

const char* to_string(Autopilot a) { return enum_name(a); }

std::optional<Autopilot> parse_autopilot(const std::string& s) { return parse_enum<Autopilot>(s); }

double thrust_boost(Autopilot a, double cos_tilt) {
  if (!dialect(a).boosts_thrust_by_tilt) return 1.0;
  return std::clamp(10.0 * cos_tilt, 0.0, 1.0) / std::clamp(cos_tilt, 0.1, 1.0);
}

double heading_rate_from_yaw_rate(double r, double roll, double pitch) {
  const double c_tilt = std::cos(roll) * std::cos(pitch);
  return c_tilt > 0.1 ? r / c_tilt : r;
}

Setpoint attitude_setpoint(Autopilot a, const Command& c, double psi, double psi_rate,
                           const ThrustCurve& thrust, std::uint32_t time_boot_ms,
                           std::uint8_t target_system, std::uint8_t target_component) {
  Setpoint s;
  SetAttitudeTarget& m = s.message;
  m.time_boot_ms = time_boot_ms;
  m.target_system = target_system;
  m.target_component = target_component;
  const Throttle t = thrust.throttle(c.thrust_N);
  m.thrust = static_cast<float>(t.throttle);
  s.thrust_flags = t.flags;
  const bool angles_ok = std::isfinite(c.roll_rad) && std::isfinite(c.pitch_rad) &&
                         std::isfinite(psi) && std::isfinite(psi_rate) &&
                         c.q_ib.coeffs().allFinite() && c.omega_b_radps.allFinite();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 rates = Vec3::Zero();
  if (!angles_ok) {
    m.type_mask = kIgnoreRollRate | kIgnorePitchRate | kIgnoreYawRate;  // level, no rates
  } else if (c.mode == CommandMode::kAttitudeYawRate) {
    q = Eigen::Quaterniond(rotation_ib({c.roll_rad, c.pitch_rad, psi}));
    if (dialect(a).heading_rate_as_body_rates) {
      m.type_mask = 0;
      rates = q.conjugate() * Vec3(0.0, 0.0, psi_rate);  // psi' about world z, in the body
    } else {
      m.type_mask = kIgnoreRollRate | kIgnorePitchRate;
      rates.z() = psi_rate;  // PX4 turns the yaw setpoint at this rate about world z
    }
  } else if (c.mode == CommandMode::kAttitudeRates) {
    q = c.q_ib;
    rates = c.omega_b_radps;
    m.type_mask = 0;
  } else {
    q = c.q_ib;  // ignored by the autopilot, kept meaningful in logs
    rates = c.omega_b_radps;
    m.type_mask = kIgnoreAttitude;
  }
  q.normalize();
  m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  m.body_roll_rate_radps = static_cast<float>(rates.x());
  m.body_pitch_rate_radps = static_cast<float>(rates.y());
  m.body_yaw_rate_radps = static_cast<float>(rates.z());
  return s;
}

namespace {
CommandLong command_long(std::uint16_t command, std::uint8_t sys, std::uint8_t comp) {
  CommandLong c;
  c.command = command;
  c.target_system = sys;
  c.target_component = comp;
  return c;
}
}  // namespace

std::span<const EnumName<FlightMode>> enum_names(FlightMode) {
  static constexpr EnumName<FlightMode> kNames[] = {{FlightMode::kOffboard, "offboard"},
                                                    {FlightMode::kHold, "hold"},
                                                    {FlightMode::kLand, "land"},
                                                    {FlightMode::kOther, "other"}};
  return kNames;
}

const char* to_string(FlightMode m) { return enum_name(m); }

namespace {
ModeNumbers mode_numbers(Autopilot a, FlightMode m) {
  FF_DEMAND(m != FlightMode::kOther);
  const DialectTraits& d = dialect(a);
  return m == FlightMode::kOffboard ? d.offboard : m == FlightMode::kHold ? d.hold : d.land;
}
}  // namespace

CommandLong set_mode(Autopilot a, FlightMode m, std::uint8_t sys, std::uint8_t comp) {
  const ModeNumbers n = mode_numbers(a, m);
  CommandLong c = command_long(kCmdDoSetMode, sys, comp);
  c.param[0] = kModeFlagCustomModeEnabled;
  c.param[1] = static_cast<float>(n.main);
  c.param[2] = static_cast<float>(n.sub);
  return c;
}

std::uint32_t custom_mode(Autopilot a, FlightMode m) {
  const ModeNumbers n = mode_numbers(a, m);
  return dialect(a).packs_sub_mode ? (n.main << 16) | (n.sub << 24) : n.main;
}

FlightMode flight_mode(Autopilot a, const Heartbeat& hb) {
  for (FlightMode m : {FlightMode::kOffboard, FlightMode::kHold, FlightMode::kLand})
    if (hb.custom_mode == custom_mode(a, m)) return m;
  return FlightMode::kOther;
}

CommandLong arm_disarm(bool arm, std::uint8_t sys, std::uint8_t comp) {
  CommandLong c = command_long(kCmdComponentArmDisarm, sys, comp);
  c.param[0] = arm ? 1.0f : 0.0f;
  return c;
}

CommandLong set_message_interval(std::uint32_t id, double rate_hz, std::uint8_t sys,
                                 std::uint8_t comp) {
  CommandLong c = command_long(kCmdSetMessageInterval, sys, comp);
  c.param[0] = static_cast<float>(id);
  c.param[1] = rate_hz > 0.0 ? static_cast<float>(1e6 / rate_hz) : -1.0f;  // -1: stop
  return c;
}

}  // namespace flatflight::bridge
