#include "flatflight/sim/environment.h"

#include <cmath>

#include "flatflight/core/validation.h"

namespace flatflight::sim {

std::string DragParams::validate() const {
  return first_error({check_nonnegative("rotor_drag_b_Nspm", rotor_drag_b_Nspm),
                      check_nonnegative("body_cda_m2", body_cda_m2),
                      check_positive("air_density_kgpm3", air_density_kgpm3)});
}

std::span<const EnumName<AeroModel>> enum_names(AeroModel) {
  static constexpr EnumName<AeroModel> kNames[] = {{AeroModel::kLinear, "linear"},
                                                   {AeroModel::kRotor, "rotor"}};
  return kNames;
}

std::string RotorAeroParams::validate() const {
  return first_error({check_nonnegative("rotor_drag_inplane", rotor_drag_inplane),
                      check_nonnegative("rotor_drag_axial", rotor_drag_axial),
                      check_nonnegative("translational_lift_Ns2pm2", translational_lift_Ns2pm2),
                      check_nonnegative("parasitic_b_Ns2pm2", parasitic_b_Ns2pm2)});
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

Vec3 rotor_aero_force_ned(const RotorAeroParams& p, const Vec3& v, const Vec3& wind,
                          const Mat3& R_ib, double w_sum) {
  const Vec3 u = R_ib.transpose() * (v - wind);
  const Vec3 k(p.rotor_drag_inplane, p.rotor_drag_inplane, p.rotor_drag_axial);
  Vec3 f_b = -w_sum * k.cwiseProduct(u) - u.norm() * p.parasitic_b_Ns2pm2.cwiseProduct(u);
  f_b.z() -= p.translational_lift_Ns2pm2 * (u.x() * u.x() + u.y() * u.y());
  return R_ib * f_b;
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
