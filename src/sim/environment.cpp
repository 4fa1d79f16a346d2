#include "flatflight/sim/environment.h"

#include <cmath>

#include "flatflight/core/validation.h"

namespace flatflight::sim {

std::string DragParams::validate() const {
  return first_error({check_nonnegative("rotor_drag_b_Nspm", rotor_drag_b_Nspm),
                      check_nonnegative("body_cda_m2", body_cda_m2),
                      check_positive("air_density_kgpm3", air_density_kgpm3)});
}

std::string WindParams::validate() const {
  if (!mean_ned_mps.allFinite()) return "mean_ned_mps must be finite";
  return first_error({check_nonnegative("gust_sigma_mps", gust_sigma_mps),
                      check_positive("gust_tau_s", gust_tau_s)});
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
