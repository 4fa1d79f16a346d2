#pragma once
// Interface of a flat-output trajectory: anything that can be sampled at a time t.

#include "flatflight/core/flat_output.h"

namespace flatflight {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Flat outputs and their analytic derivatives at time t_s [s]. Must not allocate.
  virtual FlatOutput sample(double t_s) const = 0;
  /// Natural period of the trajectory [s] (one lap); 0 for a trajectory with none (hover).
  virtual double period_s() const = 0;
};

}  // namespace flatflight
