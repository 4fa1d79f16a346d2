#include "flatflight/core/controller_registry.h"

#include <array>

#include "flatflight/core/assert.h"
#include "flatflight/core/example_controller.h"
#include "flatflight/core/se3_controller.h"

namespace flatflight {
namespace {

using InverseMap = ControllerParams::InverseMap;

template <bool kFeedForward, InverseMap kMap>
void lqr_family(ControllerParams& lqr, PidParams& pid) {
  lqr.feed_forward = kFeedForward;
  lqr.inverse_map = kMap;
  pid.feed_forward = false;
}
template <bool kFeedForward>
void pid_family(ControllerParams& lqr, PidParams& pid) {
  lqr.feed_forward = true;
  lqr.inverse_map = InverseMap::kExact;
  pid.feed_forward = kFeedForward;
}

std::unique_ptr<PositionController> make_tracking(const VehicleParams& v,
                                                  const ControllerParams& lqr, const PidParams&,
                                                  const Trajectory& t, TrackingLqrCache* cache) {
  return std::make_unique<TrackingController>(v, lqr, t, cache);
}
std::unique_ptr<PositionController> make_pid(const VehicleParams& v, const ControllerParams&,
                                             const PidParams& pid, const Trajectory& t,
                                             TrackingLqrCache*) {
  return std::make_unique<PidPositionController>(v, pid, t);
}
std::unique_ptr<PositionController> make_se3(const VehicleParams& v, const ControllerParams&,
                                             const PidParams& pid, const Trajectory& t,
                                             TrackingLqrCache*) {
  return std::make_unique<Se3PositionController>(v, pid, t);
}
std::unique_ptr<PositionController> make_example(const VehicleParams& v, const ControllerParams&,
                                                 const PidParams& pid, const Trajectory& t,
                                                 TrackingLqrCache*) {
  return std::make_unique<ExamplePdController>(v, pid, t);
}

constexpr ControllerKind kKinds[] = {
    {ControllerType::kFlatness, "flatness",
     "LQR with integral action (eqs. 30-36); the reference acceleration and heading rate as "
     "feed-forward through the exact inverse map (eqs. 18-23)",
     true, true, lqr_family<true, InverseMap::kExact>, make_tracking},
    {ControllerType::kLqrNoFF, "lqr_no_ff",
     "the same LQR; hover input instead of the acceleration and heading-rate feed-forward", false,
     true, lqr_family<false, InverseMap::kExact>, make_tracking},
    {ControllerType::kPid, "pid",
     "PID per axis, gravity compensation, exact inverse map; no acceleration or heading-rate "
     "feed-forward",
     false, true, pid_family<false>, make_pid},
    {ControllerType::kPidFF, "pid_ff",
     "the same PID plus the reference acceleration and heading "
     "rate",
     false, true, pid_family<true>, make_pid},
    {ControllerType::kSe3, "se3",
     "the position loop of Lee, Leok & McClamroch (2010) with Goodarzi et al.'s integral term, "
     "the PID's gains, acceleration and heading-rate feed-forward",
     false, true, pid_family<false>, make_se3},
    {ControllerType::kSmallAngle, "small_angle",
     "the flatness controller's LQR and feed-forward through a small-angle, zero-yaw map", false,
     true, lqr_family<true, InverseMap::kSmallAngleZeroYaw>, make_tracking},
    {ControllerType::kPdFF, "pd_ff",
     "the template for a new controller (example_controller.h): PD with the reference "
     "acceleration and heading rate, the PID's kp, kd and k_heading, no integrator",
     false, false, pid_family<false>, make_example},
};

}  // namespace

std::span<const ControllerKind> controller_kinds() { return kKinds; }

const ControllerKind& controller_kind(ControllerType type) {
  const ControllerKind* k = find_row(kKinds, &ControllerKind::type, type);
  FF_DEMAND(k != nullptr);  // every ControllerType has a row
  return *k;
}

std::span<const EnumName<ControllerType>> enum_names(ControllerType) {
  static const auto names = names_of_rows(kKinds, &ControllerKind::type, &ControllerKind::name);
  return names;
}

const char* to_string(ControllerType t) { return enum_name(t); }

}  // namespace flatflight
