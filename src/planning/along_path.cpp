#include "flatflight/planning/along_path.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "flatflight/core/assert.h"

namespace flatflight {
namespace {

constexpr int kSamplesPerSegment = 64;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Heading {
  double psi = 0.0, rate = 0.0, accel = 0.0;
};

// atan2 of the horizontal velocity and its two derivatives (header).
Heading velocity_heading(const FlatOutput& y) {
  const double vn = y.v_ned_mps.x(), ve = y.v_ned_mps.y();
  const double an = y.a_ned_mps2.x(), ae = y.a_ned_mps2.y();
  const double jn = y.j_ned_mps3.x(), je = y.j_ned_mps3.y();
  const double q = vn * vn + ve * ve;
  Heading h;
  h.psi = std::atan2(ve, vn);
  if (!(q > 1e-18)) return h;  // no direction: rate and acceleration 0, never NaN
  const double c = vn * ae - ve * an, dc = vn * je - ve * jn, dq = 2.0 * (vn * an + ve * ae);
  h.rate = c / q;
  h.accel = (dc * q - c * dq) / (q * q);
  return h;
}

double horizontal_speed(const FlatOutput& y) { return y.v_ned_mps.head<2>().norm(); }

// Bisection for the switch of pred between t0 (pred(t0) == p0) and t1.
template <class Pred>
double bisect(double t0, double t1, bool p0, Pred pred) {
  for (int i = 0; i < 60 && t1 - t0 > 1e-12; ++i) {
    const double tm = 0.5 * (t0 + t1);
    (pred(tm) == p0 ? t0 : t1) = tm;
  }
  return 0.5 * (t0 + t1);
}

}  // namespace

AlongPathHeading::AlongPathHeading(const Trajectory& position, const std::vector<double>& knots,
                                   double min_speed_mps, double psi0_rad) {
  FF_DEMAND(knots.size() >= 2 && min_speed_mps > 0.0);
  end_s_ = knots.back();
  auto fast = [&](double t) { return horizontal_speed(position.sample(t)) >= min_speed_mps; };
  auto east_positive = [&](double t) { return position.sample(t).v_ned_mps.y() >= 0.0; };
  // Events in time order: switches between slow and fast, and crossings of south while fast.
  struct Event {
    double t;
    bool to_fast, to_slow, crossing;
  };
  std::vector<Event> events;
  double t_prev = knots.front();
  bool f_prev = fast(t_prev), e_prev = east_positive(t_prev);
  for (std::size_t s = 0; s + 1 < knots.size(); ++s)
    for (int j = 1; j <= kSamplesPerSegment; ++j) {
      const double t = knots[s] + (knots[s + 1] - knots[s]) * j / kSamplesPerSegment;
      const bool f = fast(t), e = east_positive(t);
      if (f != f_prev) {
        const double tc = bisect(t_prev, t, f_prev, fast);
        events.push_back({tc, f, !f, false});
      } else if (f && e != e_prev) {
        const double tc = bisect(t_prev, t, e_prev, east_positive);
        if (position.sample(tc).v_ned_mps.x() < 0.0) events.push_back({tc, false, false, true});
      }
      t_prev = t;
      f_prev = f;
      e_prev = e;
    }
  // Quintic from (psi, rate, accel) a at t0 to b at t0 + h, in tau = (t - t0) / h.
  auto blend = [](double t0, double h, Heading a, Heading b) {
    Piece p;
    p.t0_s = t0;
    p.blend = true;
    p.duration_s = h;
    const double d = b.psi - a.psi, v0 = a.rate * h, v1 = b.rate * h, a0 = a.accel * h * h,
                 a1 = b.accel * h * h;
    p.c[0] = a.psi;
    p.c[1] = v0;
    p.c[2] = 0.5 * a0;
    p.c[3] = 10 * d - 6 * v0 - 4 * v1 - 1.5 * a0 + 0.5 * a1;
    p.c[4] = -15 * d + 8 * v0 + 7 * v1 + 1.5 * a0 - a1;
    p.c[5] = 6 * d - 3 * v0 - 3 * v1 - 0.5 * a0 + 0.5 * a1;
    return p;
  };
  auto heading_at = [&](double t, double offset) {
    Heading h = velocity_heading(position.sample(t));
    h.psi += offset;
    return h;
  };
  const bool fast_at_start = fast(knots.front());
  if (events.empty() && !fast_at_start) {  // never fast enough: a constant heading
    Piece p;
    p.blend = true;
    p.duration_s = 1.0;
    p.c[0] = psi0_rad;
    pieces_.push_back(p);
    end_psi_rad_ = psi0_rad;
    return;
  }
  double offset = 0.0, slow_since = knots.front();
  Heading slow_from{};  // heading where the slow interval began (unset at the start)
  bool slow = !fast_at_start, started = fast_at_start;
  if (fast_at_start) pieces_.push_back(Piece{knots.front(), false, 0.0, 0.0, {}});
  for (const Event& e : events) {
    if (e.crossing) {
      // atan2 jumps by -2 pi going from east-positive to east-negative while heading south.
      offset += position.sample(e.t + 1e-9).v_ned_mps.y() < 0.0 ? kTwoPi : -kTwoPi;
      pieces_.push_back(Piece{e.t, false, offset, 0.0, {}});
    } else if (e.to_slow) {
      slow_from = heading_at(e.t, offset);
      slow_since = e.t;
      slow = true;
    } else if (e.to_fast && slow) {
      const double raw = velocity_heading(position.sample(e.t)).psi;
      if (!started) {  // the first direction of travel: from rest at it
        offset = 0.0;
        const Heading b = heading_at(e.t, offset);
        pieces_.push_back(blend(slow_since, e.t - slow_since, Heading{b.psi, 0.0, 0.0}, b));
        started = true;
      } else {  // the shorter turn from where the slow interval began
        offset = std::round((slow_from.psi - raw) / kTwoPi) * kTwoPi;
        pieces_.push_back(blend(slow_since, e.t - slow_since, slow_from, heading_at(e.t, offset)));
      }
      pieces_.push_back(Piece{e.t, false, offset, 0.0, {}});
      slow = false;
    }
  }
  if (slow) {  // to rest at the last direction of travel
    pieces_.push_back(blend(slow_since, std::max(end_s_ - slow_since, 1e-9), slow_from,
                            Heading{slow_from.psi, 0.0, 0.0}));
    end_psi_rad_ = slow_from.psi;
  } else {
    end_psi_rad_ = heading_at(end_s_, offset).psi;
  }
}

void AlongPathHeading::apply(FlatOutput& y) const {
  y.psi_rate_radps = 0.0;
  y.psi_accel_radps2 = 0.0;
  if (y.t_s >= end_s_ && !(pieces_.size() == 1 && pieces_[0].blend)) {
    y.psi_rad = end_psi_rad_;
    return;
  }
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), y.t_s,
                             [](double t, const Piece& p) { return t < p.t0_s; });
  const Piece& p = it == pieces_.begin() ? pieces_.front() : *(it - 1);
  if (!p.blend) {
    const Heading h = velocity_heading(y);
    y.psi_rad = h.psi + p.offset_rad;
    y.psi_rate_radps = h.rate;
    y.psi_accel_radps2 = h.accel;
    return;
  }
  const double tau = std::clamp((y.t_s - p.t0_s) / p.duration_s, 0.0, 1.0), h = p.duration_s;
  const double* c = p.c;
  y.psi_rad = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
  y.psi_rate_radps =
      (c[1] + tau * (2 * c[2] + tau * (3 * c[3] + tau * (4 * c[4] + tau * 5 * c[5])))) / h;
  y.psi_accel_radps2 =
      (2 * c[2] + tau * (6 * c[3] + tau * (12 * c[4] + tau * 20 * c[5]))) / (h * h);
}

