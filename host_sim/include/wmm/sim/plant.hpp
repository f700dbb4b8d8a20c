#pragma once
// The ideal plant of control-law.md §5: actuators track their set-points exactly, the platform
// moves with the TRUE wheel radius and wheelbase, the torch pose uses the TRUE link lengths.
#include "wmm/sim/kinematics.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

struct PlantState {
  double X_P = 0, Y_P = 0, Phi_P = 0;  // platform centre and heading (continuous)
  Joints theta{};                      // joint angles (continuous)
};

// Set-points held over one tick.
struct ActuatorCommand {
  Joints theta_dot{};
  double omega_rw = 0, omega_lw = 0;
  bool brake = false;  // the firmware brakes the wheels (both bridge inputs high)
};

struct TorchPose {
  double X = 0, Y = 0, Phi = 0;  // Phi continuous
};

// Seam error of control-law.md §3 (eq. 5) in the torch frame; e3 wrapped.
struct SeamError {
  double e1 = 0, e2 = 0, e3 = 0;
};

class Plant {
 public:
  Plant(const Scenario::Plant& truth, const PlantState& initial, int substeps);

  // Integrates the held command over [t, t+T) with RK4 in `substeps` equal steps.
  void advance(const ActuatorCommand& cmd, double T);

  [[nodiscard]] const PlantState& state() const { return state_; }
  [[nodiscard]] TorchPose torch() const;
  [[nodiscard]] SeamError seam_error(double X_R, double Y_R, double Phi_R) const;

  // Platform speed and turn rate the wheels produce (true r, b).
  [[nodiscard]] double platform_speed(const ActuatorCommand& cmd) const;
  [[nodiscard]] double platform_rate(const ActuatorCommand& cmd) const;

 private:
  Scenario::Plant truth_;
  PlantState state_;
  int substeps_;
};

// Initial state of control-law.md §6: Φ_P from the torch heading and joints, P from the torch
// position minus the rotated arm tip (true link lengths).
[[nodiscard]] PlantState initial_state(const Scenario& sc);

}  // namespace wmm::sim
