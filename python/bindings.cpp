// pybind11 bindings of flatflight: trajectories, flatness and inverse maps, LQR, the tracking
// controller and the simulator. C++ flatflight::Error subclasses become Python exceptions with
// the same messages. Units are in every name and docstring (see docs/notation.md).

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <signal.h>

#include <memory>

#include "flatflight/campaign/batch_runner.h"
#include "flatflight/campaign/campaign_report.h"
#include "flatflight/campaign/campaign_spec.h"
#include "flatflight/core/cancellation.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/feasibility.h"
#include "flatflight/core/flatness_map.h"
#include "flatflight/core/lqr.h"
#include "flatflight/core/rotation.h"
#include "flatflight/core/tracking_controller.h"
#include "flatflight/core/trajectories.h"
#include "flatflight/flight/flight_config.h"
#include "flatflight/flight/flight_setup.h"
#include "flatflight/identification/aerodynamics_fit.h"
#include "flatflight/io/config.h"
#include "flatflight/io/flight_report.h"
#include "flatflight/io/output_file.h"
#include "flatflight/io/px4_topics.h"
#include "flatflight/planning/min_snap_trajectory.h"
#include "flatflight/planning/waypoint_planner.h"

namespace py = pybind11;
using namespace flatflight;

namespace {

// Ctrl-C in a long call that released the GIL: Python's own SIGINT handler only sets a flag its
// interpreter loop reads, so for the length of the call (in the main thread, where Python takes
// signals) a handler of ours requests the C++ loops' cancellation (core/cancellation.h); the
// Cancelled they throw becomes KeyboardInterrupt. Made with the GIL held.
class Interruptible {
 public:
  Interruptible() {
    const py::module_ threading = py::module_::import("threading");
    if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return;
    clear_cancel();
    struct sigaction sa = {};
    sa.sa_handler = [](int) { request_cancel(); };
    sigemptyset(&sa.sa_mask);
    installed_ = ::sigaction(SIGINT, &sa, &previous_) == 0;
  }
  ~Interruptible() {
    if (!installed_) return;
    ::sigaction(SIGINT, &previous_, nullptr);
    clear_cancel();
  }
  Interruptible(const Interruptible&) = delete;
  Interruptible& operator=(const Interruptible&) = delete;

 private:
  struct sigaction previous_ = {};
  bool installed_ = false;
};

// The poll of a flight's steps: a cancellation, or a signal Python has taken itself.
void poll_interrupt() {
  throw_if_cancelled();
  py::gil_scoped_acquire acquire;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

HeadingProfile heading_from(const std::string& mode, double psi0, double rate,
                            double min_speed = 0.1) {
  const auto parsed = parse_heading_mode(mode);
  if (!parsed)
    throw ConfigError("heading = '" + mode + "' is not allowed: use one of " +
                      enum_choices<HeadingProfile::Mode>());
  return HeadingProfile{*parsed, psi0, rate, min_speed};
}

// One entry per waypoint: None (pass through) or a dict of stop, hold_s, velocity_ned_mps,
// psi_rad, as in the configuration's map form.
std::vector<WaypointConstraint> constraints_from(const py::object& constraints) {
  std::vector<WaypointConstraint> out;
  if (constraints.is_none()) return out;
  for (const py::handle item : constraints) {
    WaypointConstraint c;
    if (!item.is_none()) {
      const py::dict d = py::reinterpret_borrow<py::dict>(item);
      for (const auto& kv : d) {
        const std::string k = py::str(kv.first);
        if (k == "stop")
          c.stop = kv.second.cast<bool>();
        else if (k == "hold_s")
          c.hold_s = kv.second.cast<double>();
        else if (k == "velocity_ned_mps")
          c.velocity_ned_mps = kv.second.cast<Vec3>();
        else if (k == "psi_rad")
          c.psi_rad = kv.second.cast<double>();
        else
          throw ConfigError("constraints: unknown key '" + k +
                            "'; allowed keys: stop, hold_s, velocity_ned_mps, psi_rad");
      }
    }
    out.push_back(c);
  }
  return out;
}

// (N, 3) array of NED points [m].
std::vector<Vec3> points_from(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw ConfigError("waypoints_ned_m must be an (N, 3) array of NED points [m]");
  std::vector<Vec3> out;
  const auto A = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(A(i, 0), A(i, 1), A(i, 2));
  return out;
}

py::array_t<double> points_to(const std::vector<Vec3>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto A = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) A(static_cast<py::ssize_t>(i), k) = points[i](k);
  return a;
}

// The vehicle's limits: defaults, with any of mass_kg, gravity_mps2, max_thrust_N,
// min_thrust_N, max_tilt_deg, max_yaw_rate_radps from a dict.
// The vehicle a path is planned and checked for, in the configuration's own schema: None (the
// default configuration's vehicle, the paper's hexacopter), the config's vehicle section as a
// dict ({"preset": "racer_5in", "mass_kg": 0.65, ...}, flown as given), or a whole
// configuration (a dict with a "vehicle" section, a YAML path or a list of them: the vehicle as
// its controller believes it, the scenario's mismatch applied, as `flatflight plan` judges).
// The rotors come with it, so the check is at the rotors as on the command line.
VehicleParams vehicle_from(const py::object& vehicle) {
  const py::module_ ff = py::module_::import("flatflight");
  if (vehicle.is_none()) return flight::parse_config("", {}).vehicle.controller_view({});
  if (py::isinstance<py::dict>(vehicle) && !vehicle.contains("vehicle")) {
    py::dict wrapped;
    wrapped["vehicle"] = vehicle;
    const std::string text = ff.attr("_yaml_text")(wrapped).cast<std::string>();
    return flight::parse_config(text, {}, {}, "vehicle").vehicle.controller_view({});
  }
  const std::string text = ff.attr("_yaml_text")(vehicle).cast<std::string>();
  const io::Config c = flight::parse_config(text, {}, {}, "vehicle");
  return c.vehicle.controller_view(c.scenario.mismatch);
}

PathLimits limits_from(double speed, double accel, double body_rate) {
  PathLimits l;
  l.max_speed_mps = speed;
  l.max_accel_mps2 = accel;
  l.max_body_rate_radps = body_rate;
  return l;
}

py::dict report_dict(const FeasibilityReport& r) {
  py::list peaks;
  for (const auto& q : r.peaks) {
    py::dict d;
    d["quantity"] = q.quantity;
    d["key"] = q.key;
    d["unit"] = q.unit;
    d["peak"] = q.peak;
    d["t_s"] = q.t_s;
    d["limit"] = q.limit;
    d["floor"] = q.floor;
    d["bound"] = q.bound;
    d["within"] = q.within();
    peaks.append(d);
  }
  py::dict d;
  d["peaks"] = peaks;
  d["feasible"] = r.feasible();
  d["time_scale"] = r.time_scale;
  d["table"] = r.table();
  return d;
}

py::dict flat_output_dict(const FlatOutput& y) {
  py::dict d;
  d["t_s"] = y.t_s;
  d["p_ned_m"] = y.p_ned_m;
  d["v_ned_mps"] = y.v_ned_mps;
  d["a_ned_mps2"] = y.a_ned_mps2;
  d["j_ned_mps3"] = y.j_ned_mps3;
  d["s_ned_mps4"] = y.s_ned_mps4;
  d["psi_rad"] = y.psi_rad;
  d["psi_rate_radps"] = y.psi_rate_radps;
  d["psi_accel_radps2"] = y.psi_accel_radps2;
  return d;
}

// Samples at every time of a 1-D array: vectors become (N, 3) arrays, scalars (N,).
py::dict sample_many(const Trajectory& traj,
                     py::array_t<double, py::array::c_style | py::array::forcecast> t) {
  if (t.ndim() != 1) throw ConfigError("t_s must be a number or a 1-D array of times");
  const py::ssize_t n = t.shape(0);
  auto vec = [n] { return py::array_t<double>({n, py::ssize_t{3}}); };
  py::array_t<double> p = vec(), v = vec(), a = vec(), j = vec(), s = vec();
  py::array_t<double> psi(n), psid(n), psidd(n);
  auto P = p.mutable_unchecked<2>(), V = v.mutable_unchecked<2>(), A = a.mutable_unchecked<2>(),
       J = j.mutable_unchecked<2>(), S = s.mutable_unchecked<2>();
  auto Q = psi.mutable_unchecked<1>(), Qd = psid.mutable_unchecked<1>(),
       Qdd = psidd.mutable_unchecked<1>();
  auto T = t.unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const FlatOutput y = traj.sample(T(i));
    for (int k = 0; k < 3; ++k) {
      P(i, k) = y.p_ned_m(k);
      V(i, k) = y.v_ned_mps(k);
      A(i, k) = y.a_ned_mps2(k);
      J(i, k) = y.j_ned_mps3(k);
      S(i, k) = y.s_ned_mps4(k);
    }
    Q(i) = y.psi_rad;
    Qd(i) = y.psi_rate_radps;
    Qdd(i) = y.psi_accel_radps2;
  }
  py::dict d;
  d["t_s"] = t;
  d["p_ned_m"] = p;
  d["v_ned_mps"] = v;
  d["a_ned_mps2"] = a;
  d["j_ned_mps3"] = j;
  d["s_ned_mps4"] = s;
  d["psi_rad"] = psi;
  d["psi_rate_radps"] = psid;
  d["psi_accel_radps2"] = psidd;
  return d;
}

