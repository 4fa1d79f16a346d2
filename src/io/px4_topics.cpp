#include "flatflight/io/px4_topics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>

#include "flatflight/bridge/thrust_model.h"
#include "flatflight/core/errors.h"
#include "flatflight/core/rotation.h"
#include "flatflight/io/csv_columns.h"

namespace flatflight::io {
namespace {

using Columns = std::map<std::string, std::vector<double>>;

struct Topic {
  std::string path;
  Columns columns;
  const std::vector<double>& t() const { return columns.at("timestamp"); }
};

Topic read_topic(const std::string& prefix, const std::string& topic,
                 const std::vector<std::string>& fields, bool required) {
  Topic t;
  t.path = prefix + "_" + topic + "_0.csv";
  if (!std::filesystem::exists(t.path)) {
    if (!required) return t;
    throw ConfigError(t.path + ": no such file (ulog2csv writes PREFIX_" + topic +
                      "_0.csv; is the prefix " + prefix + " right, and was " + topic + " logged?)");
  }
  std::vector<std::string> wanted = {"timestamp"};
  wanted.insert(wanted.end(), fields.begin(), fields.end());
  t.columns = read_csv_columns(t.path, wanted);
  const std::vector<double>& time = t.t();
  if (time.empty()) throw ConfigError(t.path + ": no rows");
  for (std::size_t i = 1; i < time.size(); ++i)
    if (!(time[i] >= time[i - 1]))
      throw ConfigError(t.path + ": timestamp goes back at row " + std::to_string(i + 1) + " (" +
                        std::to_string(time[i]) + " after " + std::to_string(time[i - 1]) + " us)");
  return t;
}

// The last row at or before t (rows sorted by time); -1 when none.
long at_or_before(const std::vector<double>& time, double t) {
  const auto it = std::upper_bound(time.begin(), time.end(), t);
  return static_cast<long>(it - time.begin()) - 1;
}

Eigen::Quaterniond quaternion(const Columns& c, const std::string& name, std::size_t i) {
  return Eigen::Quaterniond(c.at(name + "[0]")[i], c.at(name + "[1]")[i], c.at(name + "[2]")[i],
                            c.at(name + "[3]")[i])
      .normalized();
}

}  // namespace

Columns read_px4_topics(const std::string& prefix, const Px4ThrustCurve& thrust) {
  if (!(thrust.max_thrust_N > 0.0) || !(thrust.curve_factor >= 0.0 && thrust.curve_factor <= 1.0))
    throw ConfigError("the thrust curve: max_thrust_N must be > 0 and the curve factor in [0, 1]");
  const Topic pos = read_topic(prefix, "vehicle_local_position", {"vx", "vy", "vz"}, true);
  const Topic att = read_topic(prefix, "vehicle_attitude", {"q[0]", "q[1]", "q[2]", "q[3]"}, true);
  const Topic thr = read_topic(prefix, "vehicle_thrust_setpoint", {"xyz[2]"}, true);
  const Topic sp = read_topic(prefix, "vehicle_attitude_setpoint",
                              {"q_d[0]", "q_d[1]", "q_d[2]", "q_d[3]"}, false);
  const bool with_setpoint = !sp.columns.empty();
  double start = std::max({att.t().front(), thr.t().front()});
  if (with_setpoint) start = std::max(start, sp.t().front());
  const double end = att.t().back();
  Columns out;
  const double f = thrust.curve_factor;
  const double t0 = pos.t().front();
  for (std::size_t i = 0; i < pos.t().size(); ++i) {
    const double t = pos.t()[i];
    if (t < start || t > end) continue;
    const long a = at_or_before(att.t(), t);
    const auto ia = static_cast<std::size_t>(a);
    Eigen::Quaterniond q = quaternion(att.columns, "q", ia);
    if (ia + 1 < att.t().size() && att.t()[ia + 1] > att.t()[ia]) {
      const double w = (t - att.t()[ia]) / (att.t()[ia + 1] - att.t()[ia]);
      q = q.slerp(w, quaternion(att.columns, "q", ia + 1));
    }
    const EulerAngles e = euler_from_rotation(q.toRotationMatrix());
    const double u = -thr.columns.at("xyz[2]")[static_cast<std::size_t>(at_or_before(thr.t(), t))];
    out["t_s"].push_back((t - t0) * 1e-6);
    out["vn_mps"].push_back(pos.columns.at("vx")[i]);
    out["ve_mps"].push_back(pos.columns.at("vy")[i]);
    out["vd_mps"].push_back(pos.columns.at("vz")[i]);
    out["roll_rad"].push_back(e.roll_rad);
    out["pitch_rad"].push_back(e.pitch_rad);
    out["psi_rad"].push_back(e.yaw_rad);
    out["thrust_cmd_N"].push_back(thrust.max_thrust_N * bridge::thrust_fraction(u, f));
    if (with_setpoint) {
      const EulerAngles c = euler_from_rotation(
          quaternion(sp.columns, "q_d", static_cast<std::size_t>(at_or_before(sp.t(), t)))
              .toRotationMatrix());
      out["roll_cmd_rad"].push_back(c.roll_rad);
      out["pitch_cmd_rad"].push_back(c.pitch_rad);
    }
  }
  if (out["t_s"].size() < 2)
    throw ConfigError(prefix + ": the topics overlap in fewer than 2 samples of " + pos.path +
                      " (each topic's time span must cover part of the others')");
  return out;
}

}  // namespace flatflight::io
