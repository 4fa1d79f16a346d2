#pragma once
// One closed-loop flight: the position controller (100 Hz, motion-capture measurements) ->
// on-board attitude controller (500 Hz) -> mixer -> motors -> rigid body (RK4 at 1 kHz), with
// the scenario's drag, wind, sensor noise, latency and model mismatch.

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "flatflight/core/feasibility.h"
#include "flatflight/core/flight_log.h"
#include "flatflight/core/position_controller.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"
#include "flatflight/sim/airframe.h"
#include "flatflight/sim/attitude_controller.h"
#include "flatflight/sim/environment.h"
#include "flatflight/sim/mixer.h"
#include "flatflight/sim/motion_capture.h"
#include "flatflight/sim/plant.h"
#include "flatflight/sim/rigid_body.h"
#include "flatflight/sim/scenario.h"

namespace flatflight::sim {

/// The physical vehicle.
struct VehicleModel {
  std::string preset = "hexa_paper";  ///< the preset it started from (vehicle_presets.h)
  RigidBodyParams body;
  AirframeParams airframe;
  AttitudeControllerParams attitude;
  double max_tilt_rad = 35.0 * kDegToRad;  ///< tilt limit of the position controller [rad]
  double max_yaw_rate_radps = 3.0;         ///< yaw-rate limit [rad/s]
  double max_body_rate_radps = 6.0;        ///< roll/pitch-rate limit of rate commands [rad/s]
  std::string validate() const;
  /// What the position controller believes, with the scenario's mass mismatch applied.
  VehicleParams controller_view(const ModelMismatchParams& mismatch) const;
};

/// The default hexacopter: hexa_x, 0.3 m arms, see RigidBodyParams and AirframeParams.
VehicleModel default_hexacopter();

/// Bounds that keep a flight's time and memory finite (SimulationParams::validate).
constexpr double kMaxPhysicsRate_hz = 1e5;
constexpr double kMaxDuration_s = 1e5;
constexpr double kMaxPhysicsSteps = 1e8;
constexpr double kMaxLogRows = 1e6;

struct SimulationParams {
  double physics_rate_hz = 1000.0;  ///< RK4 rate [Hz]
  double control_rate_hz = 100.0;   ///< position-controller rate [Hz]
  double duration_s = 30.0;         ///< flight length [s]
  double metrics_start_s = 5.0;     ///< errors are counted from this time on [s]
  /// ... up to this time [s], the rest reported apart (the hover after a planned path); NaN: to
  /// the end of the flight.
  double metrics_end_s = std::numeric_limits<double>::quiet_NaN();
  /// The error bound the figures draw [m]; NaN: trajectory.corridor_m when set, else the
  /// paper's (0.10 m with a constant heading, 0.15 m otherwise).
  double error_bound_m = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t seed = 1;           ///< seed for wind and sensor noise
  double divergence_limit_m = 5.0;  ///< stop when the position error exceeds this [m]
  bool force = false;               ///< fly even when the pre-flight feasibility check fails
  std::string validate() const;
};

struct FlightResult {
  std::vector<LogRow> log;
  FlightSummary summary;
  bool diverged = false;
  std::string message;  ///< why the flight stopped early (empty when it completed)
};

class Simulator {
 public:
  /// Validates everything (ConfigError).
  Simulator(const VehicleModel& vehicle, const ScenarioParams& scenario,
            const SimulationParams& sim);

  /// Flies the controller along the trajectory, starting on the reference at t = 0 (position,
  /// velocity, attitude and body rates from the flatness map). Unless sim.force, refuses an
  /// infeasible trajectory first (InfeasibleTrajectoryError naming the time and limit).
  /// `poll`, when given, is called about every 1e5 physics steps; it may throw to stop the
  /// flight (the Python module raises KeyboardInterrupt from it on Ctrl-C).
  /// keep_log = false: the summary only (the same numbers), no log rows kept.
  FlightResult run(PositionController& controller, const Trajectory& trajectory,
                   const std::function<void()>& poll = {}, bool keep_log = true) const;

