#include "flatflight/sim/mixer.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "flatflight/core/assert.h"

namespace flatflight::sim {
namespace {

// Largest s in [0, 1] with lo <= base + s d <= hi element-wise (base assumed inside).
// A rotor whose room is at least its d (room / d >= 1, exactly when room >= d for d > 0 and
// room <= d for d < 0) cannot lower s below 1: its division is skipped, the same s results,
// and an unsaturated request (the common case) divides nothing.
template <class V>
double largest_scale(const V& base, const V& d, double lo, double hi) {
  double s = 1.0;
  for (Eigen::Index i = 0; i < base.size(); ++i) {
    if (d(i) > 0.0) {
      const double room = hi - base(i);
      if (room < d(i)) s = std::min(s, room / d(i));
    } else if (d(i) < 0.0) {
      const double room = lo - base(i);
      if (room > d(i)) s = std::min(s, room / d(i));
    }
  }
  return std::max(0.0, s);
}

}  // namespace

Mixer::Mixer(const AirframeParams& a, double kf_believed)
    : n_(static_cast<int>(a.rotors.size())), kf_(kf_believed), priority_(a.mixer) {
  FF_DEMAND(n_ >= 4 && n_ <= kMaxRotors && kf_believed > 0.0);
  f_min_ = kf_ * a.min_speed_radps * a.min_speed_radps;
  f_max_ = kf_ * a.max_speed_radps * a.max_speed_radps;
  A_.resize(4, n_);
  const double km_over_kf = a.km_Nm_per_radps2 / a.kf_N_per_radps2;
  for (int i = 0; i < n_; ++i) {
    const auto& r = a.rotors[static_cast<size_t>(i)];
    A_.col(i) << 1.0, -r.position_b_m.y(), r.position_b_m.x(), -r.spin * km_over_kf;
  }
  const Eigen::MatrixXd A = A_;
  const Eigen::MatrixXd pinv = A.completeOrthogonalDecomposition().pseudoInverse();
  A_pinv_ = pinv;
}

Eigen::Vector4d Mixer::wrench_from_thrusts(const RotorVector& f) const { return A_ * f; }

MixerOutput Mixer::mix(double thrust_N, const Vec3& M) const {
  // The shipped airframes' rotor counts with their size known to the compiler (the attitude
  // loop's every tick comes here; dynamic-size vectors cost several times the arithmetic),
  // each element computed as in the dynamic case: the same numbers.
  switch (n_) {
    case 4:
      return mix_rotors<4>(thrust_N, M);
    case 6:
      return mix_rotors<6>(thrust_N, M);
    case 8:
      return mix_rotors<8>(thrust_N, M);
    default:
      return mix_rotors<Eigen::Dynamic>(thrust_N, M);
  }
}

template <int N>
MixerOutput Mixer::mix_rotors(double thrust_N, const Vec3& M) const {
  using V = Eigen::Matrix<double, N, 1, 0, N == Eigen::Dynamic ? kMaxRotors : N, 1>;
  const auto P = A_pinv_.template topRows<N>(n_);
  MixerOutput out;
  const V f_T = P.col(0) * thrust_N;
  const V f_rp = P.col(1) * M.x() + P.col(2) * M.y();
  const V f_y = P.col(3) * M.z();
  V f;
  if (priority_ == AirframeParams::MixerPriority::kAirmode) {
    // Roll and pitch first: scale them only if their spread exceeds the band, then shift the
    // whole set into the band (a uniform shift changes the thrust, not the moments).
    const V want = f_T + f_rp;
    const double spread = f_rp.maxCoeff() - f_rp.minCoeff();
    out.rp_scale = spread > f_max_ - f_min_ ? (f_max_ - f_min_) / spread : 1.0;
    f = f_T + out.rp_scale * f_rp;
    const V per_newton = P.col(0);  // > 0 for every rotor of a valid airframe
    double up = 0.0, down = 0.0;
    for (Eigen::Index i = 0; i < f.size(); ++i) {
      up = std::max(up, (f_min_ - f(i)) / per_newton(i));
      down = std::max(down, (f(i) - f_max_) / per_newton(i));
    }
    if (up > 0.0)
      f += up * per_newton;
    else if (down > 0.0)
      f -= down * per_newton;
    if ((f - want).cwiseAbs().maxCoeff() > 1e-12) out.saturated = true;
  } else {
    // Collective first: clamp the uniform part into the band.
    f = f_T.cwiseMax(f_min_).cwiseMin(f_max_);
    if ((f - f_T).cwiseAbs().maxCoeff() > 1e-12) out.saturated = true;
    out.rp_scale = largest_scale(f, f_rp, f_min_, f_max_);
    f += out.rp_scale * f_rp;
  }
  out.yaw_scale = largest_scale(f, f_y, f_min_, f_max_);
  f += out.yaw_scale * f_y;
  if (out.rp_scale < 1.0 - 1e-12 || out.yaw_scale < 1.0 - 1e-12) out.saturated = true;
  out.speed_cmd_radps = (f.cwiseMax(f_min_).cwiseMin(f_max_) / kf_).cwiseSqrt();
  return out;
}

Eigen::Vector4d rotor_wrench(const AirframeParams& a, const RotorVector& w) {
  Eigen::Vector4d wrench = Eigen::Vector4d::Zero();
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const auto& r = a.rotors[static_cast<size_t>(i)];
    const double f = a.kf_N_per_radps2 * w(i) * w(i);
    wrench(0) += f;
    wrench(1) += -r.position_b_m.y() * f;
    wrench(2) += r.position_b_m.x() * f;
    wrench(3) += -r.spin * a.km_Nm_per_radps2 * w(i) * w(i);
  }
  return wrench;
}

}  // namespace flatflight::sim
