// Speed targets of flatflight, measured (never asserted in unit tests):
//   tracking-controller step <= 1 us, with the full feed-forward too; 11-state Riccati solve +
//   gain <= 100 us;
//   the default 30 s flight (1 kHz physics) >= 2000 x real time;
//   offboard: one telemetry frame in (bytes) to its setpoint frame out (bytes) <= 50 us;
//   campaign: 200 flights of the paper's 30 s experiment on 1 and 2 threads (the issue's
//   target: >= 5000 simulated seconds per wall second per core).
// Run: build/bench/flatflight_bench --benchmark_repetitions=9
// --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>

#include "flatflight/bridge/mavlink_frame.h"
#include "flatflight/bridge/mavlink_messages.h"
#include "flatflight/campaign/batch_runner.h"
#include "flatflight/campaign/campaign_spec.h"
#include "flatflight/core/tracking_controller.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/io/config.h"
#include "flatflight/offboard/offboard_client.h"
#include "flatflight/planning/min_snap_trajectory.h"
#include "flatflight/planning/time_allocation.h"
#include "flatflight/sim/simulator.h"
#include "flatflight/sitl/simulated_autopilot.h"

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
// that also closes the attitude: target <= 1 us. With the disturbance estimation on (issue
// 22: at most 1.2x the step without it).
void full_feed_forward_step(benchmark::State& state, CommandMode mode, bool estimating = false) {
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
  cp.disturbance.enabled = estimating;
  cp.disturbance.bandwidth_radps = 20.0;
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
void BM_TrackingControllerStepAttitudeRatesEstimating(benchmark::State& state) {
  full_feed_forward_step(state, CommandMode::kAttitudeRates, true);
}
BENCHMARK(BM_TrackingControllerStepAttitudeRatesEstimating);

void BM_RiccatiSolve11States(benchmark::State& state) {
  const ControllerParams p;
  for (auto _ : state) benchmark::DoNotOptimize(design_tracking_lqr(p));
}
BENCHMARK(BM_RiccatiSolve11States)->Unit(benchmark::kMicrosecond);

void BM_DefaultFlight30s(benchmark::State& state) {
  const io::Config c = flight::parse_config("", {});
  const auto traj = io::make_trajectory(c.trajectory);
  const auto ctrl = flight::make_controller(c, *traj);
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

// A 50-waypoint path over a 4 m x 4 m area, 1.2 to 1.8 m up.
WaypointParams fifty_waypoints() {
  WaypointParams p;
  p.waypoints_ned_m.clear();
  for (int i = 0; i < 50; ++i)
    p.waypoints_ned_m.emplace_back(2.0 * std::cos(0.7 * i), 2.0 * std::sin(1.3 * i),
                                   -1.5 - 0.3 * std::sin(0.4 * i));
  return p;
}

// Time allocation (fastest, 4 m/s speed limit and the default vehicle's thrust, tilt and yaw-rate
// limits) for that path: step 1 (NLopt L-BFGS on the exact gradient), step 2 (scale) and the
// bounded feasibility check of the result.
void BM_TimeAllocation50(benchmark::State& state) {
  const WaypointParams p = fifty_waypoints();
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

// The same 50 waypoints for the default hexacopter as the controller believes it, rotors
// included (every rotor's speed through the full flatness map and the mixer's allocation).
void BM_TimeAllocation50AtTheRotors(benchmark::State& state) {
  const WaypointParams p = fifty_waypoints();
  const VehicleParams v = sim::default_hexacopter().controller_view({});
  TimeAllocationParams params;
  params.limits.max_speed_mps = 4.0;
  for (auto _ : state) benchmark::DoNotOptimize(allocate_times(p, v, params).duration_s);
}
BENCHMARK(BM_TimeAllocation50AtTheRotors)->Unit(benchmark::kMillisecond);

// That path planned fastest at the rotors (4 m/s limit), for the checks and the solve below.
struct FiftyAtTheRotors {
  VehicleParams vehicle = sim::default_hexacopter().controller_view({});
  TimeAllocationParams params;
  WaypointParams path = fifty_waypoints();
  FiftyAtTheRotors() {
    params.limits.max_speed_mps = 4.0;
    path.segment_s = allocate_times(path, vehicle, params).segment_s;
  }
};

// The check of that plan at the rotors, bounded between its samples (feasibility.h), against
// the solve of the same path (BM_MinSnapSolve50): the ratio.
void BM_BoundedCheck50AtTheRotors(benchmark::State& state) {
  const FiftyAtTheRotors f;
  const MinSnapTrajectory traj(f.path);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        feasibility_report(traj, f.vehicle, 0.0, traj.period_s(), 0.01, f.params.limits)
            .feasible());
}
BENCHMARK(BM_BoundedCheck50AtTheRotors)->Unit(benchmark::kMillisecond);

// The exact check's verdict alone (feasible_time_scale: what the time allocation asks) of the
// same plan: the bounds until every limited quantity is proven within its limit.
void BM_VerdictCheck50AtTheRotors(benchmark::State& state) {
  const FiftyAtTheRotors f;
  const MinSnapTrajectory traj(f.path);
  long boxes = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        feasible_time_scale(traj, f.vehicle, 0.0, traj.period_s(), 0.01, f.params.limits, &boxes));
  state.counters["boxes"] = static_cast<double>(boxes);
}
BENCHMARK(BM_VerdictCheck50AtTheRotors)->Unit(benchmark::kMillisecond);

void BM_MinSnapSolve50(benchmark::State& state) {
  const FiftyAtTheRotors f;
  for (auto _ : state) benchmark::DoNotOptimize(MinSnapTrajectory(f.path).period_s());
}
BENCHMARK(BM_MinSnapSolve50)->Unit(benchmark::kMillisecond);

// Telemetry in to setpoint out, as `flatflight offboard` does it per state message: an
// ODOMETRY frame's bytes parsed, decoded, one flatness-controller step on the mission, the
// SET_ATTITUDE_TARGET packed and framed into bytes. The client is brought into its flying
// phase first by the simulated autopilot in lockstep; the frames then come pre-encoded (the
// autopilot's work), 100 Hz apart.
void BM_OffboardTelemetryToSetpoint(benchmark::State& state) {
  const io::Config c = flight::parse_config("", {});
  const auto trajectory = io::make_trajectory(c.trajectory);
  sim::SimulationParams simulation = c.simulation;
  simulation.duration_s = 600.0;
  sitl::SimulatedAutopilot ap(c.vehicle, c.scenario, simulation, {});
  offboard::OffboardClient client(
      c.link, c.vehicle.controller_view(c.scenario.mismatch),
      [&c](const Trajectory& t) { return flight::make_controller(c, t); }, *trajectory,
      c.simulation.duration_s, true);
  bridge::FrameWriter to_client(1, 1), to_ap(245, 191);
  bridge::MavlinkParser client_parser, ap_parser;
  std::vector<bridge::Payload> a, b;
  std::vector<bridge::MavlinkFrame> frames;
  std::uint8_t buf[bridge::kMaxFrameBytes];
  const auto carry = [&](std::vector<bridge::Payload>& from, bridge::FrameWriter& w,
                         bridge::MavlinkParser& p) {
    frames.clear();
    for (const auto& m : from) p.push(buf, bridge::write(w, m, buf), frames);
    from.clear();
  };
  while (client.phase() != offboard::Phase::kFlying || client.log().size() < 100) {
    client.on_tick(ap.t_s(), b);
    carry(b, to_ap, ap_parser);
    for (const auto& f : frames) ap.on_frame(f, a);
    ap.step(a);
    carry(a, to_client, client_parser);
    for (const auto& f : frames) client.on_frame(f, ap.t_s(), b);
    carry(b, to_ap, ap_parser);
    for (const auto& f : frames) ap.on_frame(f, a);
    a.clear();
  }
  // 20 s of ODOMETRY frames at 100 Hz of a vehicle on the mission's reference (they cycle every
  // 2000 iterations: the clock then steps back, which the controller takes as a zero-length step).
  std::vector<std::vector<std::uint8_t>> inbound;
  const double t0 = ap.t_s();
  const double mission_t0 = client.log().back().t_s;
  for (int i = 0; i < 2000; ++i) {
    bridge::Odometry o;
    o.time_usec = static_cast<std::uint64_t>((t0 + 0.01 * i) * 1e6);
    const FlatOutput y = client.mission()->sample(mission_t0 + 0.01 * i);
    o.x_m = static_cast<float>(y.p_ned_m.x());
    o.y_m = static_cast<float>(y.p_ned_m.y());
    o.z_m = static_cast<float>(y.p_ned_m.z());
    o.child_frame_id = 1;  // velocity in NED
    o.vx_mps = static_cast<float>(y.v_ned_mps.x());
    o.vy_mps = static_cast<float>(y.v_ned_mps.y());
    o.vz_mps = static_cast<float>(y.v_ned_mps.z());
    const std::size_t n = bridge::write(to_client, bridge::pack(o), buf);
    inbound.emplace_back(buf, buf + n);
  }
  bridge::MavlinkParser parser;
  bridge::FrameWriter writer(245, 191);
  std::vector<bridge::MavlinkFrame> in;
  std::vector<bridge::Payload> out;
  std::uint8_t outbound[bridge::kMaxFrameBytes];
  std::size_t i = 0, sent = 0;
  for (auto _ : state) {
    const auto& bytes = inbound[i++ % inbound.size()];
    in.clear();
    parser.push(bytes.data(), bytes.size(), in);
    for (const auto& f : in) client.on_frame(f, t0 + 0.01 * static_cast<double>(i), out);
    for (const auto& p : out) sent += bridge::write(writer, p, outbound);
    out.clear();
    benchmark::DoNotOptimize(outbound);
  }
  if (client.phase() == offboard::Phase::kDone) state.SkipWithError(client.message().c_str());
  state.counters["bytes_out"] = static_cast<double>(sent) / static_cast<double>(i);
}
// Fixed iterations: the client logs every step (about 0.3 kB).
BENCHMARK(BM_OffboardTelemetryToSetpoint)->Iterations(20000)->Unit(benchmark::kMicrosecond);

// The campaign runner's fast path (no logs) over the paper's experiment, no value drawn.
// The parameters block of config/robustness.yaml, as it is in the file.
std::string robustness_parameters() {
  std::ifstream in(std::string(FLATFLIGHT_SOURCE_DIR) + "/config/robustness.yaml");
  std::string line, out;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("parameters:", 0) == 0) {
      inside = true;
      continue;
    }
    if (inside && line.rfind("  ", 0) == 0)
      out += line + "\n";
    else if (inside && !line.empty() && line[0] != '#')
      break;
  }
  return out;
}

