#pragma once
// The paper's linear control model, eq. (17): x' = A x + B u + b g with
// x = (p [m], v [m/s], psi [rad]) in NED (7 states) and u = (u_p [m/s^2], u_psi [rad/s]).
// The error dynamics (eq. 30) are x~' = A x~ + B u~. With the integrated errors of D x~
// appended (eqs. 32-34) the augmented model has 7 + rows(D) states.

#include <Eigen/Core>

namespace flatflight {

struct ControlModel {
  Eigen::Matrix<double, 7, 7> A;
  Eigen::Matrix<double, 7, 4> B;
  Eigen::Matrix<double, 7, 1> b;  ///< gravity input direction: b g enters vd'
};

/// Eq. (17).
ControlModel paper_control_model();

/// D of eq. (33): picks the integrated error states (positions and heading: 4 x 7).
Eigen::Matrix<double, 4, 7> integrated_states_selector();

/// Eqs. (33)-(34): A_bar = [[A, 0], [D, 0]], B_bar = [B; 0].
struct AugmentedModel {
  Eigen::MatrixXd A_bar;  ///< (7 + k) x (7 + k)
  Eigen::MatrixXd B_bar;  ///< (7 + k) x 4
};
AugmentedModel augment_with_integrator(const ControlModel& model, const Eigen::MatrixXd& D);

}  // namespace flatflight
