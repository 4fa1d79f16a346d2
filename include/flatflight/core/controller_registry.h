#pragma once
// The position controllers flatflight flies, one row each (controller_registry.cpp): its type,
// the name a configuration uses (controller.type), what it uses beyond position and velocity
// feedback, the commands it can send, the switches its type sets in the shared parameters, and
// how it is built. The configuration's names and "use one of" message, `flatflight compare`
// and the flight set-up all read this table.
//
// Adding a controller: its own header and source (a PositionController; the template is
// example_controller.h, `pd_ff`), an enumerator in ControllerType and one row in
// controller_kinds(). Its gains come from ControllerParams (LQR family) or PidParams (PID
// family), so it needs no configuration keys of its own.

#include <memory>
#include <span>

#include "flatflight/core/command.h"
#include "flatflight/core/controller_params.h"
#include "flatflight/core/enum_names.h"
#include "flatflight/core/pid_controller.h"
#include "flatflight/core/position_controller.h"
#include "flatflight/core/tracking_controller.h"
#include "flatflight/core/trajectory.h"
#include "flatflight/core/vehicle_params.h"

namespace flatflight {

enum class ControllerType { kFlatness, kLqrNoFF, kPid, kPidFF, kSe3, kSmallAngle, kPdFF };

struct ControllerKind {
  ControllerType type;
  const char* name;     ///< controller.type
  const char* summary;  ///< what it uses beyond position and velocity feedback
  /// Flies controller.output = attitude_rates and rates besides attitude_yaw_rate.
  bool attitude_modes;
  /// Flown by `flatflight compare` (the template is not).
  bool compared;
  /// Sets the switches that follow from the type (feed-forward, inverse map) in the shared
  /// parameters.
  void (*configure)(ControllerParams& lqr, PidParams& pid);
  /// The controller for `trajectory` (which must outlive it), with the vehicle as the
  /// controller believes it; an LQR design through `cache` when given.
  std::unique_ptr<PositionController> (*make)(const VehicleParams& believed,
                                              const ControllerParams& lqr, const PidParams& pid,
                                              const Trajectory& trajectory,
                                              TrackingLqrCache* cache);
};

/// Every controller, in the order `compare` flies them.
std::span<const ControllerKind> controller_kinds();
/// The row of `type` (every enumerator has one).
const ControllerKind& controller_kind(ControllerType type);

/// The names of controller_kinds(), for enum_names.h.
std::span<const EnumName<ControllerType>> enum_names(ControllerType);
const char* to_string(ControllerType t);

}  // namespace flatflight
