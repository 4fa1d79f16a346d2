#pragma once
// The plant: rigid body (rigid_body.h) + rotors with first-order motors (airframe.h) + drag
// (environment.h). A step integrates the rigid body by classical fixed-step RK4, with the motor
// speeds at the stage times taken from the motors' exact solution under the held command. The
// state is packed in one fixed-size vector so that a step never allocates:
//   [p_ned (3), v_ned (3), q_ib (w, x, y, z) (4), omega_b (3), rotor speeds (kMaxRotors)]
// (rotor slots past the airframe's count stay zero).

#include <Eigen/Core>
#include <memory>

#include "flatflight/sim/airframe.h"
#include "flatflight/sim/environment.h"
#include "flatflight/sim/rigid_body.h"

namespace flatflight::sim {
namespace kernel {
template <class T>
struct PlantCoefficients;  // the step's coefficients (src/sim/plant_kernel.h, internal)
}
constexpr int kPlantStateSize = 13 + kMaxRotors;
using PlantVector = Eigen::Matrix<double, kPlantStateSize, 1>;
using RotorSlots = Eigen::Matrix<double, kMaxRotors, 1>;

struct PlantState {
  RigidBodyState body;
  RotorVector rotor_speed_radps;  ///< one entry per rotor [rad/s]
};

PlantVector pack(const PlantState& s);
PlantState unpack(const PlantVector& x, int rotor_count);

class Plant {
 public:
  /// drag.enabled switches the aerodynamics on, `aero` picks the model (environment.h) and
  /// `rotor` holds the rotor model's coefficients.
  Plant(const RigidBodyParams& body, const AirframeParams& airframe, const DragParams& drag,
        AeroModel aero = AeroModel::kLinear, const RotorAeroParams& rotor = {});
  Plant(const Plant& other);
  Plant& operator=(const Plant& other);
  Plant(Plant&&) noexcept;
  Plant& operator=(Plant&&) noexcept;
  ~Plant();

  /// x' for commanded rotor speeds [rad/s] (already inside the motor limits, zero in empty
  /// slots) and wind [m/s, NED].
  PlantVector derivative(const PlantVector& x, const RotorSlots& speed_cmd_radps,
                         const Vec3& wind_ned_mps) const;
  /// One step of h [s]: clamps the command to the motor limits, advances the motors exactly and
  /// the rigid body by RK4, and renormalises the quaternion. Not thread-safe (caches exp(-h/tau)).
  void step(PlantVector& x, const RotorSlots& speed_cmd_radps, const Vec3& wind_ned_mps,
            double h_s) const;
  /// Pads a per-rotor vector into the fixed slots.
  RotorSlots slots(const RotorVector& per_rotor) const;
  int rotor_count() const { return n_; }
  /// Whether it flies the rotor aerodynamics (the step computes its terms only then).
  bool rotor_aero() const { return rotor_aero_; }

 private:
  friend class LockstepFlights;
  /// The step's coefficients for h (the motors' solution is cached for the last h).
  const kernel::PlantCoefficients<double>& coefficients(double h_s) const;

  int n_;
  double tau_;
  bool rotor_aero_ = false;
  /// Zero where not set: the empty rotor slots and, with drag off, the drag terms.
  std::unique_ptr<kernel::PlantCoefficients<double>> c_;
};

}  // namespace flatflight::sim
