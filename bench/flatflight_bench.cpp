// Speed targets of flatflight, measured (never asserted in unit tests):
//   tracking-controller step <= 1 us; 11-state Riccati solve + gain <= 100 us;
//   the default 30 s flight (1 kHz physics) >= 2000 x real time.
// Run: build/bench/flatflight_bench --benchmark_repetitions=9
// --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "flatflight/core/tracking_controller.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/io/config.h"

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

}  // namespace

BENCHMARK_MAIN();