FlatOutput flat_output_from(const py::dict& d) {
  FlatOutput y;
  auto vec = [&](const char* k, Vec3& out) {
    if (d.contains(k)) out = d[k].cast<Vec3>();
  };
  auto num = [&](const char* k, double& out) {
    if (d.contains(k)) out = d[k].cast<double>();
  };
  num("t_s", y.t_s);
  vec("p_ned_m", y.p_ned_m);
  vec("v_ned_mps", y.v_ned_mps);
  vec("a_ned_mps2", y.a_ned_mps2);
  vec("j_ned_mps3", y.j_ned_mps3);
  vec("s_ned_mps4", y.s_ned_mps4);
  num("psi_rad", y.psi_rad);
  num("psi_rate_radps", y.psi_rate_radps);
  num("psi_accel_radps2", y.psi_accel_radps2);
  return y;
}

// N flat outputs from a dict of arrays, as Trajectory.sample(array of times) returns them:
// vectors (N, 3), scalars (N,); a missing key is zero.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
std::vector<FlatOutput> flat_outputs_from(const py::dict& d, std::size_t n) {
  std::vector<FlatOutput> y(n);
  auto vec = [&](const char* k, Vec3 FlatOutput::*field) {
    if (!d.contains(k)) return;
    const Array a = Array::ensure(d[k]);
    if (!a || a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(n) || a.shape(1) != 3)
      throw ConfigError(std::string(k) + ": need an array of " + std::to_string(n) +
                        " x 3 numbers, as every other key has " + std::to_string(n) + " samples");
    const double* p = a.data();
    for (std::size_t i = 0; i < n; ++i) y[i].*field = Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  };
  auto num = [&](const char* k, double FlatOutput::*field) {
    if (!d.contains(k)) return;
    const Array a = Array::ensure(d[k]);
    if (!a || a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(n))
      throw ConfigError(std::string(k) + ": need an array of " + std::to_string(n) +
                        " numbers, as every other key has " + std::to_string(n) + " samples");
    for (std::size_t i = 0; i < n; ++i) y[i].*field = a.data()[i];
  };
  num("t_s", &FlatOutput::t_s);
  vec("p_ned_m", &FlatOutput::p_ned_m);
  vec("v_ned_mps", &FlatOutput::v_ned_mps);
  vec("a_ned_mps2", &FlatOutput::a_ned_mps2);
  vec("j_ned_mps3", &FlatOutput::j_ned_mps3);
  vec("s_ned_mps4", &FlatOutput::s_ned_mps4);
  num("psi_rad", &FlatOutput::psi_rad);
  num("psi_rate_radps", &FlatOutput::psi_rate_radps);
  num("psi_accel_radps2", &FlatOutput::psi_accel_radps2);
  return y;
}

// Columns of N rows: a scalar per row (N,) or a vector per row (N, k).
py::array_t<double> column(std::size_t n, std::size_t k = 1) {
  return k == 1 ? py::array_t<double>(static_cast<py::ssize_t>(n))
                : py::array_t<double>({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(k)});
}

// A Python object with sample(t_s) -> dict (as flat_output_from reads) and optionally a
// period_s attribute, as a Trajectory. Each call takes the GIL (the flight releases it).
class PythonTrajectory final : public Trajectory {
 public:
  explicit PythonTrajectory(py::object obj) : obj_(std::move(obj)) {
    py::gil_scoped_acquire acquire;
    if (py::hasattr(obj_, "period_s")) {
      py::object p = obj_.attr("period_s");
      period_ = PyCallable_Check(p.ptr()) ? p().cast<double>() : p.cast<double>();
    }
  }
  ~PythonTrajectory() override {
    py::gil_scoped_acquire acquire;
    obj_ = py::object();
  }
  FlatOutput sample(double t_s) const override {
    py::gil_scoped_acquire acquire;
    const py::object out = obj_.attr("sample")(t_s);
    if (!py::isinstance<py::dict>(out))
      throw ConfigError(
          "trajectory.sample(t) must return a dict of p_ned_m, v_ned_mps, "
          "a_ned_mps2, j_ned_mps3, s_ned_mps4, psi_rad, psi_rate_radps, "
          "psi_accel_radps2 (missing keys are zero)");
    FlatOutput y = flat_output_from(out.cast<py::dict>());
    y.t_s = t_s;
    return y;
  }
  double period_s() const override { return period_; }

