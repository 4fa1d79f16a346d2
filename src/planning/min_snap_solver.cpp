#include "flatflight/planning/min_snap_solver.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "flatflight/core/assert.h"

namespace flatflight {
namespace {

using Mat3 = Eigen::Matrix3d;
using Block = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, 4>;

// j! / (j - k)!: the factor of d^k/dtau^k tau^j.
double falling(int j, int k) {
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= j - i;
  return k > j ? 0.0 : f;
}

// H (end values T^k p^(k), k = 0..3 at tau = 0 then at tau = 1, from the coefficients), its
// inverse, and M = H^-T Q H^-1 with Q_jl = integral_0^1 (tau^j)'''' (tau^l)'''' dtau.
struct Septic {
  Eigen::Matrix<double, 8, 8> H_inv, M;
  Eigen::Matrix<double, 8, 8> at0, at1;  // d^k/dtau^k of tau^j at tau = 0 and 1
  Septic() {
    Eigen::Matrix<double, 8, 8> H = Eigen::Matrix<double, 8, 8>::Zero(), Q = H;
    for (int k = 0; k < 4; ++k)
      for (int j = k; j < 8; ++j) {
        H(k, j) = j == k ? falling(j, k) : 0.0;
        H(4 + k, j) = falling(j, k);
      }
    for (int j = 4; j < 8; ++j)
      for (int l = 4; l < 8; ++l) Q(j, l) = falling(j, 4) * falling(l, 4) / (j + l - 7);
    H_inv = H.inverse();
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 8; ++j) {
        at0(k, j) = j == k ? falling(j, k) : 0.0;
        at1(k, j) = falling(j, k);
      }
    M = H_inv.transpose() * Q * H_inv;
  }
};
const Septic kSeptic;

// x^(k - 3.5) for k = 0..7, from one square root (pow() dominated the solve's time).
std::array<double, 8> half_powers(double x) {
  std::array<double, 8> p{};
  p[0] = 1.0 / (x * x * x * std::sqrt(x));
  for (std::size_t k = 1; k < 8; ++k) p[k] = p[k - 1] * x;
  return p;
}

}  // namespace

SegmentCoeffs septic_end_values(const SegmentCoeffs& c, bool at_end) {
  return (at_end ? kSeptic.at1 : kSeptic.at0) * c;
}

double septic_derivative(const SegmentCoeffs& c, int column, int k, double tau) {
  static const auto table = [] {
    std::array<std::array<double, 8>, 8> f{};  // [k][j] = j! / (j - k)!
    for (int kk = 0; kk < 8; ++kk)
      for (int j = 0; j < 8; ++j)
        f[static_cast<std::size_t>(kk)][static_cast<std::size_t>(j)] = falling(j, kk);
    return f;
  }();
  const auto& f = table[static_cast<std::size_t>(k)];
  double v = 0.0;
  for (int j = 7; j >= k; --j) v = v * tau + f[static_cast<std::size_t>(j)] * c(j, column);
  return v;
}

namespace {
// The solve's scratch vectors, kept between solves on a thread: allocated anew, a 1,000-segment
// solve's half megabyte came from the kernel each time (the heap grown and trimmed back, about
// 200 page faults per solve, as much time as the arithmetic). Paths longer than
// kKeptScratchSegments get scratch of their own, so that a thread does not hold a long path's
// memory for good.
struct Workspace {
  std::vector<double> tau;
  std::vector<Mat3> D, U, D0, D_inv, W;
  std::vector<Block> r, r0, residual;
};
}  // namespace

