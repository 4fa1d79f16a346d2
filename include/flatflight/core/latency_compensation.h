#pragma once
// Latency compensation for any position controller: the measurement that arrives at t is
// L seconds old, so it is moved forward by what the reference did in those L seconds,
//   x_pred = x_meas + x_r(t) - x_r(t - L)
// (positions, velocities and the unwrapped heading). Tracking well, the delayed measurement is
// x_r(t - L) + e, and the controller sees x_r(t) + e: the delay no longer looks like a
// tracking error (at 10 m/s, 20 ms is 0.2 m). What the reference cannot predict, a disturbance
// during the last L seconds, still arrives late. L is the sum of the measurement latency and
// the command latency the user knows of; L = 0 passes the measurement through unchanged.
// A measured attitude (step_with_attitude) is turned by the reference's own rotation over L,
// R_meas R_r(t - L)^T R_r(t), with R_r the attitude of the full flatness map.

#include <memory>

#include "flatflight/core/position_controller.h"
#include "flatflight/core/trajectory.h"

namespace flatflight {

class LatencyCompensatedController final : public PositionController {
 public:
  /// Takes ownership of inner; reference must outlive this. Throws ConfigError unless
  /// 0 <= latency_s <= 1 (a second of prediction is far beyond what the reference can tell).
  LatencyCompensatedController(std::unique_ptr<PositionController> inner,
                               const Trajectory& reference, double latency_s,
                               double gravity_mps2 = 9.80665);
  ControlOutput step(double t_s, const ControlState& x) override;
  ControlOutput step_with_attitude(double t_s, const ControlState& x,
                                   const EulerAngles& attitude) override;
  void reset() override { inner_->reset(); }
  void report_actuator_saturation(bool s) override { inner_->report_actuator_saturation(s); }
  double latency_s() const { return latency_s_; }

 private:
  /// x moved by what the reference did between `then` (t - L) and `now` (t).
  static ControlState predicted(const ControlState& x, const FlatOutput& now,
                                const FlatOutput& then);
  std::unique_ptr<PositionController> inner_;
  const Trajectory& reference_;
  double latency_s_;
  double gravity_mps2_;
};

}  // namespace flatflight
