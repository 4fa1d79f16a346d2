#pragma once
// Fixed-size Eigen types used across flatflight. Fixed sizes keep the control loop free of heap
// allocation.

#include <Eigen/Core>

namespace flatflight {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;

/// The paper's 7-state control model x = (pn, pe, pd, vn, ve, vd, psi), eq. (13).
using ControlState = Eigen::Matrix<double, 7, 1>;
/// The paper's input u = (u_p [m/s^2, NED], u_psi [rad/s]), eq. (14).
using ControlInput = Eigen::Matrix<double, 4, 1>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

}  // namespace flatflight
