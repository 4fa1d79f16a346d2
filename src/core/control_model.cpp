#include "flatflight/core/control_model.h"

#include "flatflight/core/assert.h"

namespace flatflight {

ControlModel paper_control_model() {
  ControlModel m;
  m.A.setZero();
  m.A.block<3, 3>(0, 3).setIdentity();
  m.B.setZero();
  m.B.block<3, 3>(3, 0).setIdentity();
  m.B(6, 3) = 1.0;
  m.b.setZero();
  m.b(5) = 1.0;
  return m;
}

Eigen::Matrix<double, 4, 7> integrated_states_selector() {
  Eigen::Matrix<double, 4, 7> D = Eigen::Matrix<double, 4, 7>::Zero();
  D(0, 0) = D(1, 1) = D(2, 2) = 1.0;
  D(3, 6) = 1.0;
  return D;
}

AugmentedModel augment_with_integrator(const ControlModel& model, const Eigen::MatrixXd& D) {
  FF_DEMAND(D.cols() == 7);
  const Eigen::Index k = D.rows(), n = 7 + k;
  AugmentedModel a;
  a.A_bar = Eigen::MatrixXd::Zero(n, n);
  a.A_bar.topLeftCorner(7, 7) = model.A;
  a.A_bar.bottomLeftCorner(k, 7) = D;
  a.B_bar = Eigen::MatrixXd::Zero(n, 4);
  a.B_bar.topRows(7) = model.B;
  return a;
}

}  // namespace flatflight
