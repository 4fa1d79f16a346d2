#!/usr/bin/env bash
# Seeded mutations: applies each bug below to the sources, one at a time, rebuilds the fast
# tests (the GoogleTest binaries), runs them and reports whether a test caught the bug. Every
# listed mutation must be caught. A developer tool, not part of CI (about 40 minutes here).
# Usage: bash scripts/mutate.sh [BUILD_DIR]   (the sources are restored after each mutation;
# do not edit or build the tree while it runs: run it in a clone to keep working)
# MUTATE_ONLY=a,b runs only the mutations whose name contains a or b.
# MUTATE_CHECK=1 builds nothing and checks only that every mutation still applies (each
# original text occurs exactly once): scripts/lint.sh runs it, so a change that moves a mutated
# line cannot leave its mutation behind unnoticed.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build-mutate}"
if [ -z "${MUTATE_CHECK:-}" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLATFLIGHT_BUILD_PYTHON=OFF \
    -DFLATFLIGHT_BUILD_BENCHMARKS=OFF -DFLATFLIGHT_BUILD_APP=OFF >/dev/null
  cmake --build "$BUILD" -j "$(nproc)" >/dev/null
fi
python3 - "$BUILD" <<'PY'
import os, subprocess, sys, pathlib
build = sys.argv[1]
# (name, [(file, original text, mutated text), ...]); each original must occur exactly once.
MUTATIONS = [
  ("bounds: the sum of squares without the degree-2n weights", [
    ("include/flatflight/core/interval.h", "    sum /= C[2 * n][k];\n", "")]),
  ("bounds: the speed from the velocity's box alone (its corner)", [
    ("src/core/feasibility.cpp",
     "  ub[6] = std::min(norm(y.v_ned_mps).hi, std::sqrt(y.speed_sq_m2ps2.hi));",
     "  ub[6] = norm(y.v_ned_mps).hi;")]),
  ("bounds: the tilt from the acceleration's box alone (its corner)", [
    ("src/core/full_flatness_map.cpp",
     "std::sqrt(std::min((sq(a[0]) + sq(a[1])).hi, y.horizontal_accel_sq_m2ps4.hi))",
     "std::sqrt((sq(a[0]) + sq(a[1])).hi)")]),
  ("bounds: the horizontal acceleration's coefficients from the speed's (k = 0 for k = 1)", [
    ("include/flatflight/core/interval.h",
     "      for (std::size_t i = 0; i + k <= n; ++i) bernstein[k][i] = b[i] * scale;",
     "      for (std::size_t i = 0; i + k <= n; ++i) bernstein[k][i] = b[i] * (k == 0 ? scale : 1.0);")]),
  ("bounds: a slowed path keeps its speed bound (not divided by k^2)", [
    ("src/core/feasibility.cpp",
     "    b->speed_sq_m2ps2 = Interval(1.0 / (k_ * k_)) * b->speed_sq_m2ps2;\n", "")]),
  ("planning: the corridor's position from the wrong column (east read as north)", [
    ("src/planning/min_snap_trajectory.cpp",
     "  return {septic_derivative(c, 0, 0, tau), septic_derivative(c, 1, 0, tau),",
     "  return {septic_derivative(c, 1, 0, tau), septic_derivative(c, 1, 0, tau),")]),
  ("planning: a time before the start read in the first segment's polynomial, not at rest", [
    ("src/planning/min_snap_trajectory.cpp", "  if (!(t > 0.0)) return {0, 0.0};",
     "  if (std::isnan(t)) return {0, 0.0};")]),
  ("offboard: hover thrust armed on the ground before the mission", [
    ("include/flatflight/offboard/offboard_client.h",
     "  static constexpr double kGroundThrustFraction = 0.2;",
     "  static constexpr double kGroundThrustFraction = 1.0;")]),
  ("offboard: lifted off only when the estimate has risen, not by the thrust", [
    ("src/offboard/offboard_client.cpp",
     "              (above_hover_since_s_ >= 0.0 &&\n               s.time_s - above_hover_since_s_ >= kLiftOffThrust_s))) {",
     "              false)) {")]),
  ("offboard: the landed state trusted once armed (PX4 reads a hover thrust as in air)", [
    ("src/offboard/offboard_client.cpp", "  return ground_start_ || landed_by_autopilot();",
     "  return landed_by_autopilot();")]),
  ("offboard: lifted off at arming, before the estimate has risen or thrust lifted it", [
    ("src/offboard/offboard_client.cpp", "             (s.x(2) < ground_down_m_ - kLiftOff_m ||",
     "             (true ||")]),
  ("sitl: the land detector by ground contact alone", [
    ("include/flatflight/sitl/simulated_autopilot.h",
     "  static constexpr double kLowThrustFraction = 0.3;",
     "  static constexpr double kLowThrustFraction = 1e9;")]),
  ("vrpn: a message's padding to 8 bytes left out", [
    ("src/mocap/vrpn_protocol.cpp", "std::size_t padded(std::size_t n) { return (n + 7) / 8 * 8; }",
     "std::size_t padded(std::size_t n) { return n; }")]),
  ("vrpn: the quaternion read in VRPN's order taken as (w, x, y, z)", [
    ("src/mocap/vrpn_protocol.cpp",
     "  pose.q_world_body = Eigen::Quaterniond(w / norm, x / norm, y / norm, z / norm);",
     "  pose.q_world_body = Eigen::Quaterniond(x / norm, y / norm, z / norm, w / norm);")]),
  ("vrpn: any major version's cookie accepted", [
    ("src/mocap/vrpn_protocol.cpp", "constexpr std::size_t kMajorPrefix = 14;",
     "constexpr std::size_t kMajorPrefix = 11;")]),
  ("vrpn: poses of every sender taken, not the tracker's", [
    ("src/mocap/vrpn_protocol.cpp",
     "if (!pose || decoder_.sender_name(m->sender) != tracker_ || pose->sensor != sensor_) {",
     "if (!pose || pose->sensor != sensor_) {")]),
  ("vrpn server: the connect-back request ignored", [
    ("src/mocap/vrpn_tracker_server.cpp", "    if (!(in >> host >> port) || port < 1024",
     "    if (true || !(in >> host >> port) || port < 1024")]),
  ("vrpn server: a client of another version kept", [
    ("src/mocap/vrpn_tracker_server.cpp", "      if (c.decoder.failed()) drop(c);",
     "      if (c.decoder.failed() && false) drop(c);")]),
  ("pose filter: a constant-velocity model (the acceleration never updated)", [
    ("src/mocap/pose_filter.cpp", "    a_(i) = x(2);", "    a_(i) = 0.0;")]),
  ("pose filter: body rates in the world's axes", [
    ("src/mocap/pose_filter.cpp", "  Eigen::Quaterniond dq = state_.q.conjugate() * q;",
     "  Eigen::Quaterniond dq = q * state_.q.conjugate();")]),
  ("pose filter: no restart after a gap", [
    ("src/mocap/pose_filter.cpp", "if (!started_ || !(dt > 0.0) || dt > p_.max_gap_s) {",
     "if (!started_ || !(dt > 0.0)) {")]),
  ("frames: Motive's y_up with east -z", [
    ("src/bridge/frame_adapters.cpp",
     '      return make_frame_adapter(axis("+x"), axis("+y"), axis("+x"), axis("+y"));',
     '      return make_frame_adapter(axis("-x"), axis("+y"), axis("-x"), axis("+y"));')]),
  ("offboard: vision forwarded to PX4 as MOCAP, which EKF2 does not read", [
    ("src/bridge/autopilot_dialect.cpp", "    o.estimator_type = kEstimatorVision;",
     "    o.estimator_type = kEstimatorMocap;")]),
  ("offboard: the forwarded stamp without the motion capture's latency", [
    ("src/offboard/offboard_client.cpp", "const double ours = now - t_start_ - p_.mocap.latency_s;",
     "const double ours = now - t_start_;")]),
  ("offboard: the autopilot's states flown beside the motion capture", [
    ("src/offboard/offboard_client.cpp", "  if (p_.mocap.enabled()) return;\n  VehicleState state = *s;",
     "  VehicleState state = *s;")]),
  ("offboard: motion-capture poses not held to the stamps' order", [
    ("src/offboard/offboard_client.cpp",
     "      mocap_order_.take(stamp, now) != StampOrder::Verdict::kTaken) {",
     "      false) {")]),
  ("offboard: nothing forwarded to the estimator", [
    ("src/offboard/offboard_client.cpp", "if (heard_ && p_.mocap.forward && now - t_forward_",
     "if (false && heard_ && p_.mocap.forward && now - t_forward_")]),
  ("sitl: vision fused with ev_ctrl 0", [
    ("src/sitl/simulated_autopilot.cpp", "  if (p_.ev_ctrl == 0 || !p.allFinite() || measured_.empty()) {",
     "  if (!p.allFinite() || measured_.empty()) {")]),
  ("sitl: ODOMETRY of estimator_type MOCAP fused", [
    ("src/sitl/simulated_autopilot.cpp", "    if (o->estimator_type > kEstimatorVio ||",
     "    if (o->estimator_type > kEstimatorMocap ||")]),
  ("sitl: a vision pose placed at its arrival whatever its stamp", [
    ("src/sitl/simulated_autopilot.cpp", "  if (!timesync_converged()) return t_;",
     "  if (true) return t_;")]),
  ("offboard: any TIMESYNC rate believed, a jumped clock's too", [
    ("src/offboard/offboard_client.cpp", "if (rate >= kMinClockRate && rate <= kMaxClockRate) {",
     "if (std::isfinite(rate)) {")]),
  ("offboard: a state's stamp mapped to our clock with the vehicle's clock rate inverted", [
    ("src/offboard/offboard_client.cpp", "(s->time_s - sync_theirs_) / stats_.clock_rate",
     "(s->time_s - sync_theirs_) * stats_.clock_rate")]),
  ("offboard: the TIMESYNC offset the middle of the round trip less the vehicle's clock", [
    ("src/offboard/offboard_client.cpp", "stats_.clock_offset_s = theirs - ours;",
     "stats_.clock_offset_s = ours - theirs;")]),
  ("offboard: a slow TIMESYNC round trip maps the clocks too", [
    ("src/offboard/offboard_client.cpp", "if (rtt > quickest + kRttSlack_s) return;",
     "if (rtt > quickest + 100.0) return;")]),
  ("config: the trajectory's writer spells speed_mps again beside its row", [
    ("src/io/config_trajectory.cpp", 'w.field(kSpeed.name, t.waypoints.speed_mps, "");',
     'w.field("speed_mps", t.waypoints.speed_mps, "");')]),
  ("config: samples named circle's row in the trajectory's type table", [
    ("src/io/config_trajectory.cpp", '{TrajectoryConfig::Type::kWaypoints, true, "samples"}',
     '{TrajectoryConfig::Type::kCircle, true, "samples"}')]),
  ("lqr: the PBH test of a complex mode reads a middle singular value of the real form", [
    ("src/core/lqr.cpp", "singularValues()(2 * n - 1);", "singularValues()(n - 1);")]),
  ("campaign: flights.csv read back with the max 3-D error from the next column", [
    ("src/campaign/campaign_report.cpp",
     "    s.max_abs_error_m = {num(k + 4), num(k + 5), num(k + 6), num(k + 7)};",
     "    s.max_abs_error_m = {num(k + 4), num(k + 5), num(k + 6), num(k + 8)};")]),
  ("frame adapters: the body's right axis taken as forward x down (a left axis)", [
    ("src/bridge/frame_adapters.cpp", "  a.R_body_frd.col(1) = d.cross(f);",
     "  a.R_body_frd.col(1) = f.cross(d);")]),
  ("mixer: the yaw moment never scaled into the rotors' band", [
    ("src/sim/mixer.cpp", "  out.yaw_scale = largest_scale(f, f_y, f_min_, f_max_);",
     "  out.yaw_scale = 1.0;")]),
  ("frame adapters: east taken as up x north (a reflected world)", [
    ("src/bridge/frame_adapters.cpp", "  a.R_ned_world.row(1) = n.cross(u).transpose();",
     "  a.R_ned_world.row(1) = u.cross(n).transpose();")]),
  ("thrust-first mixer: the collective not clamped into the rotors' band", [
    ("src/sim/mixer.cpp", "    f = f_T.cwiseMax(f_min_).cwiseMin(f_max_);", "    f = f_T;")]),
  ("quaternion loop: the roll-rate setpoint's tilt term with the yaw coupling's sign flipped", [
    ("src/core/tilt_prioritized_attitude.cpp", "2.0 * k_tilt * (w * x - y * z) / n",
     "2.0 * k_tilt * (w * x + y * z) / n")]),
  ("campaign: a refused draw drawn again with the same numbers", [
    ("src/campaign/campaign_spec.cpp", "stream_of(p.key) ^ mix64(static_cast<std::uint64_t>(attempt))",
     "stream_of(p.key) ^ mix64(static_cast<std::uint64_t>(0 * attempt))")]),
  ("campaign: every axis of a scaled vector scaled by the first axis's base", [
    ("src/campaign/campaign_spec.cpp", "      if (dist.scale_base) x *= p.base[a];",
     "      if (dist.scale_base) x *= p.base[0];")]),
  ("hover estimator: started at the hover throttle, not its thrust fraction on the curve", [
    ("src/offboard/offboard_client.cpp", "  e.initial_hover_fraction = c.fraction(c.hover_throttle());",
     "  e.initial_hover_fraction = c.hover_throttle();")]),
  ("offboard: the start distance measured in the horizontal plane only", [
    ("src/offboard/offboard_client.cpp", "  const double distance = (first - start.p_ned_m).norm();",
     "  const double distance = (first - start.p_ned_m).head<2>().norm();")]),
  ("offboard: the pilot's arm wait cut to the commands' timeout", [
    ("src/offboard/offboard_client.cpp", "(arm_ ? p_.command_timeout_s : p_.arm_wait_s)",
     "(arm_ ? p_.command_timeout_s : std::min(p_.arm_wait_s, p_.command_timeout_s))")]),
  ("MAVLink 2: an all-zero payload truncated to length 0", [
    ("src/bridge/mavlink_frame.cpp", "  while (len > 1 && payload[len - 1] == 0) --len;",
     "  while (len > 0 && payload[len - 1] == 0) --len;")]),
  ("corridor insertion: an inserted heading the average of the numbers (across +-pi the long way)", [
    ("src/planning/waypoint_planner.cpp",
     "if (a && b) c.psi_rad = *a + 0.5 * std::remainder(*b - *a, 2.0 * std::numbers::pi);",
     "if (a && b) c.psi_rad = 0.5 * (*a + *b);")]),
  ("state join: the shorter turn rounded down (a negative turn goes the long way)", [
    ("src/planning/state_join.cpp",
     "psi_offset_ = -two_pi * std::round((to.psi_rad - from.psi_rad) / two_pi);",
     "psi_offset_ = -two_pi * std::floor((to.psi_rad - from.psi_rad) / two_pi);")]),
  ("PX4's heading rate: the body yaw rate sent unconverted at bank", [
    ("src/bridge/autopilot_dialect.cpp", "  return c_tilt > 0.1 ? r / c_tilt : r;", "  return r;")]),
  ("PX4's heading rate: r divided by the roll's cosine only", [
    ("src/bridge/autopilot_dialect.cpp", "  const double c_tilt = std::cos(roll) * std::cos(pitch);",
     "  const double c_tilt = std::cos(roll) + 0.0 * pitch;")]),
  ("frame adapters: body rates through the body matrix instead of its transpose", [
    ("include/flatflight/bridge/frame_adapters.h", "    return R_body_frd.transpose() * omega_body_radps;",
     "    return R_body_frd * omega_body_radps;")]),
  ("yaw-rate limit: a negative rate clamped to the positive limit", [
    ("src/core/command_limits.cpp", "  return std::copysign(v.max_yaw_rate_radps, r);",
     "  return v.max_yaw_rate_radps;")]),
  ("quaternion loop: the yaw error through the tilt gain", [
    ("src/core/tilt_prioritized_attitude.cpp", "2.0 * k_yaw * (w >= 0.0 ? 1.0 : -1.0) * z / n",
     "2.0 * k_tilt * (w >= 0.0 ? 1.0 : -1.0) * z / n")]),
  ("airmode: the collective not shifted down near full thrust", [
    ("src/sim/mixer.cpp", "      f -= down * per_newton;", "      f -= 0.0 * down * per_newton;")]),
  ("config: maps below the second level replaced whole instead of merged", [
    ("src/io/config.cpp", "      merge_into(dst[key], kv.second, source);",
     "      for (const auto& k2 : kv.second) dst[key][k2.first.Scalar()] = YAML::Clone(k2.second);")]),
  ("config: the inertia not recomputed when only the arm changes", [
    ("src/io/config_vehicle.cpp",
     'const bool reshaped =\n      s.has("mass_kg") || s.has("airframe") || s.has("arm_length_m") || s.has("rotors");',
     'const bool reshaped = s.has("mass_kg") || s.has("airframe") || s.has("rotors");')]),
  ("config: an arm alone lays out a quad instead of the preset's airframe", [
    ("src/io/config_vehicle.cpp", "    v.airframe.rotors = sim::rotor_layout(airframe, arm);",
     '    v.airframe.rotors = sim::rotor_layout(s.has("airframe") ? airframe : "quad_x", arm);')]),
  ("campaign: every axis of a vector's uniform draw from the same number", [
    ("src/campaign/campaign_spec.cpp", "x = lo + (hi - lo) * rng.uniform(base_counter);",
     "x = lo + (hi - lo) * rng.uniform(0);")]),
  ("campaign: a truncated normal redrawn with the same number", [
    ("src/campaign/campaign_spec.cpp", "rng.normal(base_counter / 2 + k)", "rng.normal(base_counter / 2)")]),
  ("campaign: a normal redrawn only below its low bound (clamped above)", [
    ("src/campaign/campaign_spec.cpp",
     "((!std::isnan(lo) && x < lo) || (!std::isnan(hi) && x > hi))", "(!std::isnan(lo) && x < lo)")]),
  ("campaign: log-uniform drawn uniform in the value", [
    ("src/campaign/campaign_spec.cpp",
     "std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * rng.uniform(base_counter))",
     "lo + (hi - lo) * rng.uniform(base_counter)")]),
  ("campaign: the last choice never drawn", [
    ("src/campaign/campaign_spec.cpp", "const std::size_t k = std::min(i, n - 1);",
     "const std::size_t k = i % std::max<std::size_t>(n - 1, 1);")]),
  ("campaign: the percentile's nearest rank rounded down", [
    ("src/campaign/campaign_report.cpp", "std::ceil(p / 100.0 * static_cast<double>(v.size()))",
     "std::floor(p / 100.0 * static_cast<double>(v.size()))")]),
  ("campaign: flights.csv's rms north and east written in each other's columns", [
    ("src/campaign/campaign_report.cpp", "s.rms_error_m.north,\n                       s.rms_error_m.east,",
     "s.rms_error_m.east,\n                       s.rms_error_m.north,")]),
  ("minimum-snap: the kept scratch not cleared between solves", [
    ("src/planning/min_snap_solver.cpp", "  D.assign(m + 1, Mat3::Zero());", "  D.resize(m + 1);")]),
  ("campaign: a pass whose law cannot fly the base's output refused instead of flown as compare flies it", [
    ("src/campaign/batch_runner.cpp", "      o.push_back(std::move(fallback));", "      (void)fallback;")]),
  ("yaw reaction torque sign flipped in plant, mixer and rotor wrench", [
    ("src/sim/plant.cpp", "-r.spin * a.km_Nm_per_radps2", "r.spin * a.km_Nm_per_radps2"),
    ("src/sim/mixer.cpp", "-r.spin * km_over_kf", "r.spin * km_over_kf"),
    ("src/sim/mixer.cpp", "wrench(3) += -r.spin", "wrench(3) += r.spin")]),
  ("rotor drag applied in NED instead of the body frame", [
    ("src/sim/environment.cpp", "R_ib * (-p.rotor_drag_b_Nspm.cwiseProduct(v_rel_b))",
     "-p.rotor_drag_b_Nspm.cwiseProduct(v_rel)")]),
  ("gyroscopic term's sign in the attitude controller", [
    ("src/sim/attitude_controller.cpp", "rate_sp - w)) + w.cross(Jw)", "rate_sp - w)) - w.cross(Jw)")]),
  ("minimum-snap: the end values rebuilt with the start's time scale: a wrong optimum", [
    ("src/planning/min_snap_solver.cpp",
     "s.row(4 + k) = r[i + 1].row(k - 1) * (hb[K] * t35);",
     "s.row(4 + k) = r[i + 1].row(k - 1) * (ha[K] * t35);")]),
  ("minimum-snap: a fixed derivative not moved to the neighbour's right-hand side", [
    ("src/planning/min_snap_solver.cpp",
     "if (n > 0) r[n - 1] -= U[n - 1].col(k - 1) * z;", "(void)z;")]),
  ("minimum-snap: the jerk's Hessian instead of the snap's (C4 instead of C6)", [
    ("src/planning/min_snap_solver.cpp",
     "Q(j, l) = falling(j, 4) * falling(l, 4) / (j + l - 7);",
     "Q(j, l) = falling(j, 3) * falling(l, 3) / (j + l - 5);")]),
  ("minimum-snap: the cost gradient's p6 term with the wrong sign", [
    ("src/planning/min_snap_solver.cpp", "- der(6) * der(2)", "+ der(6) * der(2)")]),
  ("along_path: the unwrap across south the wrong way", [
    ("src/planning/along_path.cpp", "? kTwoPi : -kTwoPi;", "? -kTwoPi : kTwoPi;")]),
  ("along_path: heading acceleration with the quotient rule's sign flipped", [
    ("src/planning/along_path.cpp", "h.accel = (dc * q - c * dq)", "h.accel = (dc * q + c * dq)")]),
  ("full flatness map: p' with the wrong sign of q r", [
    ("src/core/full_flatness_map.cpp", "2.0 * c_dot * p) / c + q * r;", "2.0 * c_dot * p) / c - q * r;")]),
  ("full flatness map: r' without its A' term", [
    ("src/core/full_flatness_map.cpp", "psi_dot * C_dot - r * A_dot) / A;\n\n  out.omega_b_radps = Vec3", "psi_dot * C_dot) / A;\n\n  out.omega_b_radps = Vec3")]),
  ("full flatness map: the torque without the gyroscopic term", [
    ("src/core/full_flatness_map.cpp", "  return J * omega_dot + omega.cross(J * omega);",
     "  return J * omega_dot;")]),
  ("latency compensation predicting backwards", [
    ("src/core/latency_compensation.cpp", "  return x + shift;", "  return x - shift;")]),
  ("feasibility fix: thrust and tilt scale as 1/k instead of 1/k^2", [
    ("src/core/feasibility.cpp", "double k = s_star >= 1.0 ? 1.0 : 1.0 / std::sqrt(s_star);",
     "double k = s_star >= 1.0 ? 1.0 : 1.0 / s_star;")]),
  ("model mismatch direction reversed", [
    ("src/sim/simulator.cpp", "body.mass_kg * (1.0 + mismatch.mass_fraction)",
     "body.mass_kg * (1.0 - mismatch.mass_fraction)")]),
  ("integrator sign in the tracking controller", [
    ("src/core/tracking_controller.cpp", "- K2_ * integral_", "+ K2_ * integral_")]),
  ("RK4 middle stage at w(h/2) (Simpson's rule on w^2)", [
    ("src/sim/plant_kernel.h",
     "w_half[s] = sqrt_of(max_of(mid, 0.0));", "w_half[s] = cmd + d * sqrt_of(c.decay);")]),
  ("heading integrator winds up through yaw-rate saturation", [
    ("src/core/tracking_controller.cpp", "if (memory_.integrating_heading()) De(3)", "De(3)")]),
  ("small-angle clamps set no flags", [
    ("src/core/tracking_controller.cpp", "if (v < lo || v > hi) out.flags |= flag;", "(void)flag;")]),
  ("motion-capture latency ignored", [
    ("src/sim/motion_capture.cpp", "const std::size_t back = std::min(delay_steps_,", "const std::size_t back = 0 * std::min(delay_steps_,")]),
  ("pid_ff without its feed-forward", [
    ("src/core/pid_controller.cpp", "if (params_.feed_forward)\n", "if (false)\n")]),
  ("se3 thrust not projected on the measured body axis", [
    ("src/core/se3_controller.cpp", "if (attitude) accel =", "if ((false)) accel =")]),
  ("roll of the inverse map with the wrong sign", [
    ("src/core/flatness_map.cpp", "std::atan2(-d.w.y(), d.cos_roll)", "std::atan2(d.w.y(), d.cos_roll)")]),
  ("pre-flight feasibility check skipped", [
    ("src/sim/simulator.cpp", "if (!sim_.force)\n    check_feasible", "if ((false))\n    check_feasible")]),
  ("unknown configuration keys accepted", [
    ("src/io/yaml_reader.cpp", "if (!known_.count(k)) {", "if ((false)) {")]),
  ("inertia triangle inequality not checked", [
    ("src/sim/rigid_body.cpp", "if (J[i] > (sum - J[i]) * (1.0 + 1e-9)) {", "if ((false)) {")]),
  ("explicit null taken as the default", [
    ("src/io/yaml_reader.cpp", "  if (node_[k].IsNull())\n", "  if (node_[k].IsNull() && false)\n")]),
  ("tilt-prioritised law: yaw always turned the positive way (unwinding)", [
    ("src/core/tilt_prioritized_attitude.cpp", "(w >= 0.0 ? 1.0 : -1.0)", "1.0")]),
  ("tilt-prioritised law: the tilt's cross term with the wrong sign", [
    ("src/core/tilt_prioritized_attitude.cpp", "(w * x - y * z)", "(w * x + y * z)")]),
  ("quaternion loop: the setpoint held instead of propagated with its rate", [
    ("src/sim/attitude_controller.cpp", "const double angle = w_ff.norm() * age_s;",
     "const double angle = 0.0 * w_ff.norm() * age_s;")]),
  ("quaternion loop: the torque feed-forward dropped", [
    ("src/sim/attitude_controller.cpp", "(rate_sp - w)) + J_alpha_ff +", "(rate_sp - w)) +")]),
  ("attitude modes: the thrust lead ignored", [
    ("src/core/tracking_controller.cpp", "att.thrust_N + thrust_lead_N", "att.thrust_N")]),
  ("drag compensation: the drag's derivatives left out of the jerk", [
    ("src/core/tracking_controller.cpp", "y.j_ned_mps3 += (dm2", "y.j_ned_mps3 += 0.0 * (dm2")]),
  ("thrust adaptation with the wrong sign", [
    ("src/core/tracking_controller.cpp", "thrust_scale_ -= params_", "thrust_scale_ += params_")]),
  ("rates mode: the feed-forward rate not carried into the current body frame", [
    ("src/core/tracking_controller.cpp", "desired_to_current_body(q, c.q_ib, w)", "w")]),
  ("body-rate clamp sets no flag", [
    ("src/core/tracking_controller.cpp", "flags |= kBodyRateSaturated;", "(void)0;")]),
  ("a reported mixer saturation does not freeze the integrators", [
    ("include/flatflight/core/position_controller.h",
     "return !prev_saturated_ && !actuator_saturated_;", "return !prev_saturated_;")]),
  ("latency compensation turns the attitude backwards", [
    ("src/core/latency_compensation.cpp", "then.R_ib.transpose() * now.R_ib",
     "now.R_ib.transpose() * then.R_ib")]),
  ("too much thrust keeps its altitude instead of its direction", [
    ("src/core/command_limits.cpp", "limited *= a_max / norm;",
     "limited.z() = -std::min(up, a_max);")]),
  ("airmode: the collective not shifted up near idle", [
    ("src/sim/mixer.cpp", "f += up * per_newton;", "f += 0.0 * up * per_newton;")]),
  ("sitl: offboard mode accepted without a setpoint stream", [
    ("src/sitl/simulated_autopilot.cpp", "m == FlightMode::kOffboard && !streaming()", "false")]),
  ("sitl: PX4's world-z yaw rate taken as the body yaw rate", [
    ("src/sitl/simulated_autopilot.cpp", "R^T e_z psi'.\n    omega = qn.conjugate() * Vec3(0.0, 0.0, rates.z());",
     "R^T e_z psi'.\n    omega = Vec3(0.0, 0.0, rates.z());")]),
  ("sitl: no failsafe when the setpoints stop", [
    ("src/sitl/simulated_autopilot.cpp",
     "mode_ == FlightMode::kOffboard && armed_ && t_ - t_setpoint_ > p_.setpoint_timeout_s",
     "false")]),
  ("sitl: the ground lets the vehicle sink", [
    ("src/sim/simulator.cpp", "if (!std::isnan(ground_down_m_)) touch_ground();", "")]),
  ("telemetry: ODOMETRY's body-frame velocity taken as NED", [
    ("src/offboard/telemetry.cpp", "vel = v.q_ib.normalized() * vel;", "(void)0;")]),
  ("offboard: the mode requested before the setpoints have streamed", [
    ("src/offboard/offboard_client.cpp", "in_phase >= p_.stream_before_mode_s && ", "")]),
  ("offboard: no failsafe on a large position error", [
    ("src/offboard/offboard_client.cpp", "!(e <= p_.max_position_error_m)", "false")]),
  ("offboard: no failsafe on lost telemetry", [
    ("src/offboard/offboard_client.cpp", "now - t_last_state_ > p_.telemetry_timeout_s", "false")]),
  ("mission: the trajectory's heading not shifted by the ramp's whole turns", [
    ("src/offboard/mission.cpp", "    y.psi_rad += psi_offset_;\n", "")]),
  ("state join: the jerk at the end not matched", [
    ("src/planning/state_join.cpp", "to.j_ned_mps3(ax) * T * T * T", "0.0")]),
  ("plant: the fused rotor drag taken in NED instead of the body frame", [
    ("src/sim/plant_kernel.h", "    bx = -c.rotor_drag[0] * vbx;", "    bx = -c.rotor_drag[0] * ux;")]),
  ("plant: the body drag pushing along the air-relative velocity", [
    ("src/sim/plant_kernel.h", "const T k = -c.half_rho_cda", "const T k = c.half_rho_cda")]),
  ("lockstep: every flight given lane 0's plant step", [
    ("src/sim/lockstep_flights.cpp", "s.x_(j) = x[j](i);", "s.x_(j) = x[j](0);")]),
  ("plant lanes: the element-wise max taking the smaller", [
    ("src/sim/plant_kernel.h", "return {a.v < b.v ? b.v : a.v};",
     "return {a.v < b.v ? a.v : b.v};")]),
  ("config template: the parsed base shared, not cloned, so overrides pile up", [
    ("src/io/config.cpp", "parse_with_overrides(YAML::Clone(tree_->root),",
     "parse_with_overrides(YAML::Node(tree_->root),")]),
  ("feasibility cache: the last report given again whatever the trajectory's samples", [
    ("src/core/feasibility.cpp",
     "if (same_samples && std::memcmp(&k.samples[j], &y, sizeof y) == 0) continue;",
     "if (same_samples) continue;")]),
  ("feasibility cache: an uncached long check leaves the stored key matching", [
    ("src/core/feasibility.cpp",
     "    k.sampling.clear();  // the kept samples and report are no longer those of the last check\n",
     "")]),
  ("reference attitude: the singular cases' level attitude with cosine and sine swapped", [
    ("src/core/full_flatness_map.cpp", "out.R_ib = rotation_z(out.cos_psi, out.sin_psi);",
     "out.R_ib = rotation_z(out.sin_psi, out.cos_psi);")]),
  ("LQR cache: R's weights left out of the key", [
    ("src/core/tracking_controller.cpp", "  key.insert(key.end(), r.data(), r.data() + r.size());\n", "")]),
  ("LQR cache: a refused design's key stored", [
    ("src/core/tracking_controller.cpp", "  if (reused_) return result_;\n", "  if (reused_) return result_;\n  key_ = key;\n")]),
  ("tracking controller: the feed-forward's pitch rate dropped on a regular reference", [
    ("src/core/tracking_controller.cpp", "thrust_attitude_status(u_r, y_ff.psi_rad) == MapStatus::kOk",
     "thrust_attitude_status(u_r, y_ff.psi_rad) != MapStatus::kOk")]),
  ("inverse map: the status-only test without the roll singularity", [
    ("src/core/flatness_map.cpp", "if (d.cos_roll < kMinCosRoll) d.status", "if (false) d.status")]),
  ("plant kernel: the third and fourth lanes' square roots swapped", [
    ("src/sim/plant_kernel.h", "lo[0], lo[1], hi[0], hi[1]", "lo[0], lo[1], hi[1], hi[0]")]),
  ("plant kernel: a hexacopter stepped on four rotor slots", [
    ("src/sim/plant_kernel.h", "n <= 4 ? 4 : n <= 6 ? 6 : kMaxRotors",
     "n <= 6 ? 4 : kMaxRotors")]),
  ("attitude loop: the cascade given the quaternion loop's angles (yaw only)", [
    ("src/sim/attitude_controller.cpp", "if (type_ == AttitudeControllerParams::Type::kQuaternion) return",
     "if (type_ != AttitudeControllerParams::Type::kQuaternion) return")]),
  ("latency compensation: the predicted attitude from the reference at t - L only", [
    ("src/core/latency_compensation.cpp", "then.R_ib.transpose() * now.R_ib", "then.R_ib.transpose()")]),
  ("config: the PID gains read and not validated (the bug the field lists fixed)", [
    ("src/io/config_controller.cpp", '  check(c.pid.validate(), "controller.pid.");\n', "")]),
  ("config: max_tilt_deg read without its conversion to radians", [
    ("src/io/config_visitors.h", "x.radians = degrees * kDegToRad;", "x.radians = degrees;")]),
  ("config: a number given after 'auto' keeps the auto flag", [
    ("src/io/config_visitors.h", "    s_.number(k, x.value);\n    x.is_auto = false;",
     "    s_.number(k, x.value);")]),
  ("config: an absent planner limit printed (as NaN)", [
    ("src/io/config_visitors.h", "    if (!std::isnan(x.value)) field(k, x.value, doc);",
     "    field(k, x.value, doc);")]),
  ("config: a hand-over mode 'land' read as hold", [
    ("src/io/config_visitors.h", "    else if (t == \"land\")\n      x.mode = bridge::FlightMode::kLand;",
     "    else if (t == \"land\")\n      x.mode = bridge::FlightMode::kHold;")]),
  ("campaign: scale_base any word (false unless 'true')", [
    ("src/campaign/campaign_spec.cpp", '  if (t != "true" && t != "false") fail(key, t, "must be true or false");\n', "")]),
  ("campaign: parameter keys not checked against the field lists", [
    ("src/campaign/campaign_spec.cpp", "  static const std::vector<io::ConfigKey> keys = io::config_keys();\n",
     "  static const std::vector<io::ConfigKey> keys = io::config_keys();\n  if (!keys.empty()) return;\n")]),
  ("registry: the template controller flown by compare", [
    ("src/core/controller_registry.cpp", "     false, false, pid_family<false>, make_example},",
     "     false, true, pid_family<false>, make_example},")]),
  ("template controller: hover input instead of the reference's feed-forward", [
    ("src/core/example_controller.cpp", "  out.u_ref = reference_input(y, vehicle_.gravity_mps2);",
     "  out.u_ref << 0.0, 0.0, -vehicle_.gravity_mps2, 0.0;")]),
  ("belief: a real vehicle believed with the scenario's mismatch", [
    ("src/flight/belief.cpp", "return {c.vehicle.controller_view({})};",
     "return {c.vehicle.controller_view(c.scenario.mismatch)};")]),
  ("planning: the simulated belief instead of the one given", [
    ("src/flight/flight_config.cpp", "plan_waypoints(p, belief.vehicle);",
     "plan_waypoints(p, simulated_belief(c).vehicle);")]),
  ("input files: a FIFO or directory not refused by its type", [
    ("src/io/input_file.cpp", "  if (!S_ISREG(st.st_mode))\n", "  if (false)\n")]),
  ("input files: the size limit not checked before reading", [
    ("src/io/input_file.cpp", "  if (static_cast<std::size_t>(st.st_size) > max_bytes)\n",
     "  if (false)\n")]),
  ("planning: the flight's default length not resolved after the plan", [
    ("src/flight/flight_config.cpp", "  t.waypoints = plan.path;\n  io::resolve_flight_length(c);",
     "  t.waypoints = plan.path;")]),
  ("telemetry: PX4's LOCAL_POSITION_NED taken beside ODOMETRY", [
    ("src/offboard/telemetry.cpp", "  if (odometry &&\n      (f.message_id == AttitudeQuaternion::kId",
     "  if (false &&\n      (f.message_id == AttitudeQuaternion::kId")]),
  ("telemetry: a state older than the last taken", [
    ("src/offboard/telemetry.cpp", "    if (!(stamp_s > last_stamp_s_)) return Verdict::kStale;",
     "    if (false) return Verdict::kStale;")]),
  ("telemetry: a clock jump taken", [
    ("src/offboard/telemetry.cpp", "now_s - last_wall_s_) + kMaxClockLead_s)",
     "now_s - last_wall_s_) + 1e12)")]),
  ("udp: a listener answers whoever spoke last", [
    ("src/bridge/udp_link.cpp", "  if (listen_ && !peer_heard_) {", "  if (listen_) {")]),
  ("parser: false starts counted as corrupted frames", [
    ("src/bridge/mavlink_frame.cpp", "    if (pos != expected_) {\n      ++stats_.false_starts;",
     "    if (false) {\n      ++stats_.false_starts;")]),
  ("offboard: connecting ends before the asked rate is observed", [
    ("src/offboard/offboard_client.cpp",
     "    if (!rate_confirmed() && now - t_first_state_ < kRateWait_s) return;", "")]),
  ("sitl: odometry's velocity 0.5 m/s off the estimate", [
    ("src/sitl/simulated_autopilot.cpp", "      o.vx_mps = static_cast<float>(m.x(3));",
     "      o.vx_mps = static_cast<float>(m.x(3) + 0.5);")]),
  ("mission: no run-up to a start faster than the ramp", [
    ("src/offboard/mission.cpp", "  if (first.v_ned_mps.norm() > limits.max_speed_mps) {",
     "  if (false) {")]),
  ("mission: no run-out from an end faster than the ramp", [
    ("src/offboard/mission.cpp", "  if (last.v_ned_mps.norm() > limits.max_speed_mps) {",
     "  if (false) {")]),
  ("offboard: the hover estimator fed on the ground", [
    ("src/offboard/offboard_client.cpp", "    est_ready_ = false;\n    rotor_thrust_.clear();",
     "    update_hover_estimate(s);")]),
  ("offboard: the hold point not following the estimate on the ground", [
    ("src/offboard/offboard_client.cpp",
     "    if (!flying) hold_->move_to(s.x.head<3>(), s.x(6));", "")]),
  ("mission: no straight climb from the ground", [
    ("src/offboard/mission.cpp", "  if (climb_first && first.p_ned_m.z() < from.p_ned_m.z()) {",
     "  if (false) {")]),
  ("sitl: no telemetry until asked", [
    ("src/sitl/simulated_autopilot.cpp",
     "    streams_.push_back({d.id, interval_s, interval_s, 0.0});",
     "    streams_.push_back({d.id, interval_s, 0.0, 0.0});")]),
  ("disturbance: the estimate added to the flat output's acceleration, not taken out", [
    ("src/core/tracking_controller.cpp", "y.a_ned_mps2 -= observer_.predicted(ahead);",
     "y.a_ned_mps2 += observer_.predicted(ahead);")]),
  ("disturbance: its rate left out of the jerk", [
    ("src/core/tracking_controller.cpp", "y.j_ned_mps3 -= d.rate_ned_mps3 + ahead * d.rate2_ned_mps4;",
     "(void)d;")]),
  ("disturbance: the told drag not taken as known (counted twice)", [
    ("src/core/tracking_controller.cpp", "!memory_.integrating(), -(rotor_drag(R, v) + quadratic_drag(v)));",
     "!memory_.integrating(), Vec3::Zero());")]),
  ("disturbance observer: the thrust axis at the step's end only", [
    ("src/core/disturbance_observer.cpp", "* 0.5 * (axis_then + axis_now)", "* axis_now")]),
  ("disturbance observer: the thrust lag ignored", [
    ("src/core/disturbance_observer.cpp",
     "const double thrust_mean_N = thrust_cmd_N + (thrust_N_ - thrust_cmd_N) * mean_fraction;",
     "const double thrust_mean_N = thrust_cmd_N;")]),
  ("disturbance observer: learns while saturated", [
    ("src/core/disturbance_observer.cpp", "  if (frozen) {", "  if (false) {")]),
  ("disturbance observer: a ramp model (the quadratic term dropped from the prediction)", [
    ("src/core/disturbance_observer.cpp", "F_ << 1.0, dt, h2, h3, 0.0, 1.0, dt, h2, 0.0, 0.0, 1.0, dt,",
     "F_ << 1.0, dt, h2, h3, 0.0, 1.0, dt, 0.0, 0.0, 0.0, 1.0, 0.0,")]),
  ("disturbance observer: the bound not applied", [
    ("src/core/disturbance_observer.cpp",
     "est_.accel_ned_mps2 = norm_limited(X.row(1).transpose(), p_.max_accel_mps2);",
     "est_.accel_ned_mps2 = X.row(1).transpose();")]),
  ("disturbance: the bandwidth not derived from the attitude loop", [
    ("src/io/config_controller.cpp", "kDisturbanceBandwidthOfAttitudeLoop * v.attitude.bandwidth_radps",
     "v.attitude.bandwidth_radps")]),
  ("rotor aerodynamics: the rotor drag not growing with the rotor speed", [
    ("src/sim/plant_kernel.h", "c.rotor_drag_w[0] * u[4]", "c.rotor_drag_w[0] * 5000.0")]),
  ("rotor aerodynamics: translational lift pushing along +z (down)", [
    ("src/sim/plant_kernel.h", "-\n         c.lift * (vbx * vbx + vby * vby);",
     "+\n         c.lift * (vbx * vbx + vby * vby);")]),
  ("rotor aerodynamics: parasitic drag on the NED velocity", [
    ("src/sim/environment.cpp", "- u.norm() * p.parasitic_b_Ns2pm2.cwiseProduct(u);",
     "- R_ib.transpose() * (u.norm() * p.parasitic_b_Ns2pm2.cwiseProduct(v - wind));")]),
  ("scenario unknown: the rotor aerodynamics not switched on", [
    ("src/sim/scenario.cpp", "    s.aero = AeroModel::kRotor;\n", "")]),
  ("identify: the body-frame target taken in NED", [
    ("src/identification/aerodynamics_fit.cpp",
     "y[i] = R[i].transpose() * (a[i] - o.gravity_mps2 * Vec3::UnitZ());",
     "y[i] = a[i] - o.gravity_mps2 * Vec3::UnitZ();")]),
  ("identify: the quadratic drag's regressor linear in the speed", [
    ("src/identification/aerodynamics_fit.cpp", "qb[i] = log.v_ned_mps[i].norm() * vb[i];",
     "qb[i] = vb[i];")]),
  ("identify: the lagged thrust driven by the row's own command", [
    ("src/identification/aerodynamics_fit.cpp",
     "thrust[i] = log.thrust_cmd_N[i - 1] + (thrust[i - 1] - log.thrust_cmd_N[i - 1]) * decay;",
     "thrust[i] = log.thrust_cmd_N[i] + (thrust[i - 1] - log.thrust_cmd_N[i]) * decay;")]),
  ("vehicle.max_thrust_N: kf from the top speed, not its square", [
    ("src/io/config_vehicle.cpp", "const double kf = thrust_N / (w * w);", "const double kf = thrust_N / w;")]),
  ("vehicle.max_thrust_N read before the section's top speed", [
    ("src/io/config_vehicle.cpp", "    const double w = v.airframe.max_speed_radps;",
     "    const double w = 900.0;")]),
  ("a speed path's fix given in the corridor's segment_s", [
    ("src/io/config_trajectory.cpp", "if (c.waypoints.segment_s.empty() || c.times_from_speed) {",
     "if (c.waypoints.segment_s.empty()) {")]),
  ("waypoints: a coordinate beyond +-1e5 m accepted (1e300 reaches the solver's assertion)", [
    ("src/planning/min_snap_trajectory.cpp", "if (p.cwiseAbs().maxCoeff() > kMaxCoordinate_m)",
     "if ((false))")]),
  ("waypoints: speed_mps's segment times not bounded", [
    ("src/planning/min_snap_trajectory.cpp", "if (d > 0.0 && !(t >= kMinSegment_s && t <= kMaxSegment_s))",
     "if ((false))")]),
  ("metrics: the hover after a planned path counted with it", [
    ("src/core/flight_log.cpp", "if (r.t_s > t1_ + 1e-9) {", "if ((false)) {")]),
  ("metrics: a planned path counted from the settling start, not from 0", [
    ("src/io/flight_length.cpp", "                      : path            ? 0.0\n",
     "                      : path            ? std::min(5.0, 0.25 * p.duration_s)\n")]),
  ("campaign: invalid flights left out of the failure rate", [
    ("src/campaign/campaign_report.cpp", "diverged + infeasible + invalid + exceeded",
     "diverged + infeasible + exceeded")]),
  ("campaign: failure.max_error_m never applied", [
    ("src/campaign/batch_runner.cpp", "} else if (r.summary.max_abs_error_m.norm3d > spec.failure.max_error_m) {",
     "} else if ((false)) {")]),
  ("campaign: a course's corridor not the default failure bound", [
    ("src/campaign/campaign_spec.cpp",
     "if (!std::isnan(base.trajectory.corridor_m)) s.failure.max_error_m = base.trajectory.corridor_m;",
     "")]),
  ("cancellation: a campaign's flights not polling it", [
    ("src/campaign/batch_runner.cpp", "        throw_if_cancelled();  // between groups", "        // between groups")]),
  ("cancellation: the sampled check not polling it", [
    ("src/core/feasibility.cpp", "    if ((i & 4095) == 0) throw_if_cancelled();\n", "")]),
  ("identify: a coefficient fitted without excitation", [
    ("src/identification/aerodynamics_fit.cpp", "require(rms >= 0.5,", "require(true,")]),
  ("identify: the mass key as believed times the thrust scale", [
    ("src/identification/aerodynamics_fit.cpp", "o.mass_kg / f.thrust_scale),",
     "o.mass_kg * f.thrust_scale),")]),
  ("derived weights: the position weight scaled as the bandwidth squared", [
    ("src/core/controller_params.cpp", "if (which[0]) q_position *= l4;",
     "if (which[0]) q_position *= l2;")]),
  ("derived weights: the integral weight scaled as the position weight", [
    ("src/core/controller_params.cpp", "if (which[3]) q_position_integral *= l4 * l2;",
     "if (which[3]) q_position_integral *= l4;")]),
  ("derived weights: a weight given explicitly scaled too", [
    ("src/io/config_controller.cpp", "for (int i = 0; i < 5; ++i) absent[i] = !s.has(weights[i]);",
     "for (int i = 0; i < 5; ++i) absent[i] = true;")]),
  ("derived thrust lead: the whole command period added", [
    ("src/io/config.cpp", "c.vehicle.airframe.motor_tau_s + 0.5 / c.simulation.control_rate_hz;",
     "c.vehicle.airframe.motor_tau_s + 1.0 / c.simulation.control_rate_hz;")]),
  ("lockstep: the rotor aerodynamics never stepped for the lanes", [
    ("src/sim/lockstep_flights.cpp", "rotor_aero = rotor_aero || f.session->plant_.rotor_aero();",
     "rotor_aero = false;")]),
  ("sitl: a fractional COMMAND_LONG parameter taken as a whole number", [
    ("src/sitl/simulated_autopilot.cpp", "if (!(x >= 0.0 && x <= hi) || x != std::floor(x)) return std::nullopt;",
     "if (!(x >= 0.0 && x <= hi)) return std::nullopt;")]),
  ("flight session: a non-finite controller output flown", [
    ("src/sim/simulator.cpp", "c.omega_b_radps.allFinite() && c.torque_b_Nm.allFinite() && out.x_ref.allFinite())) {",
     "c.omega_b_radps.allFinite() && c.torque_b_Nm.allFinite() && true)) {")]),
  ("samples file: the relative path recorded as given", [
    ("src/io/config_trajectory.cpp",
     "t.samples_file = std::filesystem::absolute(t.samples_file).lexically_normal().string();",
     "(void)0;")]),
  ("sitl: PX4's attitude with body rates flown as a rate feed-forward (issue 22)", [
    ("src/sitl/simulated_autopilot.cpp",
     "    omega = qn.conjugate() * Vec3(0.0, 0.0, rates.z());\n    c.mode = CommandMode::kAttitudeRates;\n    raw_rates_ = rates;",
     "    omega = rates;\n    c.mode = CommandMode::kAttitudeRates;\n    raw_rates_ = rates;")]),
  ("sitl: odometry holds the state at publication under its sample's stamp", [
    ("src/sitl/simulated_autopilot.cpp", "const sim::Measurement& m = sample.m;",
     "const sim::Measurement& m = samples_.back().m;")]),
  ("hover estimator: the thrust sent taken for the rotors' (no motor lag)", [
    ("src/bridge/rotor_thrust_history.cpp", "  if (!(tau > 0.0)) return {k_s, k_s * h};",
     "  return {k_s, k_s * h};")]),
  ("hover estimator: the state's delay not applied to the thrust window", [
    ("src/bridge/rotor_thrust_history.cpp",
     "const double a = t_a_s - delay_s_, b = t_b_s - delay_s_;",
     "const double a = t_a_s, b = t_b_s;")]),
  ("link: the motors' lag not derived for the hover estimator", [
    ("src/io/config.cpp",
     "  if (c.link.thrust_lag_auto) c.link.thrust_lag_s = c.vehicle.airframe.motor_tau_s;\n", "")]),
  ("rates lead: the angular acceleration subtracted", [
    ("src/core/tracking_controller.cpp", "w += params_.rates_lead_s * alpha;",
     "w -= params_.rates_lead_s * alpha;")]),
  ("rates lead auto: without the motors' time constant", [
    ("src/io/config_controller.cpp",
     "c.lqr.rates_lead_s = v.airframe.motor_tau_s + 1.0 / gains.k_rate;",
     "c.lqr.rates_lead_s = 1.0 / gains.k_rate;")]),
  ("disturbance bandwidth: no margin for the delay", [
    ("src/io/config.cpp",
     "d.bandwidth_radps = std::min(d.bandwidth_radps, kDisturbanceDelayPhase_rad / delay_s);",
     "(void)delay_s;")]),
  ("identify --px4: PX4's normalised thrust taken with its sign (up is -z)", [
    ("src/io/px4_topics.cpp", "const double u = -thr.columns.at(", "const double u = thr.columns.at(")]),
  ("identify --px4: the attitude not interpolated between its samples", [
    ("src/io/px4_topics.cpp", "q = q.slerp(w, quaternion(att.columns, \"q\", ia + 1));", "(void)w;")]),
  ("rotor feasibility: the slowest rotor not checked (a yaw the rotors cannot make passes)", [
    ("src/core/feasibility.cpp", "if (r.slowest_radps < lo)", "if (r.slowest_radps < lo - 1e9)")]),
  ("rotor feasibility: the torque left out of the rotors' wrench", [
    ("src/core/feasibility.cpp", "v.rotors.thrusts_N(thrust_N, torque_b_Nm)",
     "v.rotors.thrusts_N(thrust_N, Vec3::Zero())")]),
  ("rotor feasibility: the margin taken off one end only", [
    ("src/core/rotor_limits.cpp", "return min_speed_radps + margin * (max_speed_radps - min_speed_radps);",
     "return min_speed_radps;")]),
  ("rotor feasibility: the allocation of the true kf, not the believed one", [
    ("src/sim/simulator.cpp", "v.rotors.kf_N_per_radps2 = kf;", "v.rotors.kf_N_per_radps2 = airframe.kf_N_per_radps2;")]),
  ("bounds: a polynomial's range from its coefficients, not its Bernstein coefficients", [
    ("include/flatflight/core/interval.h", "for (std::size_t i = 0; i <= k; ++i) sum += ratio[k][i] * q[i];",
     "sum = q[k];")]),
  ("bounds: the Taylor shift the wrong way", [
    ("include/flatflight/core/interval.h", "q[i - 1] += u0 * q[i];", "q[i - 1] -= u0 * q[i];")]),
  ("bounds: a derivative's range not divided by the segment time", [
    ("src/planning/min_snap_trajectory.cpp", "for (int i = 0; i < k0; ++i) Tk *= T;\n  for (int j = 0; j < count; ++j, Tk *= T)",
     "(void)T;\n  for (int j = 0; j < count; ++j)")]),
  ("bounds: the roll rate of the box map with the wrong sign", [
    ("src/core/full_flatness_map.cpp", "const Interval p = dot(y_b, j) / c, q = -dot(x_b, j) / c;",
     "const Interval p = -dot(y_b, j) / c, q = -dot(x_b, j) / c;")]),
  ("bounds: no box refined (the check is the samples')", [
    ("src/core/feasibility.cpp", "needed = needed || (ub[q] > threshold(q) &&", "needed = needed || (false &&")]),
  ("bounds: the heading along the path left at psi0 in a box", [
    ("src/planning/min_snap_trajectory.cpp", "if (along_) along_->enclose(a, b, box);", "(void)along_;")]),
  ("sitl: PX4's GPS velocity error left out of the reported velocity", [
    ("src/sitl/simulated_autopilot.cpp", "m.x.segment<3>(3) += drift_mps_ + velocity_error_mps_;",
     "m.x.segment<3>(3) += drift_mps_;")]),
  ("offboard: link.velocity_from_position read but the reported velocity flown", [
    ("src/offboard/offboard_client.cpp", "if (v.velocity_valid) state.x.segment<3>(3) = v.v_mps;",
     "(void)v;")]),
  ("mission: the run-up behind a climbing start along the velocity's line, down to the ground", [
    ("src/offboard/mission.cpp", "const bool raise = sign * moving.v_ned_mps.z() > 0.0 && horizontal.norm() > 1e-3 * v;",
     "const bool raise = false;")]),
  ("offboard: a ramp the rotors cannot fly refused, not slowed", [
    ("include/flatflight/offboard/offboard_client.h", "kRampSlowdowns[] = {1.0, 0.7, 0.5, 0.35, 0.25};",
     "kRampSlowdowns[] = {1.0};")]),
  ("offboard: a ramp that comes back near the ground flown, not refused", [
    ("src/offboard/offboard_client.cpp", "if (risen && lowest > top + 0.01 && ground - lowest < kGroundClearance_m)", "if (false)")]),
  ("drag feed-forward: the told drag's sign flipped", [
    ("src/core/tracking_controller.cpp", "  y.a_ned_mps2 += d0;", "  y.a_ned_mps2 -= d0;")]),
  ("roll/pitch rate limit of the vehicle not checked", [
    ("src/core/feasibility.cpp", "x > v.max_body_rate_radps)", "x > 1e9 * v.max_body_rate_radps)")]),
  ("feasibility cache: a kept sample's torque without the vehicle's inertia", [
    ("src/core/feasibility.cpp", "euler_torque(v.inertia_b_kgm2, k.omega_b_radps, k.omega_dot_b_radps2)",
     "euler_torque(Mat3::Identity() * 0.03, k.omega_b_radps, k.omega_dot_b_radps2)")]),
  ("feasibility cache: kept kinematics reused for another gravity", [
    ("src/core/feasibility.cpp", "const std::vector<double> sampling = {v.gravity_mps2, t0, t1, dt};",
     "const std::vector<double> sampling = {t0, t1, dt};")]),
  ("campaign draws onto the resolved configuration: the link's thrust lag not derived again", [
    ("src/io/config_draws.cpp",
     "  if (c.link.thrust_lag_auto) c.link.thrust_lag_s = c.vehicle.airframe.motor_tau_s;\n", "")]),
  ("campaign draws onto the resolved configuration: the drawn vehicle not validated", [
    ("src/io/config_draws.cpp", "if (vehicle && !(refused = c.vehicle.validate()).empty())",
     "if (false && !(refused = c.vehicle.validate()).empty())")]),
  ("campaign draws onto the resolved configuration: the drawn environment not validated", [
    ("src/io/config_draws.cpp",
     "else if (environment && !(refused = c.scenario.validate()).empty())",
     "else if (false && !(refused = c.scenario.validate()).empty())")]),
  ("campaign draws: an unworded refusal worded by the text all the same", [
    ("src/io/config_draws.cpp", "if (refusal == Refusal::kWorded) return from_text();",
     "return from_text();")]),
  ("feasibility: the tilt's tangent of another angle for the exact time scale", [
    ("src/core/feasibility.cpp", "const double tan_max_tilt = std::tan(v.max_tilt_rad);",
     "const double tan_max_tilt = std::tan(0.9 * v.max_tilt_rad);")]),
  ("campaign draws onto the resolved configuration: a text leaving rules taken as resolved", [
    ("src/io/config_draws.cpp", "  if (!explicit_) return from_text();\n", "")]),
  ("campaign draws onto the resolved configuration: the controller's derived keys ignored", [
    ("src/io/config_draws.cpp", "bool controller_reads_vehicle(const ControllerConfig& c) {\n",
     "bool controller_reads_vehicle(const ControllerConfig& c) {\n  if (c.type == c.type) return false;\n")]),
  ("campaign draws onto the resolved configuration: a 3-list read as its first number", [
    ("src/io/config_draws.cpp", "  return out.size() == 3;\n}", "  out.resize(1);\n  return true;\n}")]),
  ("campaign draws onto the resolved configuration: a pass setting the latency taken as resolved", [
    ("src/io/config_draws.cpp",
     "o.rfind(\"controller.\", 0) != 0 || o.rfind(\"controller.latency_compensation_s=\", 0) == 0)",
     "o.rfind(\"controller.\", 0) != 0)")]),
  ("trajectory identity: the figure eight's lap left out", [
    ("src/core/trajectories.cpp", "params_.gamma_m, params_.eta_m, params_.lap_s})",
     "params_.gamma_m, params_.eta_m})")]),
  ("trajectory identity: the heading's rate left out", [
    ("src/core/trajectories.cpp", "for (const double x : {h.psi0_rad, h.rate_radps, h.min_speed_mps})",
     "for (const double x : {h.psi0_rad, h.min_speed_mps})")]),
  ("feasibility cache: any identity taken for the kept one", [
    ("src/core/feasibility.cpp", "same_samples && identity && identity == k.identity;",
     "same_samples && identity && k.identity;")]),
  ("feasibility: a trajectory without bounds slowed and checked again for its fix", [
    ("src/core/feasibility.cpp",
     "  if (!trajectory.enclose(t0, t0)) return;  // no bounds: the samples' report is the report\n",
     "")]),
  ("feasibility: each peak's time left at the start", [
    ("src/core/feasibility.cpp", "      if (at[q] > best[q]) best[q] = at[q], when[q] = t;\n  }",
     "      if (at[q] > best[q]) best[q] = at[q];\n  }")]),
  ("feasibility: the verdict first never proves a path (every feasible one given a fix)", [
    ("src/core/feasibility.cpp", "  if (bounded) {\n    FeasibilityReport limits_only",
     "  if (false) {\n    FeasibilityReport limits_only")]),
  ("feasibility: the verdict alone accepts a peak 1% beyond its limit between the samples", [
    ("src/core/feasibility.cpp", "return (verdict ? limit[q] : best[q]) + tol[q];",
     "return (verdict ? limit[q] + 0.01 * std::abs(limit[q]) : best[q]) + tol[q];")]),
  ("feasibility: the verdict first takes a path it could not prove by its samples alone", [
    ("src/core/feasibility.cpp", "  return bounded_fix(trajectory, v, t0, t1, dt, limits, r, r.feasible(), *boxes);\n",
     "  return r.feasible() ? 1.0 : r.time_scale;\n")]),
  ("full flatness box: the tilt's corner with half the horizontal acceleration", [
    ("src/core/full_flatness_map.cpp", "up / std::hypot(up, side)", "up / std::hypot(up, 0.5 * side)")]),
  ("time allocation: the result's check skipped (a rebuilt path that breaks a limit returned)", [
    ("src/planning/time_allocation.cpp", "    if (fix == 1.0) {\n", "    if (true) {\n")]),
  ("time allocation: fastest sped up tenfold without the fix of the first path that breaks a limit", [
    ("src/planning/time_allocation.cpp", "T = scaled(T, faster * k * kMargin);",
     "T = scaled(T, faster * 10.0 * kMargin);")]),
  ("lockstep: every lane gathered from the first lane's flight", [
    ("src/sim/lockstep_flights.cpp", "l.v[i] = value(*in[static_cast<std::size_t>(i)]);",
     "l.v[i] = value(*in[0]);")]),
  ("sitl ardupilot: PX4's streams sent unasked", [
    ("src/sitl/simulated_autopilot.cpp",
     "ardupilot() ? std::span<const DefaultStream>(kArduPilotStreams)",
     "!ardupilot() ? std::span<const DefaultStream>(kArduPilotStreams)")]),
  ("sitl ardupilot: no angle boost", [
    ("src/sitl/simulated_autopilot.cpp", "p_.angle_boost ? bridge::thrust_boost(",
     "false ? bridge::thrust_boost(")]),
  ("sitl ardupilot: GUID_OPTIONS ignored, the thrust always a thrust", [
    ("src/sitl/simulated_autopilot.cpp", "  g.use_thrust = (p_.guid_options & 8u) != 0;",
     "  g.use_thrust = true;")]),
  ("sitl ardupilot: the climb rate at half its scale", [
    ("src/sitl/simulated_autopilot.cpp", "(t - 0.5) * 2.0 * p_.climb_speed_up_mps",
     "(t - 0.5) * p_.climb_speed_up_mps")]),
  ("sitl ardupilot: the attitude target not turned by the rates between messages", [
    ("src/sitl/simulated_autopilot.cpp", "    if (turn.norm() > 0.0)\n", "    if (false)\n")]),
  ("sitl ardupilot: no guided timeout", [
    ("src/sitl/simulated_autopilot.cpp",
     "  if (t_ - t_setpoint_ > p_.setpoint_timeout_s) {\n    if (!told_guided_timeout_) {",
     "  if (false) {\n    if (!told_guided_timeout_) {")]),
  ("sitl ardupilot: setpoints taken outside GUIDED", [
    ("src/sitl/simulated_autopilot.cpp",
     "  if (mode_ != FlightMode::kOffboard) return;  // not in GUIDED", "  // not in GUIDED")]),
  ("sitl ardupilot: arming allowed in LAND", [
    ("src/sitl/simulated_autopilot.cpp",
     "          if (mode_ == FlightMode::kLand &&\n              whole(c.param[1], 1e6) != std::optional<std::uint32_t>(kArduPilotForceArm)) {",
     "          if (false) {")]),
  ("sitl ardupilot: no auto-disarm idle on the ground", [
    ("src/sitl/simulated_autopilot.cpp",
     "p_.disarm_delay_s > 0.0 && t_ - t_idle_since_ >= p_.disarm_delay_s", "false")]),
  ("sitl ardupilot: LAND never disarms", [
    ("src/sitl/simulated_autopilot.cpp", "  if (mode_ == FlightMode::kLand && land_complete_) {",
     "  if (false) {")]),
  ("sitl ardupilot: a vision stamp taken as it is (no jitter correction)", [
    ("src/sitl/simulated_autopilot.cpp",
     "    t_b = stamp_s + *std::min_element(vision_offsets_s_.begin(), vision_offsets_s_.end()) -\n          p_.vision_delay_s;",
     "    t_b = stamp_s;")]),
  ("sitl ardupilot: VISO_DELAY_MS ignored", [
    ("src/sitl/simulated_autopilot.cpp",
     "vision_offsets_s_.end()) -\n          p_.vision_delay_s;", "vision_offsets_s_.end());")]),
  ("sitl ardupilot: ODOMETRY of any frame fused", [
    ("src/sitl/simulated_autopilot.cpp",
     "      if (o->frame_id == kFrameLocalFrd && o->child_frame_id == kFrameBodyFrd)",
     "      if (true)")]),
  ("offboard: the thrust not divided by ArduPilot's angle boost", [
    ("src/offboard/offboard_client.cpp", "  if (boost > 0.0)\n    sp.message.thrust =",
     "  if (false)\n    sp.message.thrust =")]),
  ("offboard: the landed state not asked of ArduPilot", [
    ("src/offboard/offboard_client.cpp",
     "      if (!bridge::dialect(p_.autopilot).streams_landed_state)",
     "      if (false)")]),
  ("offboard: a thrust curve allowed for ArduPilot", [
    ("src/offboard/offboard_params.cpp",
     "  if (autopilot == bridge::Autopilot::kArduPilot && thrust.curve_factor != 0.0)",
     "  if (false)")]),
  ("dialect: ArduPilot's heading rate in the yaw field alone, the roll and pitch rates masked", [
    ("src/bridge/autopilot_dialect.cpp",
     "      m.type_mask = 0;\n      rates = q.conjugate() * Vec3(0.0, 0.0, psi_rate);",
     "      m.type_mask = kIgnoreRollRate | kIgnorePitchRate;\n      rates.z() = psi_rate;")]),
  ("dialect: ArduPilot's attitude alone, no heading rate", [
    ("src/bridge/autopilot_dialect.cpp",
     "      rates = q.conjugate() * Vec3(0.0, 0.0, psi_rate);  // psi' about world z, in the body",
     "")]),
  ("interval: a derivative's range scaled without 1 / h", [
    ("include/flatflight/core/interval.h", "    scale *= static_cast<double>(n - k) / h;",
     "    scale *= static_cast<double>(n - k);")]),
  ("interval: the derivatives' differences taken one coefficient short", [
    ("include/flatflight/core/interval.h",
     "    for (std::size_t i = 1; i + k <= n; ++i) lo = std::min(lo, b[i]), hi = std::max(hi, b[i]);",
     "    for (std::size_t i = 1; i + k < n; ++i) lo = std::min(lo, b[i]), hi = std::max(hi, b[i]);")]),
  ("sitl: TIMESYNC answered with the stalled simulated clock", [
    ("src/sitl/simulated_autopilot.cpp", "std::max(t_, steady_clock_s_) * 1e9", "t_ * 1e9")]),
  ("sitl ardupilot: no spool-up from ground idle", [
    ("src/sitl/simulated_autopilot.cpp",
     "spool_cap_ = std::min(1.0, spool_cap_ + tick_s_ / p_.spool_up_s);", "spool_cap_ = 1.0;")]),
]
if os.environ.get("MUTATE_CHECK"):
    stale = [(name, f) for name, edits in MUTATIONS for f, old, _ in edits
             if pathlib.Path(f).read_text().count(old) != 1]
    for name, f in stale:
        print(f"mutation '{name}': its original text is no longer in {f} exactly once")
    print(f"mutate: {len(MUTATIONS)} mutations, {len(stale)} stale")
    sys.exit(1 if stale else 0)
TESTS = ["core_tests", "core_allocation_tests", "planning_tests", "sim_tests", "io_tests",
         "flight_tests", "bridge_tests", "mocap_tests", "offboard_tests", "campaign_tests",
         "identification_tests"]
# The unmutated sources must pass, or every mutation would look caught.
broken = [t for t in TESTS if subprocess.run([f"{build}/tests/{t}", "--gtest_brief=1"],
                                             capture_output=True).returncode != 0]
if broken:
    raise SystemExit(f"the unmutated tests fail ({', '.join(broken)}): fix them first")
caught = survived = 0
only = [o for o in os.environ.get("MUTATE_ONLY", "").split(",") if o]
for name, edits in MUTATIONS:
    if only and not any(o in name for o in only):
        continue
    originals = {}
    try:
        for f, old, new in edits:
            text = originals.setdefault(f, pathlib.Path(f).read_text())
            cur = pathlib.Path(f).read_text()
            if cur.count(old) != 1:
                raise SystemExit(f"mutation '{name}': {f} has {cur.count(old)} copies of {old!r}")
            pathlib.Path(f).write_text(cur.replace(old, new))
        b = subprocess.run(["cmake", "--build", build, "-j2"], capture_output=True, text=True)
        if b.returncode != 0:
            result = "caught (does not compile)"
        else:
            # A mutant that makes a test loop (bounds that never close) is caught by the timeout.
            failed = [t for t in TESTS if subprocess.run(
                ["timeout", "300", f"{build}/tests/{t}", "--gtest_brief=1"],
                capture_output=True).returncode != 0]
            result = f"caught by {', '.join(failed)}" if failed else "SURVIVED"
    finally:
        for f, text in originals.items():
            pathlib.Path(f).write_text(text)
    if result == "SURVIVED": survived += 1
    else: caught += 1
    print(f"{result:<40} {name}", flush=True)
subprocess.run(["cmake", "--build", build, "-j2"], capture_output=True)
print(f"{caught} caught, {survived} survived")
sys.exit(1 if survived else 0)
PY
