#pragma once
// Velocity from motion capture, which measures poses only (VRPN's Pos_Quat; Vicon and Motive
// stream no velocity): per axis, a Kalman filter on position, velocity and acceleration with
// white jerk (the nearly-constant-acceleration model; Bar-Shalom, Li and Kirubarajan,
// "Estimation with Applications to Tracking and Navigation", 6.2.3). Between samples dt apart
//   x = [p, v, a],  F = [1 dt dt^2/2; 0 1 dt; 0 0 1],  H = [1 0 0],  R = noise_m^2,
//   Q = q [dt^5/20 dt^4/8 dt^3/6; dt^4/8 dt^3/3 dt^2/2; dt^3/6 dt^2/2 dt],  q = jerk_noise^2.
// A turn is an acceleration the model carries: on a 9 m/s^2 circle at 100 Hz with 0.5 mm of
// noise, 0.037 m/s rms of velocity error with the default jerk_noise (0.015 m/s of noise at
// rest), where a constant-velocity model did no better than 0.10 m/s rms at any of its noise
// settings (measured when this was written).
// The body rates come from consecutive attitudes, omega_b = 2 log(q_prev^-1 q) / dt.
// A sample no newer than the last, or more than max_gap_s after it, starts the filter again.

#include <Eigen/Geometry>
#include <cstddef>
#include <string>

#include "flatflight/core/types.h"

namespace flatflight::mocap {

struct PoseFilterParams {
  double noise_m = 0.0005;  ///< position noise of a sample [m]
  double jerk_noise = 4.0;  ///< the jerk's white-noise density [m/s^3 / sqrt(Hz)]
  double max_gap_s = 0.25;  ///< a longer gap starts again [s]
  /// The rule broken ("key = value is not allowed: ..." with the keys under prefix), or empty.
  std::string validate(const std::string& prefix = "") const;
};

struct FilteredPose {
  double time_s = 0.0;
  Vec3 p_m = Vec3::Zero();
  Vec3 v_mps = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 omega_b_radps = Vec3::Zero();
  bool velocity_valid = false;  ///< after the second sample
};

class PoseFilter {
 public:
  explicit PoseFilter(const PoseFilterParams& p = {});
  /// One sample at time_s (any frame: the filter is per axis). Returns the state after it.
  const FilteredPose& push(double time_s, const Vec3& p_m, const Eigen::Quaterniond& q);
  const FilteredPose& state() const { return state_; }
  std::size_t restarts() const { return restarts_; }

 private:
  PoseFilterParams p_;
  FilteredPose state_;
  bool started_ = false;
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();  // the same for every axis (same H, R, Q)
  Vec3 a_ = Vec3::Zero();                        // the acceleration per axis
  std::size_t restarts_ = 0;
};

}  // namespace flatflight::mocap
