#pragma once
// Rigid-body dynamics of the multirotor, the paper's 12-state model: eq. (6) position kinematics,
// eq. (10) translational dynamics (with external forces beyond thrust and gravity added), and
// eq. (12) rotational dynamics with the Gamma terms of Beard & McLain (a non-zero Jxz allowed).
//
// Attitude is integrated as a unit quaternion q_ib (Hamilton, scalar first, body -> inertial),
// q' = 1/2 q (x) (0, omega_b), so the plant has no gimbal-lock singularity; Euler angles (eq. 11)
// are reported from it and are exact away from pitch +-90 deg.

#include <Eigen/Geometry>
#include <string>

#include "flatflight/core/types.h"

namespace flatflight::sim {

/// Mass properties. Defaults: a 1.5 kg MikroKopter-class hexacopter (arm 0.3 m); inertia from a
/// point-mass model of six 0.1 kg motor+prop sets on 0.3 m arms plus a 0.9 kg central body:
/// Jx = Jy ~ 0.027 + 0.003, Jz ~ 0.054 + 0.004 kg m^2.
struct RigidBodyParams {
  double mass_kg = 1.5;           ///< [kg]
  double Jx_kgm2 = 0.030;         ///< [kg m^2]
  double Jy_kgm2 = 0.030;         ///< [kg m^2]
  double Jz_kgm2 = 0.058;         ///< [kg m^2]
  double Jxz_kgm2 = 0.0;          ///< product of inertia [kg m^2]
  double gravity_mps2 = 9.80665;  ///< [m/s^2]
  std::string validate() const;
};

/// Gamma_1..Gamma_8 of eq. (12) (Beard & McLain, "Small Unmanned Aircraft", eq. 3.13).
struct GammaTerms {
  double g[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  ///< g[1]..g[8]; g[0] holds Gamma itself
};
GammaTerms gamma_terms(const RigidBodyParams& p);

/// Eq. (12): body angular acceleration [rad/s^2] from body rates and moments (l, m, n) [N m].
Vec3 angular_acceleration(const GammaTerms& G, double Jy_kgm2, const Vec3& omega_b_radps,
                          const Vec3& moments_b_Nm);

struct RigidBodyState {
  Vec3 p_ned_m = Vec3::Zero();                               ///< position, NED [m]
  Vec3 v_ned_mps = Vec3::Zero();                             ///< velocity, NED [m/s]
  Eigen::Quaterniond q_ib = Eigen::Quaterniond::Identity();  ///< body -> inertial
  Vec3 omega_b_radps = Vec3::Zero();                         ///< body rates (p, q, r) [rad/s]
};

struct RigidBodyDerivative {
  Vec3 p_dot = Vec3::Zero();
  Vec3 v_dot = Vec3::Zero();
  Eigen::Vector4d q_dot = Eigen::Vector4d::Zero();  ///< (w, x, y, z)
  Vec3 omega_dot = Vec3::Zero();
};

/// Time derivative with collective thrust [N] along body -z, extra inertial force [N] (drag,
/// wind) and body moments [N m]. R_ib: the rotation of s.q_ib (passed in, computed once).
RigidBodyDerivative rigid_body_derivative(const RigidBodyParams& p, const GammaTerms& G,
                                          const RigidBodyState& s, const Mat3& R_ib,
                                          double thrust_N, const Vec3& force_ned_N,
                                          const Vec3& moments_b_Nm);

/// Quaternion kinematics q' = 1/2 q (x) (0, omega), as (w, x, y, z).
Eigen::Vector4d quaternion_derivative(const Eigen::Quaterniond& q, const Vec3& omega_b_radps);

}  // namespace flatflight::sim