 private:
  py::object obj_;
  double period_ = 0.0;
};

py::dict command_dict(const Command& c) {
  py::dict d;
  d["thrust_N"] = c.thrust_N;
  d["roll_rad"] = c.roll_rad;
  d["pitch_rad"] = c.pitch_rad;
  d["yaw_rate_radps"] = c.yaw_rate_radps;
  return d;
}

py::dict lqr_dict(const LqrResult& r) {
  py::dict d;
  d["K"] = r.K;
  d["S"] = r.S;
  d["closed_loop_eigenvalues"] = r.closed_loop_eigenvalues;
  d["relative_residual"] = r.relative_residual;
  d["sign_iterations"] = r.sign_iterations;
  d["newton_refinements"] = r.newton_refinements;
  return d;
}

// The trajectory a Python call names: None (the configuration's), a flatflight trajectory
// (kept alive by a reference to its Python object), or any object with sample(t) (adapted).
struct HeldTrajectory {
  std::shared_ptr<const Trajectory> owned;
  py::object keep;
  const Trajectory* get() const { return owned.get(); }
};

HeldTrajectory hold_trajectory(const py::object& trajectory, const io::Config& c) {
  HeldTrajectory h;
  if (trajectory.is_none()) {
    h.owned = io::make_trajectory(c.trajectory);
  } else if (py::isinstance<Trajectory>(trajectory)) {
    h.keep = trajectory;
    h.owned = std::shared_ptr<const Trajectory>(trajectory.cast<const Trajectory*>(),
                                                [](const Trajectory*) {});
  } else {
    if (!py::hasattr(trajectory, "sample"))
      throw ConfigError(
          "trajectory must be a flatflight trajectory or an object with sample(t_s) returning "
          "a dict of p_ned_m, v_ned_mps, ... (see flatflight.fly)");
    h.owned = std::make_shared<PythonTrajectory>(trajectory);
  }
  return h;
}

// A given trajectory's flight lasts duration_s (default: io::default_duration_s); its metrics'
// window is the configuration's rule for it (a planned path's whole, the hover after it apart).
void set_duration(io::Config& c, const Trajectory& t, const py::object& duration_s) {
  const double d = duration_s.is_none() ? io::default_duration_s(t) : duration_s.cast<double>();
  c.simulation.duration_s = d;
  io::resolve_metrics_window(c, t);
  if (!(c.simulation.metrics_start_s < d)) c.simulation.metrics_start_s = std::min(5.0, 0.25 * d);
}

// A configured controller with the trajectory it follows (kept alive together).
struct ConfiguredController {
  io::Config config;
  HeldTrajectory trajectory;
  std::unique_ptr<PositionController> controller;
};

std::shared_ptr<ConfiguredController> make_configured(const std::string& yaml,
                                                      const std::vector<std::string>& overrides,
                                                      const py::object& trajectory) {
  auto c = std::make_shared<ConfiguredController>();
  c->config = flight::parse_config(yaml, overrides);
  c->trajectory = hold_trajectory(trajectory, c->config);
  c->controller = flight::make_controller(c->config, *c->trajectory.get());
  return c;
}

// A stepped flight (sim::FlightSession) of a configuration, for Python loops.
struct SteppedFlight {
  io::Config config;
  HeldTrajectory trajectory;
  std::unique_ptr<sim::Simulator> simulator;
  std::unique_ptr<sim::FlightSession> session;
  void reset() { session = std::make_unique<sim::FlightSession>(*simulator, *trajectory.get()); }
};

std::shared_ptr<SteppedFlight> make_stepped(const std::string& yaml,
                                            const std::vector<std::string>& overrides,
                                            const py::object& trajectory,
                                            const py::object& duration_s) {
  auto f = std::make_shared<SteppedFlight>();
  f->config = flight::parse_config(yaml, overrides);
  f->trajectory = hold_trajectory(trajectory, f->config);
  if (!trajectory.is_none()) set_duration(f->config, *f->trajectory.get(), duration_s);
  f->simulator =
      std::make_unique<sim::Simulator>(f->config.vehicle, f->config.scenario, f->config.simulation);
  return f;
}

py::dict measurement_dict(const sim::FlightSession& s) {
  py::dict d;
  d["t_s"] = s.t_s();
  d["x"] = s.measurement().x;
  const EulerAngles& a = s.measurement().attitude;
  d["attitude_rad"] = Vec3(a.roll_rad, a.pitch_rad, a.yaw_rad);
  d["mixer_saturated"] = s.mixer_saturated();
  d["done"] = s.done();
  return d;
}

// A command dict (TrackingController.step's, or one written by hand) as a ControlOutput.
ControlOutput control_output_from(const py::dict& d, const Trajectory& trajectory, double t_s) {
  ControlOutput o;
  auto number = [&](const char* k, double fallback) {
    return d.contains(k) ? d[k].cast<double>() : fallback;
  };
  if (!d.contains("thrust_N"))
    throw ConfigError(
        "Simulator.step: the command needs thrust_N (and roll_rad, pitch_rad, "
        "yaw_rate_radps, or mode with q_ib and omega_b_radps)");
  o.command.thrust_N = number("thrust_N", 0.0);
  o.command.roll_rad = number("roll_rad", 0.0);
  o.command.pitch_rad = number("pitch_rad", 0.0);
  o.command.yaw_rate_radps = number("yaw_rate_radps", 0.0);
  if (d.contains("mode")) {
    const auto mode = parse_command_mode(d["mode"].cast<std::string>());
    if (!mode)
      throw ConfigError("Simulator.step: mode = '" + d["mode"].cast<std::string>() +
                        "' is not allowed: use attitude_yaw_rate, attitude_rates or rates");
    o.command.mode = *mode;
  }
  if (d.contains("q_ib")) {
    const Eigen::Vector4d q = d["q_ib"].cast<Eigen::Vector4d>();
    o.command.q_ib = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized();
  }
  if (d.contains("omega_b_radps")) o.command.omega_b_radps = d["omega_b_radps"].cast<Vec3>();
  if (d.contains("torque_b_Nm")) o.command.torque_b_Nm = d["torque_b_Nm"].cast<Vec3>();
  o.x_ref = d.contains("x_ref") ? d["x_ref"].cast<ControlState>()
                                : reference_state(trajectory.sample(t_s));
  if (d.contains("flags")) o.flags = d["flags"].cast<std::uint32_t>();
  if (!std::isfinite(o.command.thrust_N) || !o.command.omega_b_radps.allFinite() ||
      !o.command.torque_b_Nm.allFinite() || !std::isfinite(o.command.roll_rad) ||
      !std::isfinite(o.command.pitch_rad) || !std::isfinite(o.command.yaw_rate_radps))
    throw ConfigError("Simulator.step: the command holds NaN or Inf");
  return o;
}

