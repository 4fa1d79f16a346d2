#pragma once
// The plant's step written once for a scalar type T: double (one flight, Plant::step) or
// Lanes<K>, K doubles (K flights at once, one per lane: LockstepFlights). Every
// operation is element-wise, so a lane computes exactly what the scalar code computes for its
// flight, bit for bit; the lanes share instructions and hide each other's latency (the four
// RK4 stages of one flight are a chain of dependent operations).
//
// State layout (plant.h, PlantVector): [p_ned (3), v_ned (3), q_ib (w, x, y, z) (4), omega_b (3),
// rotor speeds (kMaxRotors)]. Equations: rigid_body_derivative (rigid_body.h) with
// drag_force_ned (environment.h), tests/sim/rigid_body_test.cpp holds them equal.

#include <Eigen/Core>
#include <cmath>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <type_traits>

#include "flatflight/core/flight_log.h"  // kMaxRotors

namespace flatflight::sim::kernel {

inline double sqrt_of(double x) { return std::sqrt(x); }
// std::max and std::min: a NaN a comes out (a NaN command reaches the state and stops the
// flight as non-finite instead of being clamped into a plausible one).
inline double max_of(double a, double b) { return a < b ? b : a; }
inline double min_of(double a, double b) { return b < a ? b : a; }
/// 1 / sqrt(n2), or 1 where n2 is not positive (a zero quaternion is left as it is).
inline double inverse_norm(double n2) { return n2 > 0.0 ? 1.0 / std::sqrt(n2) : 1.0; }

/// K doubles operated on element-wise (one flight per lane), as a GCC/Clang vector: the
/// compiler keeps it in SIMD registers and turns each operation into SIMD instructions.
template <int K>
struct VectorOf;
template <>
struct VectorOf<2> {
  typedef double type __attribute__((vector_size(16)));
};
template <>
struct VectorOf<4> {
  typedef double type __attribute__((vector_size(32)));
};
template <>
struct VectorOf<8> {
  typedef double type __attribute__((vector_size(64)));
};
template <int K>
struct Lanes {
  typename VectorOf<K>::type v;
  static Lanes constant(double x) {
    Lanes r;
    for (int i = 0; i < K; ++i) r.v[i] = x;
    return r;
  }
  double& operator()(int i) { return reinterpret_cast<double*>(&v)[i]; }
  double operator()(int i) const { return v[i]; }
  friend Lanes operator+(const Lanes& a, const Lanes& b) { return {a.v + b.v}; }
  friend Lanes operator-(const Lanes& a, const Lanes& b) { return {a.v - b.v}; }
  friend Lanes operator*(const Lanes& a, const Lanes& b) { return {a.v * b.v}; }
  friend Lanes operator/(const Lanes& a, const Lanes& b) { return {a.v / b.v}; }
  friend Lanes operator+(double a, const Lanes& b) { return {a + b.v}; }
  friend Lanes operator-(double a, const Lanes& b) { return {a - b.v}; }
  friend Lanes operator*(double a, const Lanes& b) { return {a * b.v}; }
  friend Lanes operator/(double a, const Lanes& b) { return {a / b.v}; }
  friend Lanes operator+(const Lanes& a, double b) { return {a.v + b}; }
  friend Lanes operator-(const Lanes& a, double b) { return {a.v - b}; }
  friend Lanes operator*(const Lanes& a, double b) { return {a.v * b}; }
  friend Lanes operator/(const Lanes& a, double b) { return {a.v / b}; }
  Lanes& operator+=(const Lanes& b) {
    v += b.v;
    return *this;
  }
  Lanes& operator*=(const Lanes& b) {
    v *= b.v;
    return *this;
  }
  Lanes operator-() const { return {-v}; }
};
template <int K>
Lanes<K> sqrt_of(const Lanes<K>& x) {
#ifdef __SSE2__
  // One SSE2 square root for two lanes: IEEE square roots are correctly rounded, so each lane
  // gets exactly std::sqrt's value (measured: the step 10% faster than two scalar roots).
  if constexpr (K == 2) return {_mm_sqrt_pd(x.v)};
  if constexpr (K == 4) {
    // Two halves of two lanes: SSE2 is in every x86-64 build, and an AVX build turns the
    // halves' moves into register extracts.
    const __m128d lo = _mm_sqrt_pd(__m128d{x.v[0], x.v[1]});
    const __m128d hi = _mm_sqrt_pd(__m128d{x.v[2], x.v[3]});
    return {typename VectorOf<4>::type{lo[0], lo[1], hi[0], hi[1]}};
  }
#endif
  Lanes<K> r;
  for (int i = 0; i < K; ++i) r.v[i] = std::sqrt(x.v[i]);
  return r;
}
template <int K>
Lanes<K> max_of(const Lanes<K>& a, const Lanes<K>& b) {
  return {a.v < b.v ? b.v : a.v};
}
template <int K>
Lanes<K> max_of(const Lanes<K>& a, double b) {
  return max_of(a, Lanes<K>::constant(b));
}
template <int K>
Lanes<K> min_of(const Lanes<K>& a, const Lanes<K>& b) {
  return {b.v < a.v ? b.v : a.v};
}
template <int K>
Lanes<K> inverse_norm(const Lanes<K>& n2) {
  const Lanes<K> r = 1.0 / sqrt_of(n2);
  return {n2.v > 0.0 ? r.v : Lanes<K>::constant(1.0).v};
}

/// Everything a step needs besides the state: the vehicle's constants (divisions done once)
/// and the motors' exact solution over the step h.
template <class T>
struct PlantCoefficients {
  T inv_mass, gravity, inv_Jy;
  T g[9];              ///< GammaTerms (rigid_body.h)
  T rotor_drag[3];     ///< D of the linear model's rotor drag; 0 with it off
  T half_rho_cda;      ///< 1/2 rho CdA of the linear model's body drag; 0 with it off
  T rotor_drag_w[3];   ///< the rotor model's (k_d, k_d, k_z) per rotor speed; 0 with it off
  T lift;              ///< the rotor model's translational lift k_h; 0 with it off
  T parasitic[3];      ///< the rotor model's 1/2 rho C_D A per body axis; 0 with it off
  T W[4][kMaxRotors];  ///< wrench (thrust, l, m, n) per squared rotor speed; 0 in empty slots
  T active[kMaxRotors];
  T w_min, w_max;
  T h, half_h, sixth_h;        ///< the step and its RK4 fractions [s]
  T decay, mean_lin, mean_sq;  ///< exp(-h / tau) and the mean-of-w^2 weights (Plant::step)
};

/// Calls f(a_field, b_field) for every coefficient of a and b (one list of the fields).
template <class A, class B, class F>
void for_each_coefficient(A& a, B& b, F f) {
  f(a.inv_mass, b.inv_mass), f(a.gravity, b.gravity), f(a.inv_Jy, b.inv_Jy);
  for (int i = 0; i < 9; ++i) f(a.g[i], b.g[i]);
  for (int i = 0; i < 3; ++i) f(a.rotor_drag[i], b.rotor_drag[i]);
  f(a.half_rho_cda, b.half_rho_cda);
  for (int i = 0; i < 3; ++i)
    f(a.rotor_drag_w[i], b.rotor_drag_w[i]), f(a.parasitic[i], b.parasitic[i]);
  f(a.lift, b.lift);
  for (int s = 0; s < kMaxRotors; ++s) {
    for (int r = 0; r < 4; ++r) f(a.W[r][s], b.W[r][s]);
    f(a.active[s], b.active[s]);
  }
  f(a.w_min, b.w_min), f(a.w_max, b.w_max), f(a.h, b.h), f(a.half_h, b.half_h);
  f(a.sixth_h, b.sixth_h), f(a.decay, b.decay), f(a.mean_lin, b.mean_lin);
  f(a.mean_sq, b.mean_sq);
}

/// The rotors' wrench for speeds w: u_r = sum_s W[r][s] w_s^2 over the first N slots, and in
/// u[4] the sum of the speeds (the rotor model's drag grows with it; not computed, left as is,
/// with kRotor = false, whose body_derivative does not read it).
template <int N, bool kRotor = true, class T>
void wrench(const PlantCoefficients<T>& c, const T* w, T* u) {
  T w2[N];
  for (int s = 0; s < N; ++s) w2[s] = w[s] * w[s];
  for (int r = 0; r < 4; ++r) {
    T sum = c.W[r][0] * w2[0];
    for (int s = 1; s < N; ++s) sum += c.W[r][s] * w2[s];
    u[r] = sum;
  }
  if constexpr (kRotor) {
    T speeds = w[0];
    for (int s = 1; s < N; ++s) speeds += w[s];
    u[4] = speeds;
  }
}

/// The rigid body's derivative xd (13) at x (13) under the wrench u (thrust, l, m, n, and the
/// sum of the rotor speeds) in the wind (NED, 3).
/// kRotor = false leaves the rotor model's terms out (its coefficients are zero then, and the
/// numbers are the same bit for bit: the terms add exact zeros); a flight with the linear model
/// skips their work.
template <bool kRotor = true, class T>
void body_derivative(const PlantCoefficients<T>& c, const T* x, const T* u, const T* wind, T* xd) {
  const T &qw = x[6], &qx = x[7], &qy = x[8], &qz = x[9];
  // R_ib of the stage quaternion (unit to O(h^5); renormalised after each step).
  const T tx = 2.0 * qx, ty = 2.0 * qy, tz = 2.0 * qz;
  const T twx = tx * qw, twy = ty * qw, twz = tz * qw, txx = tx * qx, txy = ty * qx, txz = tz * qx,
          tyy = ty * qy, tyz = tz * qy, tzz = tz * qz;
  const T R00 = 1.0 - (tyy + tzz), R01 = txy - twz, R02 = txz + twy;
  const T R10 = txy + twz, R11 = 1.0 - (txx + tzz), R12 = tyz - twx;
  const T R20 = txz - twy, R21 = tyz + twx, R22 = 1.0 - (txx + tyy);
  // Drag on the air-relative velocity (environment.h), in the body frame: the linear model's
  // rotor drag -D v_rel_b, the rotor model's -(sum w) K v_rel_b, its parasitic drag
  // -c |v_rel| v_rel_b and its translational lift along -z; then the linear model's body drag
  // -1/2 rho CdA |v_rel| v_rel in NED. The model not flown has zero coefficients.
  const T ux = x[3] - wind[0], uy = x[4] - wind[1], uz = x[5] - wind[2];
  const T vbx = R00 * ux + R10 * uy + R20 * uz;
  const T vby = R01 * ux + R11 * uy + R21 * uz;
  const T vbz = R02 * ux + R12 * uy + R22 * uz;
  const T speed = sqrt_of(T(ux * ux + uy * uy + uz * uz));
  T bx, by, bz;
  if constexpr (kRotor) {
    bx = -(c.rotor_drag[0] + c.rotor_drag_w[0] * u[4] + c.parasitic[0] * speed) * vbx;
    by = -(c.rotor_drag[1] + c.rotor_drag_w[1] * u[4] + c.parasitic[1] * speed) * vby;
    bz = -(c.rotor_drag[2] + c.rotor_drag_w[2] * u[4] + c.parasitic[2] * speed) * vbz -
         c.lift * (vbx * vbx + vby * vby);
  } else {
    bx = -c.rotor_drag[0] * vbx;
    by = -c.rotor_drag[1] * vby;
    bz = -c.rotor_drag[2] * vbz;
  }
  const T k = -c.half_rho_cda * speed;
  const T fx = (R00 * bx + R01 * by + R02 * bz) + k * ux;
  const T fy = (R10 * bx + R11 * by + R12 * bz) + k * uy;
  const T fz = (R20 * bx + R21 * by + R22 * bz) + k * uz;
  // Eq. (6) and eq. (10): thrust along body -z, drag, gravity.
  xd[0] = x[3];
  xd[1] = x[4];
  xd[2] = x[5];
  xd[3] = (fx - R02 * u[0]) * c.inv_mass;
  xd[4] = (fy - R12 * u[0]) * c.inv_mass;
  xd[5] = (fz - R22 * u[0]) * c.inv_mass + c.gravity;
  // q' = 1/2 q (x) (0, omega).
  const T &p = x[10], &q = x[11], &r = x[12];
  xd[6] = -0.5 * (qx * p + qy * q + qz * r);
  xd[7] = 0.5 * (qw * p + qy * r - qz * q);
  xd[8] = 0.5 * (qw * q + qz * p - qx * r);
  xd[9] = 0.5 * (qw * r + qx * q - qy * p);
  // Eq. (12) (angular_acceleration).
  xd[10] = c.g[1] * p * q - c.g[2] * q * r + c.g[3] * u[1] + c.g[4] * u[3];
  xd[11] = c.g[5] * p * r - c.g[6] * (p * p - r * r) + u[2] * c.inv_Jy;
  xd[12] = c.g[7] * p * q - c.g[1] * q * r + c.g[4] * u[1] + c.g[8] * u[3];
}

/// One step of c.h (Plant::step): the motors exactly under the held command, the rigid body by
/// RK4 with the stage rotor speeds that make its Simpson weights exact for the mean of w^2,
/// then the quaternion renormalised. x: 13 + kMaxRotors values, cmd: kMaxRotors, wind: 3.
/// Only the first N rotor slots are computed (N at least the rotor count; the slots past it
/// stay zero): a slot past the rotor count adds W = 0 times a zero speed to the wrench, so any
/// such N gives the same numbers (a zero sum could at most change its sign), and fewer slots
/// less work (slot_count picks N).
template <int N, bool kRotor = true, class T>
void step(const PlantCoefficients<T>& c, T* x, const T* speed_cmd, const T* wind) {
  T w_full[N], w_half[N];
  for (int s = 0; s < N; ++s) {
    const T cmd = min_of(T(max_of(speed_cmd[s], c.w_min)), c.w_max) * c.active[s];
    const T& w0 = x[13 + s];
    const T d = w0 - cmd;
    w_full[s] = cmd + d * c.decay;
    const T mean_w2 = cmd * cmd + 2.0 * c.mean_lin * cmd * d + c.mean_sq * d * d;
    const T mid = (6.0 * mean_w2 - w0 * w0 - w_full[s] * w_full[s]) * 0.25;
    w_half[s] = sqrt_of(max_of(mid, 0.0));
  }
  T u0[5], uh[5], u1[5];
  wrench<N, kRotor>(c, x + 13, u0);
  wrench<N, kRotor>(c, w_half, uh);
  wrench<N, kRotor>(c, w_full, u1);
  T k1[13], k2[13], k3[13], k4[13], xs[13];
  body_derivative<kRotor>(c, x, u0, wind, k1);
  for (int i = 0; i < 13; ++i) xs[i] = x[i] + c.half_h * k1[i];
  body_derivative<kRotor>(c, xs, uh, wind, k2);
  for (int i = 0; i < 13; ++i) xs[i] = x[i] + c.half_h * k2[i];
  body_derivative<kRotor>(c, xs, uh, wind, k3);
  for (int i = 0; i < 13; ++i) xs[i] = x[i] + c.h * k3[i];
  body_derivative<kRotor>(c, xs, u1, wind, k4);
  for (int i = 0; i < 13; ++i) x[i] += c.sixth_h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  const T scale = inverse_norm(T(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]));
  for (int i = 6; i < 10; ++i) x[i] *= scale;
  for (int s = 0; s < N; ++s) x[13 + s] = w_full[s];
}

/// The N that step computes for n rotors: 4, 6 or kMaxRotors (the common airframes: the
/// fewer slots, the faster; measured 3% of a campaign's flight for a hexacopter at 6 not 8).
constexpr int slot_count(int n) { return n <= 4 ? 4 : n <= 6 ? 6 : kMaxRotors; }

/// step with N = slot_count(n): one compiled step per N, chosen at run time.
template <class F>
void with_slot_count(int n, F f) {
  switch (slot_count(n)) {
    case 4:
      return f(std::integral_constant<int, 4>{});
    case 6:
      return f(std::integral_constant<int, 6>{});
    default:
      return f(std::integral_constant<int, kMaxRotors>{});
  }
}

}  // namespace flatflight::sim::kernel
