#pragma once
// Trajectories of the flat outputs: the paper's figure eight (eq. 29), a circle and a hover.

#include <optional>
#include <string>

#include "flatflight/core/enum_names.h"
#include "flatflight/core/trajectory.h"

namespace flatflight {

/// How the heading evolves.
struct HeadingProfile {
  enum class Mode {
    kConstant,   ///< psi = psi0
    kRotating,   ///< the trajectory's own rotation (eq. 29: omega/2; circle: its angular rate)
    kRate,       ///< psi = psi0 + rate_radps * t
    kWaypoints,  ///< planned paths only: a heading per waypoint, minimum-snap between them
    kAlongPath,  ///< planned paths only: facing the horizontal velocity (planning/along_path.h)
  };
  Mode mode = Mode::kConstant;
  double psi0_rad = 0.0;    ///< heading at t = 0 [rad]
  double rate_radps = 0.0;  ///< used when mode == kRate [rad/s]
  /// kAlongPath: below this horizontal speed the velocity's direction is not followed [m/s].
  double min_speed_mps = 0.1;
};

/// "constant", "rotating", "rate", "waypoints" or "along_path".
std::span<const EnumName<HeadingProfile::Mode>> enum_names(HeadingProfile::Mode);
const char* to_string(HeadingProfile::Mode mode);
/// Parses to_string's names; nullopt for anything else.
std::optional<HeadingProfile::Mode> parse_heading_mode(const std::string& name);

/// Eq. (29): pn = alpha cos(omega t / 2), pe = beta sin(omega t), pd = -gamma sin(omega t) - eta,
/// with omega = 4 pi / lap_s so that one lap (the period of pn) lasts lap_s (docs/paper.md, erratum
/// 5).
struct FigureEightParams {
  double alpha_m = 1.0;    ///< north amplitude [m]
  double beta_m = 0.75;    ///< east amplitude [m]
  double gamma_m = 0.5;    ///< down amplitude [m]
  double eta_m = 1.0;      ///< height bias: pd = ... - eta [m]
  double lap_s = 15.0;     ///< duration of one lap [s]
  HeadingProfile heading;  ///< kRotating gives eq. (29)'s psi = omega t / 2
  /// Empty when valid, otherwise a message naming the broken rule.
  std::string validate() const;
};

class FigureEight final : public Trajectory {
 public:
  /// Throws ConfigError when params.validate() fails.
  explicit FigureEight(const FigureEightParams& params);
  FlatOutput sample(double t_s) const override;
  double period_s() const override { return params_.lap_s; }
  std::optional<std::string> identity() const override;
  /// omega of eq. (29) [rad/s].
  double omega_radps() const { return omega_; }

 private:
  FigureEightParams params_;
  double omega_;
  double heading_rate_;
};

/// Horizontal circle: p = center + radius (cos(W t), sin(W t), 0), W = 2 pi / period_s.
struct CircleParams {
  Vec3 center_ned_m = Vec3(0.0, 0.0, -1.0);  ///< centre, NED [m]
  double radius_m = 1.0;                     ///< radius [m]
  double period_s = 10.0;                    ///< one lap [s]
  HeadingProfile heading;                    ///< kRotating: psi = psi0 + W t
  std::string validate() const;
};

class Circle final : public Trajectory {
 public:
  explicit Circle(const CircleParams& params);
  FlatOutput sample(double t_s) const override;
  double period_s() const override { return params_.period_s; }
  std::optional<std::string> identity() const override;

 private:
  CircleParams params_;
  double rate_;
  double heading_rate_;
};

/// Hover at a fixed point with a heading profile (kRotating is not defined for hover).
struct HoverParams {
  Vec3 p_ned_m = Vec3(0.0, 0.0, -1.0);  ///< hover point, NED [m]
  HeadingProfile heading;
  std::string validate() const;
};

class Hover final : public Trajectory {
 public:
  explicit Hover(const HoverParams& params);
  FlatOutput sample(double t_s) const override;
  double period_s() const override { return 0.0; }
  std::optional<std::string> identity() const override;

 private:
  HoverParams params_;
};

}  // namespace flatflight
