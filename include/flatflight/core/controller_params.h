#pragma once
// Parameters of the paper's LQR-with-integrator tracking controller (eqs. 30-36).

#include <string>

#include "flatflight/core/command.h"
#include "flatflight/core/disturbance_observer.h"
#include "flatflight/core/types.h"

namespace flatflight {

/// Diagonal LQR weights of eq. (35) on z = (x~, integral of D x~), D picking (pn, pe, pd, psi),
/// and on u~ = (u_p [m/s^2], u_psi [rad/s]). The paper gives no weights; these defaults put the
/// closed-loop poles between 0.34 and 3 rad/s, well below a typical 15-20 rad/s attitude loop,
/// so the paper's assumption of a perfect attitude loop holds approximately.
struct ControllerParams {
  Vec3 q_position = Vec3(16.0, 16.0, 25.0);         ///< weight on position error [1/m^2]
  Vec3 q_velocity = Vec3(2.0, 2.0, 2.0);            ///< weight on velocity error [s^2/m^2]
  double q_heading = 9.0;                           ///< weight on heading error [1/rad^2]
  Vec3 q_position_integral = Vec3(9.0, 9.0, 36.0);  ///< weight on integrated position [1/(m s)^2]
  double q_heading_integral = 1.0;                  ///< weight on integrated heading [1/(rad s)^2]
  Vec3 r_acceleration = Vec3(1.0, 1.0, 1.0);        ///< weight on u~_p [s^4/m^2]
  double r_yaw_rate = 1.0;                          ///< weight on u~_psi [s^2/rad^2]
  /// Anti-windup clamp on each integrated position error [m s] and heading error [rad s].
  Vec3 integrator_limit_position = Vec3(0.5, 0.5, 0.5);
  double integrator_limit_heading = 0.5;
  /// When false, u_r is replaced by the hover input (0, 0, -g, 0): the "LQR without
  /// feed-forward" baseline.
  bool feed_forward = true;
  /// Inner-loop lag compensation, beyond the paper (0 = the paper's method, which assumes a
  /// perfect attitude loop): the tilt part of u_r (horizontal acceleration, heading rate) is
  /// taken from the trajectory tilt_lead_s ahead and the vertical part thrust_lead_s ahead,
  /// so that the commands arrive when the lagging attitude loop and motors deliver them. A
  /// second-order attitude loop lags by about 2 zeta / w_n; the motors by their time constant.
  /// In the attitude_rates and rates modes thrust_lead_s takes the thrust and the torque
  /// feed-forward ahead instead: set it to the motor time constant plus half the command
  /// period (README, "Fast flight").
  double tilt_lead_s = 0.0;    ///< [s]
  double thrust_lead_s = 0.0;  ///< [s]
  /// Rotor-drag compensation, beyond the paper (0 = off): the controller's estimate of the
  /// mass-normalised linear rotor drag diag(d) in the body frame [1/s]. The feed-forward then
  /// also cancels the drag of the reference velocity: u_r += R d R^T v_r, with R the attitude of
  /// the drag-free feed-forward (Faessler et al. 2018, first-order form).
  Vec3 drag_compensation_b_per_s = Vec3::Zero();
  /// The same for the airframe's quadratic drag: k = rho C_d A / (2 m) [1/m], u_r += k |v_r| v_r
  /// (ground velocity: the wind is unknown). With either drag term the jerk and snap of the
  /// flat output the thrust must fly include the drag's derivatives (central differences), so
  /// the body-rate and torque feed-forward of the attitude modes account for it too.
  double drag_compensation_quadratic_per_m = 0.0;
  /// Thrust-scale adaptation, beyond the paper (0 = off) [1/s^2]: a scalar theta multiplying
  /// the commanded thrust acceleration, adapted by theta' = -gamma s.u_r / |u_r|^2 with
  /// s = e_v + e_p (1/s). It absorbs a mass or thrust-constant error in every direction; the
  /// NED integrators cannot, at speed, where the missing thrust turns with the vehicle.
  double thrust_adaptation_gain = 0.0;
  /// Online external-acceleration estimation, beyond the paper (off by default;
  /// disturbance_observer.h): the acceleration the thrust does not explain is estimated from
  /// the measured velocity and attitude and taken out of the flat output's acceleration (its
  /// rate out of the jerk), so that the thrust direction, body rates and torque of the full
  /// flatness map fly against it.
  DisturbanceParams disturbance;
  /// Which inverse map turns u into (T, phi, theta, r).
  enum class InverseMap {
    kExact,             ///< eqs. (18)-(23), any heading and tilt (the paper's method)
    kSmallAngleZeroYaw  ///< phi = u_e/g, theta = -u_n/g, T = -m u_d, r = u_psi: the limitation
                        ///< the paper attributes to Cowling et al. (heading assumed zero)
  };
  InverseMap inverse_map = InverseMap::kExact;
  /// The interface to the vehicle (command.h). Beyond the paper's attitude_yaw_rate the
  /// commanded attitude is built from the thrust direction and the reference heading, and the
  /// full flatness map (full_flatness_map.h) gives the body-rate and torque feed-forward.
  CommandMode output = CommandMode::kAttitudeYawRate;
  /// rates mode: the gains of the tilt-prioritised attitude law the controller closes itself
  /// (tilt_prioritized_attitude.h) [1/s]. Below the vehicle's rate-loop bandwidth and well
  /// below the control rate (at 100 Hz with 20 ms of latency, 10 rad/s keeps 35 deg of phase).
  double rates_tilt_gain_per_s = 8.0;
  double rates_yaw_gain_per_s = 3.0;
  /// rates mode: the feed-forward body rates are those of the reference rates_lead_s ahead [s].
  /// The interface carries no torque, and a rate loop with proportional gain k_r behind motors
  /// of time constant tau follows its setpoint about 1/k_r + tau late; w(t + L) ~ w + L w' is
  /// the angular acceleration a torque feed-forward would have given. 0: none.
  double rates_lead_s = 0.0;

  /// Empty when valid, otherwise a message naming the field, its value and the rule.
  std::string validate() const;
  void check() const;

  /// The defaults' bandwidth: the horizontal position poles' natural frequency q_p^(1/4) with
  /// r = 1 (16^(1/4) = 2 rad/s), 2/15 of the paper hexacopter's 15 rad/s attitude loop.
  static constexpr double kDefaultWeightsBandwidth_radps = 2.0;
  static constexpr double kPaperAttitudeBandwidth_radps = 15.0;
  /// The weights scaled to a closed-loop bandwidth w, lambda = w / 2 rad/s: time scaled by
  /// 1 / lambda, with r fixed, the LQR gains scale as k_p lambda^2, k_v lambda, k_i lambda^3
  /// and every closed-loop pole by lambda when q_position scales by lambda^4, q_velocity by
  /// lambda^2, q_position_integral by lambda^6 (the heading, first order: q_heading lambda^2,
  /// q_heading_integral lambda^4). Only the weights `which` marks (q_position, q_velocity,
  /// q_heading, q_position_integral, q_heading_integral) change.
  void scale_weights_to_bandwidth(double w_radps, const bool which[5]);
};

}  // namespace flatflight
