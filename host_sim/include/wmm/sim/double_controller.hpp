#pragma once
// Double-precision reference of the control tick (control-law.md §4, wheel laws paper, pe of
// §4b, frozen), written from the specification, independent of the fixed-point core.
#include <array>
#include <cstdint>

#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

class DoubleController final : public ControllerBackend {
 public:
  explicit DoubleController(const Scenario& sc);

  [[nodiscard]] std::string name() const override { return "double"; }
  TickOutput step(const TickInput& in) override;
  [[nodiscard]] std::string log_refusal() const override {
    return "the log holds the fixed-point words the core computed: use -c fixed, sitl or pil, not double";
  }

  // Ticks on which the pe projection clipped ρ̂ or κ̂ (section 4b step 5).
  [[nodiscard]] std::uint32_t pe_clips() const { return pe_clips_; }

 private:
  void update_pe(const TickInput& in, double x_E, double y_E, double D, double e6, double v_Pd, double w_Pd);

  double T_;
  std::array<double, 6> k_;
  std::array<double, 3> gamma_;
  std::array<double, 2> gamma_p_;
  WheelLaw law_;
  PeParams pe_;

  std::array<double, 3> L_;
  double a1_, a2_;
  double a1_0_, a2_0_;  // initial â1, â2: the pe law's scale

  // pe identifier memory (section 4b): θ̂ = (ρ̂, κ̂), the previous tick's values, the filter.
  using Vec3 = std::array<double, 3>;
  using Mat32 = std::array<std::array<double, 2>, 3>;
  std::array<double, 2> theta_hat_{1.0, 1.0};
  bool have_prev_ = false;
  Vec3 e_prev_{}, n_prev_{};
  Mat32 W_prev_{};
  std::array<double, 2> theta_prev_{};
  double v_R_prev_ = 0, omega_R_prev_ = 0;
  bool filter_started_ = false;
  Vec3 z_f_{};
  Mat32 W_f_{};
  std::uint32_t pe_clips_ = 0;
};

}  // namespace wmm::sim
