#include "flatflight/core/flight_log.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flatflight/core/position_controller.h"

namespace flatflight {
namespace {
// The largest |error| per axis and in 3-D.
void add_max(const Vec3& e, AxisStats& max) {
  max.north = std::max(max.north, std::abs(e.x()));
  max.east = std::max(max.east, std::abs(e.y()));
  max.down = std::max(max.down, std::abs(e.z()));
  max.norm3d = std::max(max.norm3d, e.norm());
}
// The squared error per axis and in 3-D, summed.
void add_squares(const Vec3& e, double& n, double& east, double& d, double& norm3d) {
  n += e.x() * e.x();
  east += e.y() * e.y();
  d += e.z() * e.z();
  norm3d += e.squaredNorm();
}
}  // namespace

SummaryAccumulator::SummaryAccumulator(double metrics_start_s, double metrics_end_s)
    : t0_(metrics_start_s),
      t1_(std::isnan(metrics_end_s) ? std::numeric_limits<double>::infinity() : metrics_end_s) {
  s_.thrust_min_N = std::numeric_limits<double>::infinity();
  s_.thrust_max_N = -std::numeric_limits<double>::infinity();
  s_.metrics_start_s = metrics_start_s;
  s_.metrics_end_s = metrics_end_s;
}

void SummaryAccumulator::add(const LogRow& r) {
  FlightSummary& s = s_;
  const Vec3 e = r.error.head<3>();
  add_max(e, s.max_abs_error_whole_flight_m);
  if (r.t_s < t0_ - 1e-9) return;
  if (r.t_s > t1_ + 1e-9) {
    AfterMetricsStats& a = s.after_end;
    ++a.samples;
    add_squares(e, an_, ae_, ad_, a3_);
    add_max(e, a.max_abs_error_m);
    a.max_abs_heading_error_rad = std::max(a.max_abs_heading_error_rad, std::abs(r.error(3)));
    return;
  }
  ++s.samples;
  add_squares(e, sn_, se_, sd_, s3_);
  sh_ += r.error(3) * r.error(3);
  add_max(e, s.max_abs_error_m);
  s.max_abs_heading_error_rad = std::max(s.max_abs_heading_error_rad, std::abs(r.error(3)));
  s.max_speed_mps = std::max(s.max_speed_mps, r.x.segment<3>(3).norm());
  const double tilt = tilt_rad(r.attitude.roll_rad, r.attitude.pitch_rad);
  s.max_tilt_rad = std::max(s.max_tilt_rad, tilt);
  s.thrust_min_N = std::min(s.thrust_min_N, r.command.thrust_N);
  s.thrust_max_N = std::max(s.thrust_max_N, r.command.thrust_N);
  if ((r.flags & (kThrustSaturated | kTiltSaturated | kYawRateSaturated)) || r.mixer_saturated)
    ++saturated_;
}

FlightSummary SummaryAccumulator::result() const {
  FlightSummary s = s_;
  if (s.samples == 0) s.thrust_min_N = s.thrust_max_N = 0.0;
  if (s.samples > 0) {
    const double n = static_cast<double>(s.samples);
    s.rms_error_m = {std::sqrt(sn_ / n), std::sqrt(se_ / n), std::sqrt(sd_ / n),
                     std::sqrt(s3_ / n)};
    s.rms_heading_error_rad = std::sqrt(sh_ / n);
    s.saturated_fraction = static_cast<double>(saturated_) / n;
  }
  if (s.after_end.samples > 0) {
    const double n = static_cast<double>(s.after_end.samples);
    s.after_end.rms_error_m = {std::sqrt(an_ / n), std::sqrt(ae_ / n), std::sqrt(ad_ / n),
                               std::sqrt(a3_ / n)};
  }
  return s;
}

FlightSummary summarize(const std::vector<LogRow>& log, double t0, double t1) {
  SummaryAccumulator a(t0, t1);
  for (const LogRow& r : log) a.add(r);
  return a.result();
}

}  // namespace flatflight
