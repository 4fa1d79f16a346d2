#pragma once
// Motion-capture measurement of the controller's 7-state (and attitude): white Gaussian noise on
// position, velocity and attitude (seeded), delivered after a fixed latency.

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "flatflight/core/rotation.h"
#include "flatflight/core/types.h"

namespace flatflight::sim {

/// Defaults when enabled (scenario "paper"): Motion Analysis systems resolve markers to well
/// under 1 mm; velocity comes from differencing at 100 Hz (about 1 cm/s noise); attitude from a
/// marker constellation to about 0.3 deg; 20 ms from capture to the vehicle (processing and the
/// radio link of a MikroKopter-era setup).
struct MotionCaptureParams {
  bool enabled = false;
  double position_sigma_m = 0.0005;   ///< [m]
  double velocity_sigma_mps = 0.01;   ///< [m/s]
  double attitude_sigma_rad = 0.005;  ///< [rad]
  double latency_s = 0.02;            ///< [s]
  std::string validate() const;
};

struct Measurement {
  ControlState x = ControlState::Zero();  ///< (p [m], v [m/s], psi [rad]), NED
  EulerAngles attitude;                   ///< [rad]
};

class MotionCapture {
 public:
  /// physics_dt_s: the period at which push() is called.
  MotionCapture(const MotionCaptureParams& p, double physics_dt_s, std::uint64_t seed);
  /// Stores the true state of this physics step (converted to a Measurement only on read);
  /// the attitude as the plant's state holds it, q_ib as (w, x, y, z).
  void push(const Vec3& p_ned_m, const Vec3& v_ned_mps, const Eigen::Vector4d& q_ib_wxyz);
  /// The measurement the controller sees now: the state latency_s ago, plus noise.
  Measurement read();

 private:
  MotionCaptureParams p_;
  struct Sample {
    Vec3 p, v;
    Eigen::Vector4d q_wxyz;
  };
  std::vector<Sample> buffer_;  ///< ring buffer, sized once at construction
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::size_t delay_steps_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace flatflight::sim
