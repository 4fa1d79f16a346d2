#pragma once
// User-error channel: every exception flatflight throws for bad input derives from Error, and its
// message names the field or time, the offending value and what is allowed.

#include <stdexcept>
#include <string>

namespace flatflight {

/// Base of every exception thrown for bad user input.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration value or parameter struct broke one of its rules.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A trajectory asks for more than the vehicle can give (thrust, tilt) or passes a singularity
/// of the flatness map (free fall, roll of +-90 deg).
class InfeasibleTrajectoryError : public Error {
 public:
  using Error::Error;
  /// With the time scale that fixes it (FeasibilityReport::time_scale; infinity: none).
  InfeasibleTrajectoryError(const std::string& message, double time_scale)
      : Error(message), time_scale_(time_scale) {}
  /// 0 when unknown (a singular reference found elsewhere).
  double time_scale() const { return time_scale_; }

 private:
  double time_scale_ = 0.0;
};

/// The Riccati / LQR design could not be carried out (weights not definite, pair not
/// stabilizable, Hamiltonian with imaginary-axis eigenvalues).
class LqrError : public Error {
 public:
  using Error::Error;
};

}  // namespace flatflight