py::dict step_dict(const ControlOutput& o) {
  py::dict d = command_dict(o.command);
  // The attitude modes' part of the command (command.h): mode, q_ib (w, x, y, z), rates, torque.
  d["mode"] = to_string(o.command.mode);
  const Eigen::Quaterniond& q = o.command.q_ib;
  d["q_ib"] = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  d["omega_b_radps"] = o.command.omega_b_radps;
  d["torque_b_Nm"] = o.command.torque_b_Nm;
  d["x_ref"] = o.x_ref;
  d["error"] = o.error;
  d["u_ref"] = o.u_ref;
  d["u"] = o.u;
  d["flags"] = o.flags;
  d["saturated"] = o.saturated();
  return d;
}

py::dict log_arrays(const std::vector<LogRow>& log) {
  const auto n = static_cast<py::ssize_t>(log.size());
  const py::ssize_t rotors = log.empty() ? 0 : log.front().rotor_speed_radps.size();
  py::array_t<double> t(n), x_ref({n, py::ssize_t{7}}), x({n, py::ssize_t{7}}),
      att({n, py::ssize_t{3}}), omega({n, py::ssize_t{3}}), cmd({n, py::ssize_t{4}}),
      rotor({n, rotors}), err({n, py::ssize_t{4}});
  py::array_t<std::uint32_t> flags(n);
  auto T = t.mutable_unchecked<1>();
  auto XR = x_ref.mutable_unchecked<2>(), X = x.mutable_unchecked<2>(),
       AT = att.mutable_unchecked<2>(), W = omega.mutable_unchecked<2>(),
       C = cmd.mutable_unchecked<2>(), R = rotor.mutable_unchecked<2>(),
       E = err.mutable_unchecked<2>();
  auto F = flags.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const LogRow& r = log[static_cast<std::size_t>(i)];
    T(i) = r.t_s;
    for (int k = 0; k < 7; ++k) XR(i, k) = r.x_ref(k), X(i, k) = r.x(k);
    AT(i, 0) = r.attitude.roll_rad, AT(i, 1) = r.attitude.pitch_rad, AT(i, 2) = r.attitude.yaw_rad;
    for (int k = 0; k < 3; ++k) W(i, k) = r.omega_b_radps(k);
    C(i, 0) = r.command.thrust_N, C(i, 1) = r.command.roll_rad, C(i, 2) = r.command.pitch_rad,
         C(i, 3) = r.command.yaw_rate_radps;
    for (py::ssize_t k = 0; k < rotors; ++k) R(i, k) = r.rotor_speed_radps(k);
    for (int k = 0; k < 4; ++k) E(i, k) = r.error(k);
    F(i) = r.flags;
  }
  py::dict d;
  d["t_s"] = t;
  d["x_ref"] = x_ref;
  d["x"] = x;
  d["attitude_rad"] = att;
  d["omega_b_radps"] = omega;
  d["command"] = cmd;
  d["rotor_speed_radps"] = rotor;
  d["error"] = err;
  d["flags"] = flags;
  return d;
}

}  // namespace

