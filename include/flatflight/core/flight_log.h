#pragma once
// A flight's log at the control rate and its statistics: what `fly` records of the simulated
// vehicle and `offboard` of a real (or simulated) one over MAVLink, in one format (log.csv).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "flatflight/core/command.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/types.h"

namespace flatflight {

constexpr int kMaxRotors = 8;
/// A vector over rotors, fixed capacity (no heap).
using RotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;

/// One logged sample at the control rate.
struct LogRow {
  double t_s = 0.0;
  ControlState x_ref = ControlState::Zero();  ///< reference (p, v, psi wrapped)
  ControlState x = ControlState::Zero();      ///< true (fly) or measured (offboard) state
  EulerAngles attitude;                       ///< true (fly) or measured (offboard) attitude
  Vec3 omega_b_radps = Vec3::Zero();
  Command command;
  RotorVector rotor_speed_radps;
  Vec4 error = Vec4::Zero();  ///< (north, east, down [m], heading [rad]) true minus reference
  std::uint32_t flags = 0;
  bool mixer_saturated = false;
};

struct AxisStats {
  double north = 0.0, east = 0.0, down = 0.0, norm3d = 0.0;
};

/// The errors after metrics_end_s: the hover that follows a planned path, apart from it.
struct AfterMetricsStats {
  AxisStats rms_error_m;
  AxisStats max_abs_error_m;
  double max_abs_heading_error_rad = 0.0;
  std::size_t samples = 0;  ///< 0: the statistics ran to the end of the flight
};

struct FlightSummary {
  double metrics_start_s = 0.0;  ///< the statistics below (but the whole-flight maxima) start here
  /// ... and end here (NaN: at the end of the flight); the rows after it go to after_end.
  double metrics_end_s = std::numeric_limits<double>::quiet_NaN();
  AxisStats rms_error_m;
  AxisStats max_abs_error_m;
  /// Largest error from t = 0 on: the start transient the settled statistics leave out.
  AxisStats max_abs_error_whole_flight_m;
  double rms_heading_error_rad = 0.0;
  double max_abs_heading_error_rad = 0.0;
  double max_speed_mps = 0.0;
  double max_tilt_rad = 0.0;
  double thrust_min_N = 0.0, thrust_max_N = 0.0;
  double saturated_fraction = 0.0;  ///< fraction of control steps with any command saturation
  double wall_time_s = 0.0;
  double realtime_factor = 0.0;
  double flown_s = 0.0;
  std::size_t samples = 0;  ///< samples counted in the statistics
  AfterMetricsStats after_end;
};

/// The statistics of FlightSummary row by row, without keeping the rows (a flight's summary
/// with logging off, a campaign's fast path). summarize() is this over a log.
class SummaryAccumulator {
 public:
  /// Rows from metrics_start_s to metrics_end_s (NaN: every later row) in the statistics, the
  /// rows after metrics_end_s in after_end.
  explicit SummaryAccumulator(double metrics_start_s,
                              double metrics_end_s = std::numeric_limits<double>::quiet_NaN());
  void add(const LogRow& row);
  /// The statistics of the rows added so far (wall time and flown time left to the caller).
  FlightSummary result() const;

 private:
  double t0_, t1_;
  FlightSummary s_;
  double sn_ = 0.0, se_ = 0.0, sd_ = 0.0, s3_ = 0.0, sh_ = 0.0;
  double an_ = 0.0, ae_ = 0.0, ad_ = 0.0, a3_ = 0.0;  ///< after_end's sums of squares
  std::size_t saturated_ = 0;
};

/// Statistics of the log rows with t in [metrics_start_s, metrics_end_s], the rows after it
/// apart, and the whole-flight maxima.
FlightSummary summarize(const std::vector<LogRow>& log, double metrics_start_s,
                        double metrics_end_s = std::numeric_limits<double>::quiet_NaN());

}  // namespace flatflight
