#pragma once
// Text forms of flight results and reference profiles: CSV logs, summary.json, tables.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flatflight/core/lqr.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"
#include "flatflight/planning/min_snap_trajectory.h"
#include "flatflight/sim/simulator.h"

namespace flatflight::io {

/// The columns of `flatflight reference`, in order.
extern const char* const kReferenceColumns;

/// Feed-forward profile sampled every 1/rate_hz on [0, duration_s] as CSV text (header +
/// rows). Throws InfeasibleTrajectoryError at the first sample where the map is singular.
std::string reference_csv(const Trajectory& trajectory, const VehicleParams& vehicle,
                          double rate_hz, double duration_s);

/// pieces.csv of a planned path: per segment and axis (n, e, d) t0_s, duration_s and the
/// coefficients c0..c7 [m] of p(t) = sum_j c_j tau^j, tau = (t - t0_s) / duration_s in [0, 1].
std::string pieces_csv(const MinSnapTrajectory& trajectory);

/// profile.csv of a planned path sampled every 1/rate_hz over its duration: t, position,
/// velocity, acceleration, jerk, snap (NED, SI units in the header) and heading, its rate and
/// its acceleration.
std::string profile_csv(const Trajectory& trajectory, double rate_hz);

/// plan.csv of a planned path for the vehicle, every 1/rate_hz: what its feasibility check
/// limits, per sample: position, speed, tilt [deg], thrust [N], body rates p, q, r [rad/s]
/// (the full flatness map) and every rotor's speed [rad/s] through the allocation
/// (vehicle.rotors; none when unknown). Singular samples are skipped.
std::string plan_samples_csv(const Trajectory& trajectory, const VehicleParams& vehicle,
                             double rate_hz);

/// log.csv: time, reference, true state, attitude, rates, commands, rotor speeds, errors.
std::string flight_log_csv(const std::vector<LogRow>& log);

/// summary.json content.
nlohmann::json summary_json(const FlightSummary& s, const std::string& scenario,
                            const std::string& controller, const std::string& heading,
                            bool diverged, const std::string& message);

/// A human-readable summary table.
std::string summary_table(const FlightSummary& s, const std::string& title);

/// The LQR design as text: gain, closed-loop eigenvalues, residual.
std::string gains_text(const LqrResult& r);

/// The LQR design as JSON (full precision): K (rows), S (rows), closed_loop_eigenvalues
/// (pairs of real, imaginary), relative_residual.
nlohmann::json gains_json(const LqrResult& r);

}  // namespace flatflight::io
