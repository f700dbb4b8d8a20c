#include "wmm/sim/plant.hpp"

#include <stdexcept>

namespace wmm::sim {
namespace {

struct Derivative {
  double X = 0, Y = 0, Phi = 0;
  Joints theta{};
};

PlantState add(const PlantState& s, const Derivative& d, double h) {
  return {s.X_P + h * d.X, s.Y_P + h * d.Y, s.Phi_P + h * d.Phi,
          {s.theta[0] + h * d.theta[0], s.theta[1] + h * d.theta[1], s.theta[2] + h * d.theta[2]}};
}

}  // namespace

Plant::Plant(const Scenario::Plant& truth, const PlantState& initial, int substeps)
    : truth_(truth), state_(initial), substeps_(substeps) {
  if (substeps < 1) throw std::invalid_argument("plant sub-steps must be >= 1");
}

double Plant::platform_speed(const ActuatorCommand& cmd) const {
  return truth_.wheel_radius * (cmd.omega_rw + cmd.omega_lw) / 2;
}

double Plant::platform_rate(const ActuatorCommand& cmd) const {
  return truth_.wheel_radius * (cmd.omega_rw - cmd.omega_lw) / (2 * truth_.half_wheelbase);
}

void Plant::advance(const ActuatorCommand& cmd, double T) {
  const double v = platform_speed(cmd), w = platform_rate(cmd);
  const auto f = [&](const PlantState& s) {
    return Derivative{v * std::cos(s.Phi_P), v * std::sin(s.Phi_P), w, cmd.theta_dot};
  };
  const double h = T / substeps_;
  for (int i = 0; i < substeps_; ++i) {
    const Derivative k1 = f(state_);
    const Derivative k2 = f(add(state_, k1, h / 2));
    const Derivative k3 = f(add(state_, k2, h / 2));
    const Derivative k4 = f(add(state_, k3, h));
    const PlantState s = state_;
    const auto comb = [h](double a, double b, double c, double d) { return h / 6 * (a + 2 * b + 2 * c + d); };
    state_.X_P = s.X_P + comb(k1.X, k2.X, k3.X, k4.X);
    state_.Y_P = s.Y_P + comb(k1.Y, k2.Y, k3.Y, k4.Y);
    state_.Phi_P = s.Phi_P + comb(k1.Phi, k2.Phi, k3.Phi, k4.Phi);
    for (std::size_t j = 0; j < 3; ++j) {
      state_.theta[j] = s.theta[j] + comb(k1.theta[j], k2.theta[j], k3.theta[j], k4.theta[j]);
    }
  }
}

TorchPose Plant::torch() const {
  const ArmPoint e = arm_tip(state_.theta, truth_.links);
  const double c = std::cos(state_.Phi_P), s = std::sin(state_.Phi_P);
  return {state_.X_P + c * e.x - s * e.y, state_.Y_P + s * e.x + c * e.y,
          state_.Phi_P + torch_relative_heading(state_.theta)};
}

SeamError Plant::seam_error(double X_R, double Y_R, double Phi_R) const {
  const TorchPose E = torch();
  const double c = std::cos(E.Phi), s = std::sin(E.Phi);
  const double dx = X_R - E.X, dy = Y_R - E.Y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(Phi_R - E.Phi)};
}

PlantState initial_state(const Scenario& sc) {
  PlantState s;
  s.theta = sc.joints0;
  s.Phi_P = sc.torch0.heading - torch_relative_heading(sc.joints0);
  const ArmPoint e = arm_tip(sc.joints0, sc.plant.links);
  const double c = std::cos(s.Phi_P), sn = std::sin(s.Phi_P);
  s.X_P = sc.torch0.x - (c * e.x - sn * e.y);
  s.Y_P = sc.torch0.y - (sn * e.x + c * e.y);
  return s;
}

}  // namespace wmm::sim
