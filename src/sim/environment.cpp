#include "flatflight/sim/environment.h"

#include <cmath>
#include <sstream>

namespace flatflight::sim {

std::string DragParams::validate() const {
  std::ostringstream s;
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(rotor_drag_b_Nspm(i)) && rotor_drag_b_Nspm(i) >= 0.0)) {
      s << "rotor_drag_b_Nspm[" << i << "] = " << rotor_drag_b_Nspm(i)
        << " is not allowed: must be >= 0";
      return s.str();
    }
  if (!(std::isfinite(body_cda_m2) && body_cda_m2 >= 0.0)) {
    s << "body_cda_m2 = " << body_cda_m2 << " is not allowed: must be >= 0";
    return s.str();
  }
  if (!(std::isfinite(air_density_kgpm3) && air_density_kgpm3 > 0.0)) {
    s << "air_density_kgpm3 = " << air_density_kgpm3 << " is not allowed: must be > 0";
    return s.str();
  }
  return {};
}

std::string WindParams::validate() const {
  std::ostringstream s;
  if (!mean_ned_mps.allFinite()) return "mean_ned_mps must be finite";
  if (!(std::isfinite(gust_sigma_mps) && gust_sigma_mps >= 0.0)) {
    s << "gust_sigma_mps = " << gust_sigma_mps << " is not allowed: must be >= 0";
    return s.str();
  }
  if (!(std::isfinite(gust_tau_s) && gust_tau_s > 0.0)) {
    s << "gust_tau_s = " << gust_tau_s << " is not allowed: must be > 0";
    return s.str();
  }
  return {};
}

Vec3 drag_force_ned(const DragParams& p, const Vec3& v, const Vec3& wind, const Mat3& R_ib) {
  if (!p.enabled) return Vec3::Zero();
  const Vec3 v_rel = v - wind;
  const Vec3 v_rel_b = R_ib.transpose() * v_rel;
  const Vec3 rotor = R_ib * (-p.rotor_drag_b_Nspm.cwiseProduct(v_rel_b));
  const Vec3 body = -0.5 * p.air_density_kgpm3 * p.body_cda_m2 * v_rel.norm() * v_rel;
  return rotor + body;
}

WindModel::WindModel(const WindParams& p, std::uint64_t seed) : p_(p), rng_(seed) {
  if (p_.enabled) {
    for (int i = 0; i < 3; ++i) gust_(i) = p_.gust_sigma_mps * normal_(rng_);
    wind_ = p_.mean_ned_mps + gust_;
  }
}

Vec3 WindModel::advance(double dt) {
  if (!p_.enabled) return wind_;
  if (dt != cached_dt_) {
    cached_dt_ = dt;
    decay_ = std::exp(-dt / p_.gust_tau_s);
    drive_ = p_.gust_sigma_mps * std::sqrt(1.0 - decay_ * decay_);
  }
  for (int i = 0; i < 3; ++i) gust_(i) = decay_ * gust_(i) + drive_ * normal_(rng_);
  wind_ = p_.mean_ned_mps + gust_;
  return wind_;
}

}  // namespace flatflight::sim
