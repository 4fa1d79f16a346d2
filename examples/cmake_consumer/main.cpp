// Flies nothing: designs the paper's controller and prints the hover command, to show that an
// installed flatflight::core links and runs.
#include <flatflight/core/tracking_controller.h>
#include <flatflight/core/trajectories.h>

#include <cstdio>

int main() {
  const flatflight::FigureEight traj{flatflight::FigureEightParams{}};
  flatflight::TrackingController ctrl(flatflight::VehicleParams{}, flatflight::ControllerParams{},
                                      traj);
  const auto out = ctrl.step(0.0, flatflight::reference_state(traj.sample(0.0)));
  std::printf("thrust_N=%.6f roll_rad=%.6f pitch_rad=%.6f\n", out.command.thrust_N,
              out.command.roll_rad, out.command.pitch_rad);
  return out.command.thrust_N > 0.0 ? 0 : 1;
}
