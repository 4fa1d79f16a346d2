#include "flatflight/sim/rigid_body.h"

#include <cmath>
#include <sstream>

#include "flatflight/core/validation.h"

namespace flatflight::sim {

std::string RigidBodyParams::validate() const {
  if (auto m = first_error({check_positive("mass_kg", mass_kg), check_positive("Jx_kgm2", Jx_kgm2),
                            check_positive("Jy_kgm2", Jy_kgm2), check_positive("Jz_kgm2", Jz_kgm2),
                            check_positive("gravity_mps2", gravity_mps2)});
      !m.empty())
    return m;
  if (!std::isfinite(Jxz_kgm2) || Jx_kgm2 * Jz_kgm2 - Jxz_kgm2 * Jxz_kgm2 <= 0.0)
    return rule_broken("Jxz_kgm2", Jxz_kgm2, "need Jx Jz - Jxz^2 > 0");
  // A real body's principal moments obey the triangle inequalities J1 <= J2 + J3 (equality
  // only for a flat plate); the product Jxz mixes x and z, so they are checked on the
  // eigenvalues of the x-z block and Jy.
  const double mean = 0.5 * (Jx_kgm2 + Jz_kgm2);
  const double half = std::hypot(0.5 * (Jx_kgm2 - Jz_kgm2), Jxz_kgm2);
  const double J[3] = {mean + half, Jy_kgm2, mean - half};
  const double sum = J[0] + J[1] + J[2];
  for (int i = 0; i < 3; ++i)
    if (J[i] > (sum - J[i]) * (1.0 + 1e-9)) {
      std::ostringstream s;
      s << "Jx_kgm2, Jy_kgm2, Jz_kgm2 = " << Jx_kgm2 << ", " << Jy_kgm2 << ", " << Jz_kgm2
        << " (Jxz_kgm2 = " << Jxz_kgm2 << ") is not allowed: no rigid body has these; each "
        << "principal moment must be at most the sum of the other two (Jz <= Jx + Jy, "
           "Jx <= Jy + Jz, Jy <= Jx + Jz)";
      return s.str();
    }
  return {};
}

GammaTerms gamma_terms(const RigidBodyParams& p) {
  const double Jx = p.Jx_kgm2, Jy = p.Jy_kgm2, Jz = p.Jz_kgm2, Jxz = p.Jxz_kgm2;
  GammaTerms G;
  const double gamma = Jx * Jz - Jxz * Jxz;
  G.g[0] = gamma;
  G.g[1] = Jxz * (Jx - Jy + Jz) / gamma;
  G.g[2] = (Jz * (Jz - Jy) + Jxz * Jxz) / gamma;
  G.g[3] = Jz / gamma;
  G.g[4] = Jxz / gamma;
  G.g[5] = (Jz - Jx) / Jy;
  G.g[6] = Jxz / Jy;
  G.g[7] = ((Jx - Jy) * Jx + Jxz * Jxz) / gamma;
  G.g[8] = Jx / gamma;
  return G;
}

Vec3 angular_acceleration(const GammaTerms& G, double Jy, const Vec3& w, const Vec3& M) {
  const double p = w.x(), q = w.y(), r = w.z();
  const double* g = G.g;
  return {g[1] * p * q - g[2] * q * r + g[3] * M.x() + g[4] * M.z(),
          g[5] * p * r - g[6] * (p * p - r * r) + M.y() / Jy,
          g[7] * p * q - g[1] * q * r + g[4] * M.x() + g[8] * M.z()};
}

Eigen::Vector4d quaternion_derivative(const Eigen::Quaterniond& q, const Vec3& w) {
  const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
  return 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
}

RigidBodyDerivative rigid_body_derivative(const RigidBodyParams& p, const GammaTerms& G,
                                          const RigidBodyState& s, const Mat3& R_ib,
                                          double thrust_N, const Vec3& force_ned_N,
                                          const Vec3& moments_b_Nm) {
  RigidBodyDerivative d;
  d.p_dot = s.v_ned_mps;
  d.v_dot = R_ib.col(2) * (-thrust_N / p.mass_kg) + force_ned_N / p.mass_kg +
            Vec3(0.0, 0.0, p.gravity_mps2);
  d.q_dot = quaternion_derivative(s.q_ib, s.omega_b_radps);
  d.omega_dot = angular_acceleration(G, p.Jy_kgm2, s.omega_b_radps, moments_b_Nm);
  return d;
}

}  // namespace flatflight::sim
