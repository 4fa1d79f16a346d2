#pragma once
// Aerodynamic drag and wind.
//
// Drag acts on the air-relative velocity v_rel = v - v_wind, v_rel_b = R_ib^T v_rel, in one of
// two models (ScenarioParams::aero, `environment.aero`):
//
// linear (the default, the one the controller's drag compensation assumes): rotor (induced)
// drag linear in v_rel in the body frame, F_b = -D v_rel_b with D = diag(d_x, d_y, d_z)
// (Martin & Salaun 2010; Faessler et al. 2018), plus quadratic airframe drag
// F = -1/2 rho CdA |v_rel| v_rel, the same in every direction.
//
// rotor: the forces of each rotor's aerodynamics as simulators written from the literature
// model them (Folk et al. 2023, RotorPy; Kai et al. 2017; Faessler et al. 2018), summed at the
// centre of mass (the moments of the rotor drag about it are left out):
//   rotor drag (blade flapping and induced drag), proportional to the rotor's speed w_i:
//     F_b = -(sum_i w_i) diag(k_d, k_d, k_z) v_rel_b      (k_d in the rotor plane, k_z axial)
//   translational lift: the rotors' thrust grows with the in-plane airspeed,
//     dT = k_h (v_rel_b,x^2 + v_rel_b,y^2) along body -z
//   parasitic drag of the airframe with a different area per body axis,
//     F_b = -c (.) |v_rel| v_rel_b,  c = 1/2 rho C_D A per axis.
// Its drag grows with the thrust (the rotors spin faster in a turn), is anisotropic in the
// airframe and adds a lift that no linear model has: a controller told the linear model's
// coefficients meets a drag it was not told.
// Wind is a constant mean plus gusts: a first-order Gauss-Markov process per axis with standard
// deviation sigma and correlation time tau (seeded, deterministic).

#include <cstdint>
#include <random>
#include <span>
#include <string>

#include "flatflight/core/enum_names.h"
#include "flatflight/core/types.h"

namespace flatflight::sim {

struct DragParams {
  bool enabled = false;
  Vec3 rotor_drag_b_Nspm = Vec3(0.30, 0.30, 0.10);  ///< D diagonal [N/(m/s)]
  double body_cda_m2 = 0.05;                        ///< Cd times frontal area [m^2]
  double air_density_kgpm3 = 1.225;                 ///< [kg/m^3]
  std::string validate() const;
};

/// Which aerodynamics the plant flies (the header's two models).
enum class AeroModel { kLinear, kRotor };
std::span<const EnumName<AeroModel>> enum_names(AeroModel);

/// The rotor model's coefficients. Defaults: a 5-inch racer (racer_5in), of the size RotorPy
/// gives its 0.5 kg Hummingbird scaled to 5-inch rotors: at hover (4 x 1340 rad/s) the rotor
/// drag is 0.16 N/(m/s) in plane and 0.21 axial; at 11 m/s the lift adds 0.24 N and the
/// parasitic drag 0.7 N edge-on.
struct RotorAeroParams {
  double rotor_drag_inplane = 3.0e-5;                      ///< k_d, per rotor [N/(m/s) per rad/s]
  double rotor_drag_axial = 4.0e-5;                        ///< k_z, per rotor [N/(m/s) per rad/s]
  double translational_lift_Ns2pm2 = 2.0e-3;               ///< k_h [N/(m/s)^2]
  Vec3 parasitic_b_Ns2pm2 = Vec3(6.0e-3, 6.0e-3, 1.2e-2);  ///< 1/2 rho C_D A per axis [N/(m/s)^2]
  std::string validate() const;
};

struct WindParams {
  bool enabled = false;
  Vec3 mean_ned_mps = Vec3::Zero();  ///< mean wind velocity, NED [m/s]
  double gust_sigma_mps = 0.0;       ///< gust standard deviation per axis [m/s]
  double gust_tau_s = 2.0;           ///< gust correlation time [s]
  std::string validate() const;
};

/// Drag force of the linear model in NED [N] for the velocity v_ned, wind and attitude R_ib.
Vec3 drag_force_ned(const DragParams& p, const Vec3& v_ned_mps, const Vec3& wind_ned_mps,
                    const Mat3& R_ib);

/// The rotor model's force in NED [N] (drag and translational lift; the rotors' own thrust
/// k_f w^2 not included) with the rotor speeds summing to rotor_speed_sum_radps.
Vec3 rotor_aero_force_ned(const RotorAeroParams& p, const Vec3& v_ned_mps, const Vec3& wind_ned_mps,
                          const Mat3& R_ib, double rotor_speed_sum_radps);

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