 private:
  friend class FlightSession;
  VehicleModel vehicle_;
  ScenarioParams scenario_;
  SimulationParams sim_;
};

/// One flight, stepped at the control rate by the caller: for a controller of one's own (or
/// one in another process). Simulator::run is this loop with a PositionController:
///   FlightSession s(simulator, trajectory);
///   while (!s.done()) s.step(controller.step_with_attitude(s.t_s(), s.measurement().x, ...));
///   FlightResult r = s.finish();
/// Between two steps the vehicle flies the last command for one control period (its attitude
/// loop, mixer, motors and plant at their own rates). Deterministic for a given config and seed.
class FlightSession {
 public:
  /// Starts on the reference at t = 0 (as Simulator::run; the same feasibility check, unless
  /// simulation.force, through `feasibility` when given). The trajectory is only read here
  /// (the controller tracks it).
  FlightSession(const Simulator& simulator, const Trajectory& trajectory,
                std::function<void()> poll = {}, FeasibilityCache* feasibility = nullptr);
  /// Time of the current control step [s].
  double t_s() const { return static_cast<double>(k_) * dt_; }
  /// The motion-capture measurement of this control step (the scenario's noise and latency).
  const Measurement& measurement() const { return measurement_; }
  /// Whether the vehicle's mixer could not deliver the last command.
  bool mixer_saturated() const { return mixer_saturated_; }
  /// The flight is over (its duration flown, or diverged): no more step().
  bool done() const { return done_; }
  /// Why it is done early: the divergence (empty while it has not diverged).
  const std::string& divergence() const { return result_.message; }
  /// Logs this step with the controller's output (its reference, error and flags) and flies
  /// out.command until the next control step. new_command = false: the command is the one the
  /// vehicle already holds, received earlier (its setpoint keeps propagating from then on).
  /// Precondition: !done().
  void step(const ControlOutput& out, bool new_command = true);
  /// The controller's turn as Simulator::run takes it: the mixer's saturation reported to it,
  /// it stepped with this step's measurement, and its output flown. Precondition: !done().
  void step(PositionController& controller);
  /// A flat ground at this depth [m, NED down]: the vehicle cannot sink below it, and resting
  /// on it it is level (its heading kept) and still. None by default (the flights of `fly`).
  void set_ground(double down_m) {
    ground_down_m_ = down_m;
    on_ground_ = x_(2) >= down_m;
  }
  /// false: step() keeps no log rows (a long-running simulated autopilot, a campaign's
  /// flights); finish()'s summary is the same, accumulated row by row.
  void set_logging(bool on) { logging_ = on; }
  /// The true state (for telemetry of what an autopilot's estimator would know).
  const Vec3& true_p_ned_m() const { return p_; }
  const Vec3& true_v_ned_mps() const { return v_; }
  const Eigen::Quaterniond& true_q_ib() const { return q_; }
  const Vec3& true_omega_b_radps() const { return omega_; }
  /// Whether the vehicle rests on the ground (set_ground) now.
  bool on_ground() const { return on_ground_; }
  /// The log and its summary; the session is done afterwards.
  FlightResult finish();

 private:
  friend class LockstepFlights;
  void arrive();  // take in the state of step k_, run physics until a control step
  // One physics step from k_ to k_ + 1; false when the plant is left to LockstepFlights
  // (plant_outside_), which steps it and calls plant_stepped().
  bool physics();
  void after_plant();
  void plant_stepped();
  void touch_ground();
  VehicleModel vehicle_;
  ScenarioParams scenario_;
  SimulationParams sim_;
  std::function<void()> poll_;
  std::chrono::steady_clock::time_point wall_start_;
  double dt_;
  long steps_, control_div_, attitude_div_;
  Plant plant_;
  Mixer mixer_;
  AttitudeController attitude_;
  WindModel wind_;
  MotionCapture mocap_;
  PlantVector x_;
  RotorSlots speed_cmd_;
  Command command_;
  Vec3 wind_now_ = Vec3::Zero();
  Vec3 p_ = Vec3::Zero(), v_ = Vec3::Zero(), omega_ = Vec3::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  EulerAngles e_;
  Measurement measurement_;
  FlightResult result_;
  SummaryAccumulator stats_;
  double last_t_s_ = 0.0;
  long k_ = 0, control_phase_ = 0, attitude_phase_ = 0;
  double t_command_ = 0.0;
  double ground_down_m_ = std::numeric_limits<double>::quiet_NaN();
  bool logging_ = true, on_ground_ = false, plant_outside_ = false, plant_pending_ = false;
  bool control_tick_ = false, attitude_tick_ = false, mixer_saturated_ = false, done_ = false;
};

/// Simulator::run's loop on a session made by the caller: the controller reset, then stepped
/// at every control step with the measurement, to the end; the session's result.
FlightResult fly_session(FlightSession& session, PositionController& controller);

}  // namespace flatflight::sim
