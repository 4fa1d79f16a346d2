#pragma once
// The heading that faces the direction of travel: psi = atan2(v_e, v_n), with
//   psi'  = (v_n a_e - v_e a_n) / q,            q = v_n^2 + v_e^2,
//   psi'' = ((v_n j_e - v_e j_n) q - (v_n a_e - v_e a_n) q') / q^2,   q' = 2 (v_n a_n + v_e a_e),
// continuous (unwrapped across south) wherever the horizontal speed is at least min_speed_mps.
// Where it is slower (the start, the end, a stop, a hold, a vertical climb) the velocity has no
// usable direction; there the heading is a quintic in time that joins the heading, its rate and
// its acceleration at both ends of the slow interval through the shorter turn (at the start and
// the end: from and to rest at the first and last direction of travel). A path that is never
// faster than min_speed_mps keeps heading psi0. So the heading is C2 everywhere; a short slow
// interval with a large turn asks for a large yaw rate, which the feasibility check reports
// (a hold_s at that waypoint gives the turn its time).
//
// The slow intervals and the crossings of south are found on 64 samples per segment, refined
// by bisection to 1e-12 s; a dip below min_speed_mps that begins and ends between two samples
// is not seen (then the heading follows the velocity through it, its rate large but finite).

#include <vector>

#include "flatflight/core/interval.h"
#include "flatflight/core/trajectory.h"

namespace flatflight {

class AlongPathHeading {
 public:
  /// position: the path (its heading ignored), pieces starting at knots_s (sorted, from 0 to
  /// its duration). psi0_rad: the heading of a path that never moves fast enough.
  /// Precondition: knots_s.size() >= 2, min_speed_mps > 0.
  AlongPathHeading(const Trajectory& position, const std::vector<double>& knots_s,
                   double min_speed_mps, double psi0_rad);
  /// Sets y's heading, heading rate and heading acceleration from its velocity, acceleration
  /// and jerk at y.t_s.
  void apply(FlatOutput& y) const;
  /// Sets box's heading bounds (cosine, sine, rate, acceleration) over [t0_s, t1_s] from its
  /// velocity, acceleration and jerk bounds (trajectory.h), across the pieces it spans.
  void enclose(double t0_s, double t1_s, FlatOutputBox& box) const;

 private:
  struct Piece {
    double t0_s = 0.0;
    bool blend = false;
    double offset_rad = 0.0;  ///< follow: added to atan2 (multiples of 2 pi)
    double duration_s = 0.0;  ///< blend: length of the interval
    double c[6] = {};         ///< blend: quintic coefficients in tau = (t - t0) / duration
  };
  std::vector<Piece> pieces_;
  double end_s_ = 0.0;
  double end_psi_rad_ = 0.0;
};

}  // namespace flatflight