void BM_Campaign200Flights(benchmark::State& state) {
  const campaign::CampaignSpec spec = campaign::parse_campaign("flights: 200\n", ".", "bench");
  campaign::RunOptions o;
  o.threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(campaign::run_jobs(spec, 0, 200, o));
  const double simulated = 200.0 * 30.0 * static_cast<double>(state.iterations());
  state.counters["sim_s_per_s_per_core"] = benchmark::Counter(
      simulated / static_cast<double>(state.range(0)), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Campaign200Flights)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime();

// The same flights with config/robustness.yaml's draws (the flatness controller only): every
// flight a different vehicle and world, so no cache of the repeated flight above helps. On one
// thread, simulated seconds per wall second is per CPU second.
void BM_CampaignWithDraws200Flights(benchmark::State& state) {
  const std::string spec_text = std::string("base: ") + FLATFLIGHT_SOURCE_DIR +
                                "/config/paper.yaml\n"
                                "set: [environment.wind.enabled=true]\n"
                                "flights: 200\nseed: 1\ncontrollers: [flatness]\n"
                                "parameters:\n" +
                                robustness_parameters();
  const campaign::CampaignSpec spec = campaign::parse_campaign(spec_text, ".", "bench");
  campaign::RunOptions o;
  o.threads = static_cast<unsigned>(state.range(0));
  double simulated = 0.0;
  for (auto _ : state)
    for (const auto& r : campaign::run_jobs(spec, 0, 200, o)) simulated += r.summary.flown_s;
  state.counters["sim_s_per_s_per_core"] = benchmark::Counter(
      simulated / static_cast<double>(state.range(0)), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CampaignWithDraws200Flights)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
