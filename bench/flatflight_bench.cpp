// Speed targets of flatflight, measured (never asserted in unit tests):
//   tracking-controller step <= 1 us, with the full feed-forward too; 11-state Riccati solve +
//   gain <= 100 us;
//   the default 30 s flight (1 kHz physics) >= 2000 x real time.
// Run: build/bench/flatflight_bench --benchmark_repetitions=9
// --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>

#include "flatflight/core/tracking_controller.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/io/config.h"
#include "flatflight/planning/min_snap_trajectory.h"
#include "flatflight/planning/time_allocation.h"

namespace {
using namespace flatflight;

void BM_TrackingControllerStep(benchmark::State& state) {
  FigureEightParams p;
  p.heading.mode = HeadingProfile::Mode::kRotating;
  const FigureEight traj(p);
  ControllerParams cp;
  cp.tilt_lead_s = 0.08;
  cp.thrust_lead_s = 0.03;
  TrackingController c(VehicleParams{}, cp, traj);
  ControlState x = reference_state(traj.sample(0.0));
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    x(0) += 1e-6;
    benchmark::DoNotOptimize(c.step(t, x));
  }
}
BENCHMARK(BM_TrackingControllerStep);

// The step with the full feed-forward of the fast-flight stack (attitude quaternion, body rates
// and torque, thrust and torque taken ahead) on the aggressive figure eight, and the rates mode
// that also closes the attitude: target <= 1 us.
void full_feed_forward_step(benchmark::State& state, CommandMode mode) {
  FigureEightParams p;
  p.alpha_m = 5.0;
  p.beta_m = 5.0;
  p.gamma_m = 0.0;
  p.lap_s = 6.2832;
  p.heading.mode = HeadingProfile::Mode::kRotating;
  const FigureEight traj(p);
  ControllerParams cp;
  cp.output = mode;
  cp.thrust_lead_s = 0.025;
  VehicleParams v;
  v.max_tilt_rad = 70.0 * kDegToRad;
  v.max_thrust_N = 80.0;
  v.max_yaw_rate_radps = 10.0;
  v.max_body_rate_radps = 20.0;
  TrackingController c(v, cp, traj);
  ControlState x = reference_state(traj.sample(0.0));
  const EulerAngles attitude{0.1, -0.2, 0.0};
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    x(0) += 1e-6;
    benchmark::DoNotOptimize(c.step_with_attitude(t, x, attitude));
  }
}
void BM_TrackingControllerStepAttitudeRates(benchmark::State& state) {
  full_feed_forward_step(state, CommandMode::kAttitudeRates);
}
BENCHMARK(BM_TrackingControllerStepAttitudeRates);
void BM_TrackingControllerStepRates(benchmark::State& state) {
  full_feed_forward_step(state, CommandMode::kRates);
}
BENCHMARK(BM_TrackingControllerStepRates);

void BM_RiccatiSolve11States(benchmark::State& state) {
  const ControllerParams p;
  for (auto _ : state) benchmark::DoNotOptimize(design_tracking_lqr(p));
}
BENCHMARK(BM_RiccatiSolve11States)->Unit(benchmark::kMicrosecond);

void BM_DefaultFlight30s(benchmark::State& state) {
  const io::Config c = io::parse_config("", {});
  const auto traj = io::make_trajectory(c.trajectory);
  const auto ctrl = io::make_controller(c, *traj);
  const sim::Simulator simulator(c.vehicle, c.scenario, c.simulation);
  double flown = 0.0;
  for (auto _ : state) {
    const sim::FlightResult r = simulator.run(*ctrl, *traj);
    flown += r.summary.flown_s;
    benchmark::DoNotOptimize(r.summary.rms_error_m.norm3d);
  }
  // Simulated seconds per wall second: the real-time factor.
  state.counters["realtime_factor"] = benchmark::Counter(flown, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DefaultFlight30s)->Unit(benchmark::kMillisecond);

// Minimum-snap solve (block-tridiagonal Cholesky, checked after the solve) for N segments:
// linear in N.
void BM_MinSnapSolve(benchmark::State& state) {
  const int segments = static_cast<int>(state.range(0));
  WaypointParams p;
  p.waypoints_ned_m.clear();
  for (int i = 0; i <= segments; ++i)
    p.waypoints_ned_m.emplace_back(std::cos(0.7 * i), std::sin(1.3 * i),
                                   -1.0 - 0.2 * std::sin(0.4 * i));
  p.segment_s.assign(static_cast<std::size_t>(segments), 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(MinSnapTrajectory(p).period_s());
  state.SetComplexityN(segments);
}
BENCHMARK(BM_MinSnapSolve)
    ->Arg(10)
    ->Arg(1000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

// Time allocation (fastest, 4 m/s speed limit and the default vehicle's thrust, tilt and yaw-rate
// limits) for a 50-waypoint path: step 1 (NLopt L-BFGS on the exact gradient), step 2 (scale)
// and the dense feasibility check of the result.
void BM_TimeAllocation50(benchmark::State& state) {
  WaypointParams p;
  p.waypoints_ned_m.clear();
  for (int i = 0; i < 50; ++i)
    p.waypoints_ned_m.emplace_back(2.0 * std::cos(0.7 * i), 2.0 * std::sin(1.3 * i),
                                   -1.5 - 0.3 * std::sin(0.4 * i));
  TimeAllocationParams params;
  params.limits.max_speed_mps = 4.0;
  int evaluations = 0;
  for (auto _ : state) {
    const TimeAllocation a = allocate_times(p, VehicleParams{}, params);
    evaluations = a.evaluations;
    benchmark::DoNotOptimize(a.duration_s);
  }
  state.counters["solves"] = evaluations;
}
BENCHMARK(BM_TimeAllocation50)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