MinSnapSolution solve_min_snap(const std::vector<MinSnapKnot>& knots,
                               const std::vector<double>& T) {
  thread_local Workspace kept;
  Workspace own;
  Workspace& ws = T.size() <= kKeptScratchSegments ? kept : own;
  const std::size_t m = T.size();
  FF_DEMAND(m >= 1 && knots.size() == m + 1);
  const Eigen::Index d = knots.front().value.cols();
  FF_DEMAND(d >= 1 && d <= 4);
  FF_DEMAND(knots.front().fixed == (std::array<bool, 3>{true, true, true}));
  FF_DEMAND(knots.back().fixed == (std::array<bool, 3>{true, true, true}));
  // tau_n: the shorter neighbouring segment of knot n.
  std::vector<double>& tau = ws.tau;
  tau.resize(m + 1);
  for (std::size_t n = 0; n <= m; ++n) {
    FF_DEMAND(knots[n].value.cols() == d);
    tau[n] = std::min(n > 0 ? T[n - 1] : T[0], n < m ? T[n] : T[m - 1]);
    FF_DEMAND(tau[n] > 0.0 && std::isfinite(tau[n]));
  }
  // Unknowns z_n(k - 1) = tau_n^(k - 3.5) p^(k) at knot n. Segment i's scaled end values are
  // s~ = T^-3.5 s: positions times T^-3.5, z_i times (tau_i / T_i)^(3.5 - k) at the start,
  // z_{i+1} times (tau_{i+1} / T_i)^(3.5 - k) at the end; J_i = s~^T M s~.
  auto factors = [&](double tau_n, double Ti) {
    const auto p = half_powers(Ti / tau_n);  // (tau / T)^(3.5 - k) = (T / tau)^(k - 3.5)
    return Eigen::Vector3d(p[1], p[2], p[3]);
  };
  std::vector<Mat3>&D = ws.D, &U = ws.U;
  D.assign(m + 1, Mat3::Zero());
  U.assign(m, Mat3::Zero());
  std::vector<Block>& r = ws.r;
  r.assign(m + 1, Block::Zero(3, d));
  const auto& M = kSeptic.M;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d fa = factors(tau[i], T[i]), fb = factors(tau[i + 1], T[i]);
    const double fp = half_powers(T[i])[0];
    const Mat3 Maa = M.block<3, 3>(1, 1), Mbb = M.block<3, 3>(5, 5), Mab = M.block<3, 3>(1, 5);
    D[i] += fa.asDiagonal() * Maa * fa.asDiagonal();
    D[i + 1] += fb.asDiagonal() * Mbb * fb.asDiagonal();
    U[i] += fa.asDiagonal() * Mab * fb.asDiagonal();
    const auto p0 = knots[i].value.row(0), p1 = knots[i + 1].value.row(0);
    r[i] -= fa.asDiagonal() * (M.block<3, 1>(1, 0) * p0 + M.block<3, 1>(1, 4) * p1) * fp;
    r[i + 1] -= fb.asDiagonal() * (M.block<3, 1>(5, 0) * p0 + M.block<3, 1>(5, 4) * p1) * fp;
  }
  // Fixed derivatives: move their columns to the right-hand side (first, with the blocks as
  // assembled), then make their rows and columns identity rows.
  auto fixed_z = [&](std::size_t n, int k) {
    return Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, 4>(
        knots[n].value.row(k) * half_powers(tau[n])[static_cast<std::size_t>(k)]);
  };
  for (std::size_t n = 0; n <= m; ++n)
    for (int k = 1; k <= 3; ++k) {
      if (!knots[n].fixed[static_cast<std::size_t>(k - 1)]) continue;
      const auto z = fixed_z(n, k);
      r[n] -= D[n].col(k - 1) * z;
      if (n > 0) r[n - 1] -= U[n - 1].col(k - 1) * z;
      if (n < m) r[n + 1] -= U[n].row(k - 1).transpose() * z;
    }
  for (std::size_t n = 0; n <= m; ++n)
    for (int k = 1; k <= 3; ++k) {
      if (!knots[n].fixed[static_cast<std::size_t>(k - 1)]) continue;
      D[n].row(k - 1).setZero();
      D[n].col(k - 1).setZero();
      D[n](k - 1, k - 1) = 1.0;
      if (n > 0) U[n - 1].col(k - 1).setZero();
      if (n < m) U[n].row(k - 1).setZero();
      r[n].row(k - 1) = fixed_z(n, k);
    }
  // Block Cholesky: D'_n = D_n - U_{n-1}^T D'_{n-1}^-1 U_{n-1}, kept factored, then forward and
  // back substitution, then one step of iterative refinement on the residual of the original
  // system.
  MinSnapSolution out;
  ws.D0 = D;
  ws.r0 = r;
  const std::vector<Mat3>& D0 = ws.D0;
  std::vector<Mat3>& D_inv = ws.D_inv;  // D'_n^-1, from its Cholesky factor (proves D'_n > 0)
  std::vector<Mat3>& W = ws.W;          // D'_n^-1 U_n
  D_inv.resize(m + 1);
  W.resize(m);
  for (std::size_t n = 0; n <= m; ++n) {
    if (n > 0) D[n] -= U[n - 1].transpose() * W[n - 1];
    const Eigen::LLT<Mat3> L(D[n]);
    if (L.info() != Eigen::Success) return out;
    D_inv[n] = L.solve(Mat3::Identity());
    if (n < m) W[n] = D_inv[n] * U[n];
  }
  auto substitute = [&](std::vector<Block>& x) {
    for (std::size_t n = 0; n <= m; ++n) {
      if (n > 0) x[n] -= U[n - 1].transpose() * x[n - 1];
      x[n] = D_inv[n] * x[n];
    }
    for (std::size_t n = m; n-- > 0;) x[n] -= W[n] * x[n + 1];
  };
  substitute(r);
  std::vector<Block>& residual = ws.residual;
  residual = ws.r0;
  for (std::size_t n = 0; n <= m; ++n) {
    residual[n] -= D0[n] * r[n];
    if (n < m) residual[n] -= U[n] * r[n + 1];
    if (n > 0) residual[n] -= U[n - 1].transpose() * r[n - 1];
  }
  substitute(residual);
  for (std::size_t n = 0; n <= m; ++n) r[n] += residual[n];
  // r[n] is z_n. Back to coefficients: s_k = T^k p^(k) = T^k tau^(3.5 - k) z.
  out.coeffs.resize(m);
  out.cost_gradient.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    Eigen::Matrix<double, 8, Eigen::Dynamic, Eigen::ColMajor, 8, 4> s(8, d);
    s.row(0) = knots[i].value.row(0);
    s.row(4) = knots[i + 1].value.row(0);
    // T^k tau^(3.5 - k) = (T / tau)^(k - 3.5) T^3.5.
    const auto ha = half_powers(T[i] / tau[i]), hb = half_powers(T[i] / tau[i + 1]);
    const double t35 = 1.0 / half_powers(T[i])[0];
    for (int k = 1; k <= 3; ++k) {
      const auto K = static_cast<std::size_t>(k);
      s.row(k) = r[i].row(k - 1) * (ha[K] * t35);
      s.row(4 + k) = r[i + 1].row(k - 1) * (hb[K] * t35);
    }
    out.coeffs[i] = kSeptic.H_inv * s;
    const double w = 1.0 / (t35 * t35);
    out.cost += w * (s.transpose() * kSeptic.M * s).trace();
    // H_i at tau = 0, from the coefficients: p^(k) = k! c_k / T^k.
    const SegmentCoeffs& c = out.coeffs[i];
    double inv_T[8] = {1.0};
    for (int k = 1; k < 8; ++k) inv_T[k] = inv_T[k - 1] / T[i];
    double h = 0.0;
    for (Eigen::Index col = 0; col < d; ++col) {
      auto der = [&](int k) { return falling(k, k) * c(k, col) * inv_T[k]; };
      h += -der(4) * der(4) + 2.0 * (der(7) * der(1) - der(6) * der(2) + der(5) * der(3));
    }
    out.cost_gradient[i] = h;
  }
  out.ok = true;
  return out;
}

}  // namespace flatflight
