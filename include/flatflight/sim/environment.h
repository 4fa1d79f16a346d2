#pragma once
// Aerodynamic drag and wind.
//
// Drag acts on the air-relative velocity v_rel = v - v_wind: rotor (induced) drag, linear in
// v_rel and expressed in the body frame, F_b = -D v_rel_b with D = diag(d_x, d_y, d_z)
// (Martin & Salaun; Faessler et al. 2018), plus quadratic body drag F = -1/2 rho CdA |v_rel| v_rel.
// Wind is a constant mean plus gusts: a first-order Gauss-Markov process per axis with standard
// deviation sigma and correlation time tau (seeded, deterministic).

#include <cstdint>
#include <random>
#include <string>

#include "flatflight/core/types.h"

namespace flatflight::sim {

struct DragParams {
  bool enabled = false;
  Vec3 rotor_drag_b_Nspm = Vec3(0.30, 0.30, 0.10);  ///< D diagonal [N/(m/s)]
  double body_cda_m2 = 0.05;                        ///< Cd times frontal area [m^2]
  double air_density_kgpm3 = 1.225;                 ///< [kg/m^3]
  std::string validate() const;
};

struct WindParams {
  bool enabled = false;
  Vec3 mean_ned_mps = Vec3::Zero();  ///< mean wind velocity, NED [m/s]
  double gust_sigma_mps = 0.0;       ///< gust standard deviation per axis [m/s]
  double gust_tau_s = 2.0;           ///< gust correlation time [s]
  std::string validate() const;
};

/// Drag force in NED [N] for the velocity v_ned, wind and attitude R_ib.
Vec3 drag_force_ned(const DragParams& p, const Vec3& v_ned_mps, const Vec3& wind_ned_mps,
                    const Mat3& R_ib);

class WindModel {
 public:
  WindModel(const WindParams& p, std::uint64_t seed);
  /// Advances the gust process by dt [s] (exact discretisation) and returns the wind [m/s].
  Vec3 advance(double dt_s);
  Vec3 current() const { return wind_; }

 private:
  WindParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vec3 gust_ = Vec3::Zero();
  double cached_dt_ = -1.0, decay_ = 0.0, drive_ = 0.0;  ///< discretisation of the last dt
  Vec3 wind_ = Vec3::Zero();
};

}  // namespace flatflight::sim
