#pragma once
// Checks, before a flight, that the feed-forward of a trajectory stays inside the vehicle's
// limits (thrust, tilt, yaw rate, roll and pitch rates and, when the rotors are known, every
// rotor's speed through the full flatness map and the mixer's allocation: rotor_limits.h) and
// away from the flatness map's singularities.

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

/// Limits of a path beyond the vehicle's (a planner's): NaN where there is none.
struct PathLimits {
  double max_speed_mps = std::numeric_limits<double>::quiet_NaN();        ///< |v| [m/s]
  double max_accel_mps2 = std::numeric_limits<double>::quiet_NaN();       ///< |a| [m/s^2]
  double max_body_rate_radps = std::numeric_limits<double>::quiet_NaN();  ///< |omega_b| [rad/s]
  /// Fraction of each rotor's speed range kept free at both ends for the feedback, in
  /// [0, 0.5): the path's rotor speeds must stay in [w_min + m dw, w_max - m dw].
  double rotor_margin = 0.1;
  /// Empty when valid (each limit NaN or > 0, the margin in range), else a message naming
  /// the key (prefix + name).
  std::string validate(const std::string& prefix = "trajectory.") const;
};

struct FeasibilityViolation {
  double t_s = 0.0;      ///< first time the limit is broken [s]
  std::string limit;     ///< which limit: "max_thrust_N", "min_thrust_N", "max_tilt_rad",
                         ///< "max_yaw_rate_radps", "max_speed_mps", "max_accel_mps2",
                         ///< "max_body_rate_radps", "max_roll_pitch_rate_radps",
                         ///< "max_rotor_speed_radps", "min_rotor_speed_radps",
                         ///< "free fall", "roll singularity"
  double value = 0.0;    ///< the value the trajectory needs there
  double allowed = 0.0;  ///< the limit
  std::string message() const;
};

/// Samples the feed-forward on [t0_s, t1_s] every dt_s and returns the first violation, if any.
std::optional<FeasibilityViolation> find_infeasibility(const Trajectory& trajectory,
                                                       const VehicleParams& vehicle, double t0_s,
                                                       double t1_s, double dt_s);

/// The peak of one limited quantity of the feed-forward over the sampled interval, in the
/// unit of the configuration key that sets its limit.
struct QuantityPeak {
  std::string quantity;  ///< "thrust (largest)", "thrust (smallest)", "tilt", "yaw rate", ...
  std::string key;       ///< the key that sets the limit, e.g. "vehicle.max_tilt_deg"
  std::string unit;      ///< "N", "deg", "rad/s", "m/s"
  double peak = 0.0;     ///< largest (for "smallest": least) value needed
  double t_s = 0.0;      ///< when [s]
  double limit = 0.0;    ///< NaN when the vehicle sets no limit on it
  bool floor = false;    ///< the limit is a least value (smallest thrust, slowest rotor)
  /// What no instant of the interval exceeds (for a floor: goes below), proven from the
  /// trajectory's bounds (Trajectory::enclose); NaN for a trajectory that has none (sampled).
  double bound = std::numeric_limits<double>::quiet_NaN();
  bool within() const;
};

/// Every peak, and the fix: flying the trajectory k times slower (t -> t / k: speeds / k,
/// accelerations / k^2) scales the needed thrust and tilt exactly as computed from each
/// sample's acceleration (u = a / k^2 - g e3), and speed and acceleration as 1/k and 1/k^2,
/// so the smallest k >= 1 from which on every slower flight fits is found exactly for these;
/// the yaw and body rates and the rotors (which depend on k through the attitude too) are then
/// found by bisection on the time-scaled feed-forward, and the result is checked on the
/// time-scaled samples.
///
/// A trajectory with bounds (Trajectory::enclose: planned paths) is then checked between the
/// samples too, not sampled: each quantity is bounded over boxes of time by the full flatness
/// map in interval arithmetic (full_feed_forward_box), seeded at its breakpoints (one box per
/// segment, however short) and halved wherever a bound exceeds the best sample by more than
/// 1e-4 of the peak; the peak reported is the best sample found, attained, and QuantityPeak::
/// bound what no instant exceeds. When the bounds break a limit the samples did not, the fix
/// is found again: the samples' factor grown by 1e-4, 2e-4, 4e-4, ... of itself until the
/// bounds of the slowed path prove every limited quantity within its limit (to 1e-4 of the
/// limit; there the quantities without a limit are not bounded). A trajectory without
/// bounds (the closed-form ones) is exact at the sampled instants only.
struct FeasibilityReport {
  std::vector<QuantityPeak> peaks;
  std::optional<FeasibilityViolation> singular;  ///< free fall or roll singularity, if any
  /// k >= 1 as above (1 when feasible); infinity when no slower flight fits (hover itself
  /// needs more thrust than the vehicle has, or the path is singular).
  double time_scale = 1.0;
  /// The boxes of time the bounds between the samples took (0 for a trajectory without bounds):
  /// the check's cost, a few per segment for a plan at its limits.
  long boxes = 0;
  bool feasible() const;
  /// A table of the peaks, limits and the fix, one line each.
  std::string table() const;
  /// One sentence for an error: the worst peak and the fix.
  std::string summary() const;
};

