#pragma once
// Text forms of flight results and reference profiles: CSV logs, summary.json, tables.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flatflight/core/lqr.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"
#include "flatflight/sim/simulator.h"

namespace flatflight::io {

/// The columns of `flatflight reference`, in order.
extern const char* const kReferenceColumns;

/// Feed-forward profile sampled every 1/rate_hz on [0, duration_s] as CSV text (header +
/// rows). Throws InfeasibleTrajectoryError at the first sample where the map is singular.
std::string reference_csv(const Trajectory& trajectory, const VehicleParams& vehicle,
                          double rate_hz, double duration_s);

/// log.csv: time, reference, true state, attitude, rates, commands, rotor speeds, errors.
std::string flight_log_csv(const std::vector<sim::LogRow>& log);

/// summary.json content.
nlohmann::json summary_json(const sim::FlightSummary& s, const std::string& scenario,
                            const std::string& controller, const std::string& heading,
                            bool diverged, const std::string& message);

/// A human-readable summary table.
std::string summary_table(const sim::FlightSummary& s, const std::string& title);

/// The LQR design as text: gain, closed-loop eigenvalues, residual.
std::string gains_text(const LqrResult& r);

/// The LQR design as JSON (full precision): K (rows), S (rows), closed_loop_eigenvalues
/// (pairs of real, imaginary), relative_residual.
nlohmann::json gains_json(const LqrResult& r);

}  // namespace flatflight::io