PYBIND11_MODULE(_flatflight, m) {
  m.doc() = "flatflight: differential-flatness trajectory tracking for multirotors (C++ core)";
  m.attr("__version__") = FLATFLIGHT_VERSION;

  static py::exception<Error> error(m, "Error", PyExc_ValueError);
  static py::exception<ConfigError> config_error(m, "ConfigError", error.ptr());
  static py::exception<InfeasibleTrajectoryError> infeasible(m, "InfeasibleTrajectoryError",
                                                             error.ptr());
  static py::exception<LqrError> lqr_error(m, "LqrError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Cancelled&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const InfeasibleTrajectoryError& e) {
      infeasible(e.what());
    } catch (const LqrError& e) {
      lqr_error(e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });

  py::class_<Trajectory, std::shared_ptr<Trajectory>>(
      m, "Trajectory",
      "A trajectory of the flat outputs (NED position [m], heading [rad]) and derivatives.")
      .def(
          "sample", [](const Trajectory& t, double t_s) { return flat_output_dict(t.sample(t_s)); },
          py::arg("t_s"),
          "Flat outputs at time t_s [s]: dict of p_ned_m, v_ned_mps, a_ned_mps2, j_ned_mps3, "
          "s_ned_mps4 (3-vectors), psi_rad, psi_rate_radps, psi_accel_radps2.")
      .def("sample", &sample_many, py::arg("t_s"),
           "Samples at a 1-D numpy array of times [s]: vectors as (N, 3) arrays, scalars (N,).")
      .def("period_s", &Trajectory::period_s, "one lap [s] (0 for hover)");

  py::class_<FigureEight, Trajectory, std::shared_ptr<FigureEight>>(
      m, "FigureEight", "The paper's figure eight, eq. (29), with omega = 4 pi / lap_s.")
      .def(py::init([](double alpha_m, double beta_m, double gamma_m, double eta_m, double lap_s,
                       const std::string& heading, double psi0_rad, double heading_rate_radps) {
             FigureEightParams p;
             p.alpha_m = alpha_m, p.beta_m = beta_m, p.gamma_m = gamma_m, p.eta_m = eta_m;
             p.lap_s = lap_s;
             p.heading = heading_from(heading, psi0_rad, heading_rate_radps);
             return std::make_shared<FigureEight>(p);
           }),
           py::arg("alpha_m") = 1.0, py::arg("beta_m") = 0.75, py::arg("gamma_m") = 0.5,
           py::arg("eta_m") = 1.0, py::arg("lap_s") = 15.0, py::arg("heading") = "constant",
           py::arg("psi0_rad") = 0.0, py::arg("heading_rate_radps") = 0.0)
      .def("omega_radps", &FigureEight::omega_radps);

  py::class_<Circle, Trajectory, std::shared_ptr<Circle>>(m, "Circle", "Horizontal circle.")
      .def(py::init([](const Vec3& center_ned_m, double radius_m, double period_s,
                       const std::string& heading, double psi0_rad, double heading_rate_radps) {
             CircleParams p;
             p.center_ned_m = center_ned_m, p.radius_m = radius_m, p.period_s = period_s;
             p.heading = heading_from(heading, psi0_rad, heading_rate_radps);
             return std::make_shared<Circle>(p);
           }),
           py::arg("center_ned_m") = Vec3(0, 0, -1), py::arg("radius_m") = 1.0,
           py::arg("period_s") = 10.0, py::arg("heading") = "constant", py::arg("psi0_rad") = 0.0,
           py::arg("heading_rate_radps") = 0.0);

  py::class_<Hover, Trajectory, std::shared_ptr<Hover>>(m, "Hover", "Hover at a point.")
      .def(py::init([](const Vec3& p_ned_m, const std::string& heading, double psi0_rad,
                       double heading_rate_radps) {
             HoverParams p;
             p.p_ned_m = p_ned_m;
             p.heading = heading_from(heading, psi0_rad, heading_rate_radps);
             return std::make_shared<Hover>(p);
           }),
           py::arg("p_ned_m") = Vec3(0, 0, -1), py::arg("heading") = "constant",
           py::arg("psi0_rad") = 0.0, py::arg("heading_rate_radps") = 0.0);

  py::class_<MinSnapTrajectory, Trajectory, std::shared_ptr<MinSnapTrajectory>>(
      m, "MinSnapTrajectory",
      "Minimum-snap path through NED waypoints [m], at rest at both ends; segment times [s] "
      "given, or distance / speed_mps [m/s]; constraints: per waypoint None or a dict of "
      "stop (bool), hold_s [s], velocity_ned_mps [m/s].")
      .def(py::init([](const py::array_t<double, py::array::c_style | py::array::forcecast>&
                           waypoints_ned_m,
                       const std::vector<double>& segment_s, double speed_mps,
                       const std::string& heading, double psi0_rad, double heading_rate_radps,
                       const py::object& constraints, double heading_min_speed_mps) {
             WaypointParams p;
             p.waypoints_ned_m = points_from(waypoints_ned_m);
             p.segment_s = segment_s;
             p.speed_mps = speed_mps;
             p.heading = heading_from(heading, psi0_rad, heading_rate_radps, heading_min_speed_mps);
             p.constraints = constraints_from(constraints);
             return std::make_shared<MinSnapTrajectory>(p);
           }),
           py::arg("waypoints_ned_m"), py::arg("segment_s") = std::vector<double>{},
           py::arg("speed_mps") = 0.5, py::arg("heading") = "constant", py::arg("psi0_rad") = 0.0,
           py::arg("heading_rate_radps") = 0.0, py::arg("constraints") = py::none(),
           py::arg("heading_min_speed_mps") = 0.1)
      .def("knot_times_s", &MinSnapTrajectory::knot_times_s, "times the waypoints are reached [s]")
      .def("segment_s", &MinSnapTrajectory::segment_s,
           "durations of the segments, holds included [s]")
      .def("snap_cost_gradient", &MinSnapTrajectory::snap_cost_gradient,
           "d snap_cost / d T_i per segment [m^2/s^8]")
      .def("snap_cost", &MinSnapTrajectory::snap_cost, "integral of squared snap [m^2/s^7]");

  m.def(
      "plan_waypoints",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& waypoints_ned_m,
         const py::object& constraints, const std::vector<double>& segment_s, double speed_mps,
         const std::string& heading, double psi0_rad, double heading_min_speed_mps,
         const py::object& time_allocation, double time_weight, double max_speed_mps,
         double max_accel_mps2, double max_body_rate_radps, double corridor_m,
         const py::object& vehicle) {
        WaypointPlanParams params;
        params.path.waypoints_ned_m = points_from(waypoints_ned_m);
        params.path.constraints = constraints_from(constraints);
        params.path.segment_s = segment_s;
        params.path.speed_mps = speed_mps;
        params.path.heading = heading_from(heading, psi0_rad, 0.0, heading_min_speed_mps);
        params.corridor_m = corridor_m;
        const PathLimits limits = limits_from(max_speed_mps, max_accel_mps2, max_body_rate_radps);
        if (!time_allocation.is_none()) {
          const std::string mode = py::str(time_allocation);
          TimeAllocationParams a;
          if (mode == "weighted")
            a.objective = TimeAllocationParams::Objective::kWeighted;
          else if (mode != "fastest")
            throw ConfigError("time_allocation = '" + mode +
                              "' is not allowed: use None, 'fastest' or 'weighted'");
          a.time_weight = time_weight;
          a.limits = limits;
          params.allocation = a;
        }
        const VehicleParams v = vehicle_from(vehicle);
        WaypointPlan plan;
        {
          Interruptible interruptible;
          py::gil_scoped_release release;
          plan = plan_waypoints(params, v);
        }
        auto traj = std::make_shared<MinSnapTrajectory>(plan.path);
        py::dict d;
        d["trajectory"] = traj;
        d["waypoints_ned_m"] = points_to(plan.path.waypoints_ned_m);
        d["segment_s"] = py::array_t<double>(static_cast<py::ssize_t>(plan.path.segment_s.size()),
                                             plan.path.segment_s.data());
        py::array_t<bool> inserted(static_cast<py::ssize_t>(plan.inserted.size()));
        for (std::size_t i = 0; i < plan.inserted.size(); ++i)
          inserted.mutable_at(static_cast<py::ssize_t>(i)) = plan.inserted[i];
        d["inserted"] = inserted;
        d["duration_s"] = traj->period_s();
        d["snap_cost"] = traj->snap_cost();
        d["max_corridor_distance_m"] = plan.max_corridor_distance_m;
        d["report"] =
            report_dict(feasibility_report(*traj, v, 0.0, traj->period_s(), 0.01, limits));
        return d;
      },
      py::arg("waypoints_ned_m"), py::arg("constraints") = py::none(),
      py::arg("segment_s") = std::vector<double>{}, py::arg("speed_mps") = 0.5,
      py::arg("heading") = "constant", py::arg("psi0_rad") = 0.0,
      py::arg("heading_min_speed_mps") = 0.1, py::arg("time_allocation") = py::none(),
      py::arg("time_weight") = 1.0, py::arg("max_speed_mps") = NAN, py::arg("max_accel_mps2") = NAN,
      py::arg("max_body_rate_radps") = NAN, py::arg("corridor_m") = NAN,
      py::arg("vehicle") = py::none(),
      "Plans a minimum-snap path: time_allocation None (segment_s or speed_mps), 'fastest' or "
      "'weighted' (time_weight [m^2/s^8]) under the vehicle's limits and max_speed_mps, "
      "max_accel_mps2, max_body_rate_radps; corridor_m [m] around the straight polygon. vehicle: "
      "None (the default configuration's, the paper's hexacopter), the configuration's vehicle "
      "section as a dict (e.g. {'preset': 'racer_5in', 'mass_kg': 0.65}), or a whole "
      "configuration (a dict with a vehicle section, a YAML path or a list of them: the vehicle "
      "as its controller believes it); its rotors are checked too. "
      "Returns a dict: trajectory, waypoints_ned_m (N, 3), segment_s, inserted (bool, N), "
      "duration_s, snap_cost, max_corridor_distance_m, report (as check()).");

  m.def("_merged_config_text", &io::merged_config_text, py::arg("paths"),
        "The YAML files merged in order as --config merges them (later keys win).");

  m.def(
      "check",
      [](const Trajectory& trajectory, double t0_s, const py::object& t1_s, double dt_s,
         const py::object& vehicle, double max_speed_mps, double max_accel_mps2,
         double max_body_rate_radps) {
        const double t1 = t1_s.is_none() ? trajectory.period_s() : t1_s.cast<double>();
        if (!(dt_s > 0.0) || !(t1 >= t0_s) || (t1 - t0_s) / dt_s > 1e8)
          throw ConfigError("check: need dt_s > 0, t1_s >= t0_s and at most 1e8 samples");
        const VehicleParams v = vehicle_from(vehicle);
        const PathLimits limits = limits_from(max_speed_mps, max_accel_mps2, max_body_rate_radps);
        FeasibilityReport r;
        {
          Interruptible interruptible;
          py::gil_scoped_release release;
          r = feasibility_report(trajectory, v, t0_s, t1, dt_s, limits);
        }
        return report_dict(r);
      },
      py::arg("trajectory"), py::arg("t0_s") = 0.0, py::arg("t1_s") = py::none(),
      py::arg("dt_s") = 0.01, py::arg("vehicle") = py::none(), py::arg("max_speed_mps") = NAN,
      py::arg("max_accel_mps2") = NAN, py::arg("max_body_rate_radps") = NAN,
      "The peak of every limited quantity of the trajectory's feed-forward on [t0_s, t1_s] "
      "(default: one period) every dt_s, bounded between the samples, for the vehicle as "
      "plan_waypoints takes it: a dict of peaks (quantity, key, unit, peak, t_s, limit, within), "
      "feasible, time_scale (the exact slow-down that makes it feasible), table.");

  m.def(
      "reference_state",
      [](const py::dict& y) { return ControlState(reference_state(flat_output_from(y))); },
      py::arg("y"), "Eq. (13): x_r = (pn, pe, pd [m], vn, ve, vd [m/s], psi [rad]).");
  m.def(
      "reference_input",
      [](const py::dict& y, double g) {
        return ControlInput(reference_input(flat_output_from(y), g));
      },
      py::arg("y"), py::arg("gravity_mps2") = 9.80665,
      "Eqs. (27)-(28): u_r = (a - g e3 [m/s^2], psi' [rad/s]).");
  m.def("thrust_acceleration", &thrust_acceleration, py::arg("thrust_N"), py::arg("roll_rad"),
        py::arg("pitch_rad"), py::arg("psi_rad"), py::arg("mass_kg"),
        "Eq. (15): inertial thrust acceleration [m/s^2, NED].");
  m.def(
      "thrust_attitude_from_acceleration",
      [](const Vec3& u_p, double psi, double mass) {
        const ThrustAttitude a = thrust_attitude_from_acceleration(u_p, psi, mass);
        py::dict d;
        d["thrust_N"] = a.thrust_N;
        d["roll_rad"] = a.roll_rad;
        d["pitch_rad"] = a.pitch_rad;
        d["status"] = a.status == MapStatus::kOk ? "ok" : to_string(a.status);
        return d;
      },
      py::arg("u_p_mps2"), py::arg("psi_rad"), py::arg("mass_kg"),
      "Inverse map f_p^-1 (eqs. 18-22 derived from eq. 5): thrust [N], roll, pitch [rad], "
      "status ('ok' or the singularity).");
  m.def("yaw_rate_command", &yaw_rate_command, py::arg("psi_rate_radps"), py::arg("roll_rad"),
        py::arg("pitch_rad"), py::arg("pitch_rate_radps"), "Eq. (23): yaw-rate command r [rad/s].");
  m.def(
      "feed_forward",
      [](const py::dict& y, double mass, double g) {
        const FeedForward ff = feed_forward(flat_output_from(y), mass, g);
        py::dict d = command_dict(ff.command);
        d["roll_rate_radps"] = ff.tilt_rates.roll_rate_radps;
        d["pitch_rate_radps"] = ff.tilt_rates.pitch_rate_radps;
        d["omega_b_radps"] = ff.omega_b_radps;
        d["status"] = ff.status == MapStatus::kOk ? "ok" : to_string(ff.status);
        return d;
      },
      py::arg("y"), py::arg("mass_kg"), py::arg("gravity_mps2") = 9.80665,
      "Full feed-forward of a flat output: (T [N], phi, theta [rad], r [rad/s]), tilt rates "
      "and body rates [rad/s].");
  m.def("wrap_angle", &wrap_angle, py::arg("angle_rad"), "Wraps to (-pi, pi].");

  // The same maps over N samples in one call (the package's wrappers pick them for arrays): a
  // Python loop over rows took 218 ms for 10^4 samples.
  m.def(
      "_feed_forward_many",
      [](const py::dict& d, std::size_t n, double mass, double g) {
        const std::vector<FlatOutput> y = flat_outputs_from(d, n);
        auto T = column(n), phi = column(n), theta = column(n), r = column(n), p = column(n),
             q = column(n), w = column(n, 3);
        py::list status;
        for (std::size_t i = 0; i < n; ++i) {
          const FeedForward ff = feed_forward(y[i], mass, g);
          T.mutable_at(i) = ff.command.thrust_N;
          phi.mutable_at(i) = ff.command.roll_rad;
          theta.mutable_at(i) = ff.command.pitch_rad;
          r.mutable_at(i) = ff.command.yaw_rate_radps;
          p.mutable_at(i) = ff.tilt_rates.roll_rate_radps;
          q.mutable_at(i) = ff.tilt_rates.pitch_rate_radps;
          for (int k = 0; k < 3; ++k) w.mutable_at(i, k) = ff.omega_b_radps(k);
          status.append(ff.status == MapStatus::kOk ? "ok" : to_string(ff.status));
        }
        py::dict out;
        out["thrust_N"] = T, out["roll_rad"] = phi, out["pitch_rad"] = theta;
        out["yaw_rate_radps"] = r, out["roll_rate_radps"] = p, out["pitch_rate_radps"] = q;
        out["omega_b_radps"] = w;
        out["status"] = py::array(status);
        return out;
      },
      py::arg("y"), py::arg("n"), py::arg("mass_kg"), py::arg("gravity_mps2") = 9.80665);
  m.def(
      "_reference_state_many",
      [](const py::dict& d, std::size_t n) {
        const std::vector<FlatOutput> y = flat_outputs_from(d, n);
        auto x = column(n, 7);
        for (std::size_t i = 0; i < n; ++i) {
          const ControlState s = reference_state(y[i]);
          for (int k = 0; k < 7; ++k) x.mutable_at(i, k) = s(k);
        }
        return x;
      },
      py::arg("y"), py::arg("n"));
  m.def(
      "_reference_input_many",
      [](const py::dict& d, std::size_t n, double g) {
        const std::vector<FlatOutput> y = flat_outputs_from(d, n);
        auto u = column(n, 4);
        for (std::size_t i = 0; i < n; ++i) {
          const ControlInput s = reference_input(y[i], g);
          for (int k = 0; k < 4; ++k) u.mutable_at(i, k) = s(k);
        }
        return u;
      },
      py::arg("y"), py::arg("n"), py::arg("gravity_mps2") = 9.80665);
  m.def(
      "_thrust_attitude_many",
      [](const Array& u_p, const Array& psi, double mass) {
        if (u_p.ndim() != 2 || u_p.shape(1) != 3 || psi.ndim() != 1 || psi.shape(0) != u_p.shape(0))
          throw ConfigError("u_p_mps2: need an (N, 3) array and psi_rad N headings");
        const auto n = static_cast<std::size_t>(u_p.shape(0));
        auto T = column(n), phi = column(n), theta = column(n);
        py::list status;
        for (std::size_t i = 0; i < n; ++i) {
          const Vec3 u(u_p.at(i, 0), u_p.at(i, 1), u_p.at(i, 2));
          const ThrustAttitude a = thrust_attitude_from_acceleration(u, psi.at(i), mass);
          T.mutable_at(i) = a.thrust_N;
          phi.mutable_at(i) = a.roll_rad;
          theta.mutable_at(i) = a.pitch_rad;
          status.append(a.status == MapStatus::kOk ? "ok" : to_string(a.status));
        }
        py::dict out;
        out["thrust_N"] = T, out["roll_rad"] = phi, out["pitch_rad"] = theta;
        out["status"] = py::array(status);
        return out;
      },
      py::arg("u_p_mps2"), py::arg("psi_rad"), py::arg("mass_kg"));

  m.def(
      "lqr",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
         const Eigen::MatrixXd& R) { return lqr_dict(linear_quadratic_regulator(A, B, Q, R)); },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"),
      "Continuous-time LQR: dict of K, S, closed_loop_eigenvalues, relative_residual.");
  m.def(
      "_design_gains",
      [](const std::string& yaml, const std::vector<std::string>& overrides) {
        return lqr_dict(design_tracking_lqr(flight::parse_config(yaml, overrides).controller.lqr));
      },
      py::arg("yaml"), py::arg("overrides"));
  m.def(
      "_config_yaml",
      [](const std::string& yaml, const std::vector<std::string>& overrides) {
        return io::dump_config(flight::parse_config(yaml, overrides));
      },
      py::arg("yaml"), py::arg("overrides"));

  m.def(
      "config_keys",
      [] {
        py::list keys;
        for (const io::ConfigKey& k : io::config_keys()) {
          py::dict d;
          d["path"] = k.path;
          d["kind"] = k.kind;
          d["default"] = k.default_value;
          d["doc"] = k.doc;
          keys.append(d);
        }
        return keys;
      },
      "Every configuration key (path, kind, default, doc) from the field lists the reader and "
      "the writer use, in the order `flatflight config` prints them (docs/configuration.md).");

  py::class_<ConfiguredController, std::shared_ptr<ConfiguredController>>(m, "_Controller")
      .def(py::init(&make_configured), py::arg("yaml"), py::arg("overrides"),
           py::arg("trajectory") = py::none())
      .def(
          "step",
          [](ConfiguredController& c, double t_s, const ControlState& x) {
            return step_dict(c.controller->step(t_s, x));
          },
          py::arg("t_s"), py::arg("x"))
      .def(
          "step_with_attitude",
          [](ConfiguredController& c, double t_s, const ControlState& x, const Vec3& rpy_rad) {
            return step_dict(c.controller->step_with_attitude(
                t_s, x, EulerAngles{rpy_rad.x(), rpy_rad.y(), rpy_rad.z()}));
          },
          py::arg("t_s"), py::arg("x"), py::arg("attitude_rad"))
      .def("reset", [](ConfiguredController& c) { c.controller->reset(); });

  py::class_<SteppedFlight, std::shared_ptr<SteppedFlight>>(m, "_Simulator")
      .def(py::init(&make_stepped), py::arg("yaml"), py::arg("overrides"),
           py::arg("trajectory") = py::none(), py::arg("duration_s") = py::none())
      .def("reset",
           [](SteppedFlight& f) {
             f.reset();
             return measurement_dict(*f.session);
           })
      .def(
          "step",
          [](SteppedFlight& f, const py::dict& command) {
            if (!f.session) throw ConfigError("Simulator.step: call reset() first");
            if (f.session->done())
              throw ConfigError("Simulator.step: the flight is over (see done); reset() it");
            f.session->step(control_output_from(command, *f.trajectory.get(), f.session->t_s()));
            return measurement_dict(*f.session);
          },
          py::arg("command"))
      .def("result", [](SteppedFlight& f) {
        if (!f.session) throw ConfigError("Simulator.result: call reset() first");
        const sim::FlightResult r = f.session->finish();
        const io::Config& c = f.config;
        const std::string summary =
            io::summary_json(r.summary, c.scenario.name, io::to_string(c.controller.type),
                             to_string(c.trajectory.heading().mode), r.diverged, r.message)
                .dump();
        f.session.reset();
        return py::make_tuple(log_arrays(r.log), summary);
      });

  m.def(
      "_fly",
      [](const std::string& yaml, const std::vector<std::string>& overrides) {
        const io::Config c = flight::parse_config(yaml, overrides);
        sim::FlightResult r;
        {
          Interruptible interruptible;  // the pre-flight check too
          py::gil_scoped_release release;
          r = flight::fly(c, poll_interrupt);
        }
        const std::string heading = to_string(c.trajectory.heading().mode);
        const std::string summary =
            io::summary_json(r.summary, c.scenario.name, io::to_string(c.controller.type), heading,
                             r.diverged, r.message)
                .dump();
        return py::make_tuple(log_arrays(r.log), summary);
      },
      py::arg("yaml"), py::arg("overrides"));

  m.def(
      "_fly_trajectory",
      [](const std::string& yaml, const std::vector<std::string>& overrides,
         const py::object& trajectory, const py::object& duration_s) {
        io::Config c = flight::parse_config(yaml, overrides);
        // A flatflight trajectory is flown as it is; any other object through its sample(t).
        const HeldTrajectory held = hold_trajectory(trajectory, c);
        const Trajectory* traj = held.get();
        set_duration(c, *traj, duration_s);
        sim::FlightResult r;
        {
          Interruptible interruptible;
          py::gil_scoped_release release;
          r = flight::fly(c, *traj, poll_interrupt);
        }
        const std::string summary =
            io::summary_json(r.summary, c.scenario.name, io::to_string(c.controller.type), "given",
                             r.diverged, r.message)
                .dump();
        return py::make_tuple(log_arrays(r.log), summary);
      },
      py::arg("yaml"), py::arg("overrides"), py::arg("trajectory"), py::arg("duration_s"));

  // Campaigns (campaign/): a spec resolved into one text, run slice by slice (a Dask task's
  // work) with the GIL released, and the report of the gathered table.
  m.def(
      "_read_px4_topics",
      [](const std::string& prefix, double max_thrust_N, double curve_factor) {
        const auto cols = io::read_px4_topics(prefix, {max_thrust_N, curve_factor});
        py::dict d;
        for (const auto& [name, values] : cols)
          d[py::str(name)] =
              py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
        return d;
      },
      py::arg("prefix"), py::arg("max_thrust_N"), py::arg("curve_factor") = 0.0,
      "A PX4 log's topics exported by ulog2csv, in log.csv's column names (io/px4_topics.h).");
  m.def(
      "_fit_aerodynamics",
      [](py::array_t<double, py::array::c_style | py::array::forcecast> t,
         py::array_t<double, py::array::c_style | py::array::forcecast> v,
         py::array_t<double, py::array::c_style | py::array::forcecast> att,
         py::array_t<double, py::array::c_style | py::array::forcecast> thrust,
         py::array_t<double, py::array::c_style | py::array::forcecast> angle_cmd, double mass_kg) {
        const py::ssize_t n = t.ndim() == 1 ? t.shape(0) : -1;
        const auto shaped = [n](const py::array& a, py::ssize_t cols) {
          return cols == 0 ? a.ndim() == 1 && a.shape(0) == n
                           : a.ndim() == 2 && a.shape(0) == n && a.shape(1) == cols;
        };
        if (n < 0 || !shaped(v, 3) || !shaped(att, 3) || !shaped(thrust, 0) ||
            !(angle_cmd.size() == 0 || shaped(angle_cmd, 2)))
          throw ConfigError(
              "fit_aerodynamics: t_s (N), v_ned_mps (N, 3), attitude_rad (N, 3), thrust_cmd_N "
              "(N) and angle_cmd_rad (N, 2) or empty are needed");
        identification::LogSamples s;
        const double *T = t.data(), *V = v.data(), *A = att.data(), *F = thrust.data();
        for (py::ssize_t i = 0; i < n; ++i) {
          s.t_s.push_back(T[i]);
          s.v_ned_mps.emplace_back(V[3 * i], V[3 * i + 1], V[3 * i + 2]);
          s.attitude.push_back({A[3 * i], A[3 * i + 1], A[3 * i + 2]});
          s.thrust_cmd_N.push_back(F[i]);
          if (angle_cmd.size() != 0) {
            s.roll_cmd_rad.push_back(angle_cmd.data()[2 * i]);
            s.pitch_cmd_rad.push_back(angle_cmd.data()[2 * i + 1]);
          }
        }
        identification::FitOptions o;
        o.mass_kg = mass_kg;
        const identification::AerodynamicsFit f = identification::fit_aerodynamics(s, o);
        const double period = n >= 2 ? (T[n - 1] - T[0]) / static_cast<double>(n - 1) : 0.01;
        py::dict d;
        d["thrust_scale"] = f.thrust_scale;
        d["rotor_drag_b_per_s"] = f.rotor_drag_b_per_s;
        d["quadratic_per_m"] = f.quadratic_per_m;
        d["thrust_lag_s"] = f.thrust_lag_s;
        d["attitude_lag_s"] = f.attitude_lag_s;
        d["residual_rms_mps2"] = f.residual_rms_mps2;
        d["unexplained_rms_mps2"] = f.unexplained_rms_mps2;
        d["keys"] = identification::fitted_keys(f, o, period);
        return d;
      },
      py::arg("t_s"), py::arg("v_ned_mps"), py::arg("attitude_rad"), py::arg("thrust_cmd_N"),
      py::arg("angle_cmd_rad"), py::arg("mass_kg"));
  m.def(
      "_campaign_resolve",
      [](const std::string& path) {
        const campaign::CampaignSpec s = campaign::load_campaign(path);
        return py::make_tuple(campaign::resolved_yaml(s), s.flights * s.controllers.size(), s.name);
      },
      py::arg("path"));
  m.def(
      "_campaign_header",
      [](const std::string& resolved) {
        return campaign::flights_csv_header(campaign::parse_campaign(resolved, ".", "campaign"));
      },
      py::arg("resolved"));
  m.def(
      "_campaign_run",
      [](const std::string& resolved, std::size_t first, std::size_t last, unsigned threads) {
        const campaign::CampaignSpec s = campaign::parse_campaign(resolved, ".", "campaign");
        const std::size_t jobs = s.flights * s.controllers.size();
        if (!(first <= last && last <= jobs))
          throw ConfigError("campaign: jobs [" + std::to_string(first) + ", " +
                            std::to_string(last) + ") are not allowed: the campaign has " +
                            std::to_string(jobs));
        std::string rows;
        {
          Interruptible interruptible;
          py::gil_scoped_release release;
          campaign::RunOptions o;
          o.threads = threads;
          rows = campaign::flights_csv_rows(campaign::run_jobs(s, first, last, o));
        }
        return rows;
      },
      py::arg("resolved"), py::arg("first"), py::arg("last"), py::arg("threads") = 1);
  m.def(
      "_campaign_report",
      [](const std::string& resolved, const std::string& csv, const std::string& spec_path,
         const std::string& name) {
        campaign::CampaignSpec s = campaign::parse_campaign(resolved, ".", name);
        const auto records = campaign::records_from_csv(s, csv);
        return py::make_tuple(campaign::summary_json(s, records).dump(2),
                              campaign::summary_table(s, records, spec_path));
      },
      py::arg("resolved"), py::arg("csv"), py::arg("spec_path"), py::arg("name"));
  // The results into out_dir through the one transactional writer `flatflight campaign` uses
  // (io::RunDirectory: a new, empty or earlier-run directory only, replaced whole, never a
  // half-written or mixed result, permissions from the umask).
  m.def(
      "_campaign_write",
      [](const std::string& resolved, const std::string& csv, const std::string& summary,
         const std::string& out_dir) {
        const campaign::CampaignSpec s = campaign::parse_campaign(resolved, ".", "campaign");
        io::RunDirectory out(out_dir);
        out.write("flights.csv", csv);
        out.write("summary.json", summary + "\n");
        out.write("base.yaml", s.base_yaml);
        out.commit();
      },
      py::arg("resolved"), py::arg("csv"), py::arg("summary"), py::arg("out_dir"));
}