FeasibilityReport feasibility_report(const Trajectory& trajectory, const VehicleParams& vehicle,
                                     double t0_s, double t1_s, double dt_s,
                                     const PathLimits& limits = {});

/// feasibility_report's verdict and fix alone, for a planner that needs no peaks: 1 when it is
/// feasible, else its time_scale (> 1, or infinity): the same to the bit, but where a peak is
/// beyond its limit by less than 1e-4 of it (the bounds' resolution: the report may find it,
/// this need not). Verdict first: a trajectory with bounds is first bounded until every limited
/// quantity is proven within its limit plus 1e-4 of it (the quantities without a limit not
/// bounded, no samples but the boxes' midpoints, stopping at the first sample beyond a limit);
/// only a path not proven so is sampled, and its fix found as the report's. A plan at its limits
/// takes a few boxes per segment (a 50-waypoint plan at its rotors' limits: 59 boxes for 48
/// segments); boxes, when given, receives how many it took (FeasibilityReport::boxes).
double feasible_time_scale(const Trajectory& trajectory, const VehicleParams& vehicle, double t0_s,
                           double t1_s, double dt_s, const PathLimits& limits = {},
                           long* boxes = nullptr);

/// feasibility_report for checks that mostly repeat (the flights of a campaign: one trajectory,
/// one believed vehicle, or one trajectory for many drawn vehicles): the last report is given
/// again when every input is the same, bit for bit: the vehicle's mass, gravity, inertia, limits
/// and rotors, the interval, the path limits and the trajectory's samples. Two trajectory
/// objects built from the same configuration are the same trajectory when they have the same
/// Trajectory::identity (then the samples are not taken again); without one (planned paths)
/// their samples are compared. With the same samples and gravity but
/// another vehicle, what the maps give that depends on the gravity alone (the attitude, the
/// rates and their derivatives: most of a check's cost) is kept from the last check and only
/// the thrusts, torques and rotor speeds are redone, to the same bits as feasibility_report.
/// Keeps the samples and that (about 300 bytes each) for the next check, at most kMaxSamples of
/// them (30 MB; a check of more is computed as feasibility_report does, uncached). Not
/// thread-safe: one per thread.
class FeasibilityCache {
 public:
  static constexpr long kMaxSamples = 100000;  ///< a 1000 s flight checked at 100 Hz
  FeasibilityCache();
  ~FeasibilityCache();
  FeasibilityCache(FeasibilityCache&&) noexcept;
  FeasibilityCache& operator=(FeasibilityCache&&) noexcept;
  const FeasibilityReport& report(const Trajectory& trajectory, const VehicleParams& vehicle,
                                  double t0_s, double t1_s, double dt_s,
                                  const PathLimits& limits = {});
  /// How many reports were given again (for tests and benchmarks).
  std::size_t reused() const { return reused_; }

 private:
  struct Kept;
  std::unique_ptr<Kept> kept_;
  std::size_t reused_ = 0;
};

/// Throws InfeasibleTrajectoryError with the report's summary (the peak, its time, the limit
/// in the unit of its key, and the time scale that fixes it).
void check_feasible(const Trajectory& trajectory, const VehicleParams& vehicle, double t0_s,
                    double t1_s, double dt_s, const PathLimits& limits = {});
/// The same through a cache (nullptr: none).
void check_feasible(FeasibilityCache* cache, const Trajectory& trajectory,
                    const VehicleParams& vehicle, double t0_s, double t1_s, double dt_s);

}  // namespace flatflight
