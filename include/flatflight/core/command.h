#pragma once
// What a position controller sends to the vehicle's on-board controller, in one of three
// interfaces (`controller.output`):
//
//   attitude_yaw_rate  nu = (T, phi, theta, r) of the paper: thrust, roll and pitch angles and
//                      the body yaw rate, for an attitude loop without feed-forward inputs.
//   attitude_rates     thrust, the attitude q_ib as a quaternion, and the body rates and torque
//                      of the reference as feed-forward, for an attitude loop that accepts them.
//   rates              collective thrust and body rates (CTBR, the interface of PX4 offboard and
//                      Betaflight-class firmware): the position controller closes the attitude
//                      error itself and the vehicle runs only its rate loop.
//
// Every mode fills the paper's four numbers too (roll and pitch as the ZYX angles of the
// commanded attitude, r as the commanded body yaw rate), so logs and plots read one way.

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "flatflight/core/enum_names.h"
#include "flatflight/core/types.h"

namespace flatflight {

enum class CommandMode { kAttitudeYawRate, kAttitudeRates, kRates };

/// "attitude_yaw_rate", "attitude_rates", "rates".
std::span<const EnumName<CommandMode>> enum_names(CommandMode);
const char* to_string(CommandMode m);
std::optional<CommandMode> parse_command_mode(const std::string& s);

struct Command {
  double thrust_N = 0.0;        ///< collective thrust along body -z [N]
  double roll_rad = 0.0;        ///< phi [rad] (ZYX roll of q_ib outside attitude_yaw_rate)
  double pitch_rad = 0.0;       ///< theta [rad]
  double yaw_rate_radps = 0.0;  ///< body rate r [rad/s] (omega_b_radps.z() outside it)
  CommandMode mode = CommandMode::kAttitudeYawRate;
  /// attitude_rates: the attitude setpoint, body (FRD) -> NED.
  Eigen::Quaterniond q_ib = Eigen::Quaterniond::Identity();
  /// attitude_rates: body-rate feed-forward; rates: the body-rate setpoint (p, q, r) [rad/s].
  Vec3 omega_b_radps = Vec3::Zero();
  /// attitude_rates: feed-forward torque J w' + w x J w (body) [N m]; rates: zero.
  Vec3 torque_b_Nm = Vec3::Zero();
};

}  // namespace flatflight
