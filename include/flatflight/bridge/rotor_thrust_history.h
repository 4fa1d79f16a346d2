#pragma once
// The thrust the rotors made, reconstructed from the thrust sent: what the hover-throttle
// estimator (thrust_model.h) must compare a measured acceleration with. Two corrections the
// sent value alone misses, each large at race speed:
// - the motors' lag: the rotors' fraction k_r follows the sent k_s as a first-order system,
//     k_r' = (k_s - k_r) / tau,
//   solved exactly over each interval with k_s held (a setpoint is held until the next);
// - the state's delay: a state stamped t shows the vehicle of t - L (a motion-capture latency
//   the autopilot does not predict away), so its acceleration is set against the thrust of the
//   window [t_a - L, t_b - L], not [t_a, t_b].
// Kept as the running integral C(t) = int k_r dt at each sent setpoint; the window's mean is
// (C(t_b - L) - C(t_a - L)) / (t_b - t_a), C interpolated exactly between records. Memory is
// bounded: records older than the longest window asked for are dropped.

#include <deque>

namespace flatflight::bridge {

class RotorThrustHistory {
 public:
  /// tau_s: the motors' time constant (0: no lag); delay_s: L; horizon_s: the longest window
  /// mean() is asked for. Precondition (FF_DEMAND): all >= 0 and finite.
  RotorThrustHistory(double tau_s, double delay_s, double horizon_s);

  /// The fraction sent at t_s, held from then on. Times must not decrease (an earlier one
  /// restarts the history).
  void sent(double t_s, double fraction);
  /// The rotors' mean fraction over the state window [t_a_s, t_b_s] (each shifted back by L),
  /// or a negative number when the history does not cover it.
  double mean(double t_a_s, double t_b_s) const;
  void clear() { records_.clear(); }

 private:
  struct Record {
    double t_s;       // a setpoint's time
    double sent;      // the fraction sent then, held until the next record
    double rotor;     // k_r at t_s
    double integral;  // C(t_s)
  };
  // C(t) for t at or after the first record (extrapolated past the last with its held value).
  double integral_at(double t_s) const;
  double tau_s_, delay_s_, horizon_s_;
  std::deque<Record> records_;
};

}  // namespace flatflight::bridge