namespace {
struct HeadingBox {
  Interval cos_psi, sin_psi, rate, accel;
};
HeadingBox hull(const HeadingBox& a, const HeadingBox& b) {
  return {flatflight::hull(a.cos_psi, b.cos_psi), flatflight::hull(a.sin_psi, b.sin_psi),
          flatflight::hull(a.rate, b.rate), flatflight::hull(a.accel, b.accel)};
}
HeadingBox at_rest(double psi) {
  return {Interval(std::cos(psi)), Interval(std::sin(psi)), Interval(0.0), Interval(0.0)};
}
}  // namespace

void AlongPathHeading::enclose(double t0, double t1, FlatOutputBox& box) const {
  std::optional<HeadingBox> out;
  const auto add = [&](const HeadingBox& h) { out = out ? hull(*out, h) : h; };
  const bool still = pieces_.size() == 1 && pieces_[0].blend;
  if (t1 >= end_s_ && !still) add(at_rest(end_psi_rad_));
  const double hi = still ? t1 : std::min(t1, end_s_);
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const Piece& p = pieces_[i];
    const double p_end = i + 1 < pieces_.size() ? pieces_[i + 1].t0_s : end_s_;
    const double a = i == 0 ? t0 : std::max(t0, p.t0_s), b = std::min(hi, p_end);
    if (a > b) continue;  // a box touching a piece's end takes both pieces (a hull: safe)
    if (!p.blend) {
      // The velocity heading of the header over the box: cos and sin as v_n / |v_h| and
      // v_e / |v_h|, the rate c / q and the acceleration (c' q - c q') / q^2.
      const Interval vn = box.v_ned_mps[0], ve = box.v_ned_mps[1];
      const Interval an = box.a_ned_mps2[0], ae = box.a_ned_mps2[1];
      const Interval jn = box.j_ned_mps3[0], je = box.j_ned_mps3[1];
      const Interval q = sq(vn) + sq(ve);
      if (!(q.lo > 1e-18)) {
        add({Interval(-1.0, 1.0), Interval(-1.0, 1.0), Interval::entire(), Interval::entire()});
        continue;
      }
      const Interval speed = sqrt(q);
      const Interval c = vn * ae - ve * an, dc = vn * je - ve * jn;
      const Interval dq = Interval(2.0) * (vn * an + ve * ae);
      add({vn / speed, ve / speed, c / q, (dc * q - c * dq) / sq(q)});
      continue;
    }
    // A blend: the quintic and its two derivatives over the part of tau in the box.
    const double h = p.duration_s;
    const double u0 = std::clamp((a - p.t0_s) / h, 0.0, 1.0);
    const double u1 = std::clamp((b - p.t0_s) / h, 0.0, 1.0);
    const std::array<double, 6> c0 = {p.c[0], p.c[1], p.c[2], p.c[3], p.c[4], p.c[5]};
    const std::array<double, 6> c1 = {p.c[1], 2 * p.c[2], 3 * p.c[3], 4 * p.c[4], 5 * p.c[5], 0};
    const std::array<double, 6> c2 = {2 * p.c[2], 6 * p.c[3], 12 * p.c[4], 20 * p.c[5], 0, 0};
    const Interval psi = polynomial_range(c0, 6, u0, u1);
    add({cos(psi), sin(psi), polynomial_range(c1, 5, u0, u1) / Interval(h),
         polynomial_range(c2, 4, u0, u1) / Interval(h * h)});
  }
  if (!out) out = at_rest(end_psi_rad_);
  box.cos_psi = out->cos_psi;
  box.sin_psi = out->sin_psi;
  box.psi_rate_radps = out->rate;
  box.psi_accel_radps2 = out->accel;
}

}  // namespace flatflight
