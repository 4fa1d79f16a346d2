#pragma once
// Interface of a flat-output trajectory: anything that can be sampled at a time t, and, for the
// checks that must not miss a peak between samples, bounded over an interval of time.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/core/flat_output.h"
#include "flatflight/core/interval.h"

namespace flatflight {

/// Bounds of the flat output's derivatives over an interval of time: every sample in the
/// interval lies inside. The heading enters the maps only through its cosine and sine (a
/// heading along the velocity has them as v_n / |v_h|, v_e / |v_h| without an angle).
struct FlatOutputBox {
  IVec3 v_ned_mps, a_ned_mps2, j_ned_mps3, s_ned_mps4;
  Interval cos_psi, sin_psi, psi_rate_radps, psi_accel_radps2;
  /// The speed squared, |v|^2, over the interval where the trajectory bounds it directly
  /// (tighter than the norm of v_ned_mps's box, whose axes may peak at different times); else
  /// [0, inf] (the box's norm is the bound).
  Interval speed_sq_m2ps2{0.0, std::numeric_limits<double>::infinity()};
  /// The same for the horizontal acceleration squared, a_n^2 + a_e^2 (the tilt's).
  Interval horizontal_accel_sq_m2ps4{0.0, std::numeric_limits<double>::infinity()};
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Flat outputs and their analytic derivatives at time t_s [s]. Must not allocate.
  virtual FlatOutput sample(double t_s) const = 0;
  /// Natural period of the trajectory [s] (one lap); 0 for a trajectory with none (hover).
  virtual double period_s() const = 0;
  /// Bounds over [t0_s, t1_s] (t0_s <= t1_s) that tighten as the interval shrinks, or none
  /// (then the checks sample). Default: none.
  virtual std::optional<FlatOutputBox> enclose(double /*t0_s*/, double /*t1_s*/) const {
    return std::nullopt;
  }
  /// Times where the trajectory changes piece [s], sorted: enclosures are tightest within one.
  virtual std::vector<double> breakpoints_s() const { return {}; }
  /// A key that two trajectories share only when every sample of theirs is the same bit for bit
  /// (the type and every parameter the samples read, as bytes), for checks that keep results
  /// across trajectories built again from one configuration (FeasibilityCache); none where not
  /// known (the default): the samples themselves are compared then.
  virtual std::optional<std::string> identity() const { return std::nullopt; }
};

}  // namespace flatflight
