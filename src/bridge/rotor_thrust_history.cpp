#include "flatflight/bridge/rotor_thrust_history.h"

#include <cmath>

#include "flatflight/core/assert.h"

namespace flatflight::bridge {
namespace {

struct Advance {
  double rotor;     // k_r after h
  double integral;  // int_0^h k_r dt
};

// k_r from k0 under k_s held for h: k_s + (k0 - k_s) e^{-h/tau}, and its integral.
Advance advance(double k0, double k_s, double h, double tau) {
  if (!(tau > 0.0)) return {k_s, k_s * h};
  const double decay = std::exp(-h / tau);
  return {k_s + (k0 - k_s) * decay, k_s * h + (k0 - k_s) * tau * (1.0 - decay)};
}

}  // namespace

RotorThrustHistory::RotorThrustHistory(double tau_s, double delay_s, double horizon_s)
    : tau_s_(tau_s), delay_s_(delay_s), horizon_s_(horizon_s) {
  FF_DEMAND(std::isfinite(tau_s) && tau_s >= 0.0 && std::isfinite(delay_s) && delay_s >= 0.0 &&
            std::isfinite(horizon_s) && horizon_s >= 0.0);
}

void RotorThrustHistory::sent(double t_s, double fraction) {
  if (!records_.empty() && t_s < records_.back().t_s) records_.clear();
  if (records_.empty()) {
    // The rotors are taken as settled on the first value.
    records_.push_back({t_s, fraction, fraction, 0.0});
    return;
  }
  const Record& last = records_.back();
  const Advance a = advance(last.rotor, last.sent, t_s - last.t_s, tau_s_);
  records_.push_back({t_s, fraction, a.rotor, last.integral + a.integral});
  // Kept: what a window of horizon_s ending now, shifted back by L, can reach.
  const double oldest = t_s - delay_s_ - horizon_s_ - 1e-9;
  while (records_.size() > 2 && records_[1].t_s <= oldest) records_.pop_front();
}

double RotorThrustHistory::integral_at(double t_s) const {
  std::size_t i = records_.size() - 1;
  while (i > 0 && records_[i].t_s > t_s) --i;
  const Record& r = records_[i];
  return r.integral + advance(r.rotor, r.sent, t_s - r.t_s, tau_s_).integral;
}

double RotorThrustHistory::mean(double t_a_s, double t_b_s) const {
  const double a = t_a_s - delay_s_, b = t_b_s - delay_s_;
  if (records_.empty() || !(b > a) || a < records_.front().t_s) return -1.0;
  return (integral_at(b) - integral_at(a)) / (b - a);
}

}  // namespace flatflight::bridge
