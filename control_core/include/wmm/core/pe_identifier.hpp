#pragma once
// Wheel law `pe`: the prediction-error identifier of r and r/b (control-law.md section 4b).
// θ = (ρ, κ) with â1 = a1(0)/ρ̂, â2 = a2(0)/κ̂.
#include <array>
#include <cstdint>

#include "wmm/core/laws.hpp"

namespace wmm::core {

// α = 1 − exp(−λT) by its Taylor series in fixed point (validation keeps λT < 1).
[[nodiscard]] FilterGain filter_gain(Gain lambda, Period period, Saturation& sat);

// W_k: 3 rows (e1, e2, e3 rates) × 2 columns (ρ, κ).
using Regressor = std::array<std::array<PeRate, 2>, 3>;
struct PeParams {
  PeParam rho{}, kappa{};
};

// W_k of section 4b from this tick's values; inv = (â1/a1(0), â2/a2(0)) = (1/ρ̂, 1/κ̂).
[[nodiscard]] Regressor pe_regressor(const Inputs& in, const Configuration& conf, const JointTrig& trig,
                                     const PlatformCommand& platform, PeInvParam inv_rho, PeInvParam inv_kappa,
                                     Saturation& sat);

class PeIdentifier {
 public:
  struct Result {
    bool skipped = false;    // first tick, or v_R / ω_R changed since the previous tick
    bool projected = false;  // ρ̂ or κ̂ was clipped into [1/hi, 1/lo]
  };

  void configure(const Config& cfg, Saturation& sat);  // derived constants; then reset()
  void reset();
  // One tick, after the outputs: uses this tick's values, updates θ̂, stores this tick's memory.
  Result update(const Inputs& in, const Configuration& conf, const JointTrig& trig,
                const PlatformCommand& platform, Saturation& sat);

  [[nodiscard]] WheelParams wheel_params() const { return wheel_; }
  [[nodiscard]] PeParams params() const { return theta_; }
  [[nodiscard]] std::uint32_t projections() const { return projections_; }
  [[nodiscard]] FilterGain alpha() const { return alpha_; }

 private:
  // Derived constants.
  FilterGain alpha_{}, one_minus_alpha_{};
  std::int32_t alpha2_ = 0;      // 2α at Q32 when α < 1/2, else 0 (filtered_by_difference)
  StepGain step_gain_{};         // T/τ
  fx::Fixed<33, u::One> step_gain_q33_{};  // T/τ at Q33 when it fits (T/τ < 1/4), else 0
  InvPeriod inv_period_{};       // 1/T
  fx::Wide<56> v_n_squared_{};   // v_n² (m²/s²)
  PeParam lo_{}, hi_{};          // bounds of ρ̂, κ̂: 1/hi, 1/lo
  fx::Wide<55> acc_lo_{}, acc_hi_{};  // the θ̂ accumulator's projection bounds (Q55, see update)
  std::array<Gain, 3> k_{};      // K = diag(k1, k2, k3)
  using K3 = fx::Fixed<29, u::PerSecond>;  // k3 at Q29 (±4 1/s): k3·e3 at Q57 in one product
  K3 k3_q29_{};                  // k3 when regression_bounded_, else 0
  using InvPeriodQ24 = fx::Fixed<24, u::PerSecond>;  // 1/T at Q24 (±128 1/s): Δe·(1/T) at Q57 in one product
  InvPeriodQ24 inv_period_q24_{};  // 1/T when regression_bounded_, else 0
  bool regression_bounded_ = false;  // measured_regression may take its unchecked sums
  WheelParams initial_{};        // a1(0), a2(0)
  bool theta_below_2_ = false;   // hi_ < 2: every θ̂ component below 2 (raw < 2^30), for the bounded sums

  // State.
  PeParams theta_{};
  std::array<fx::Wide<55>, 2> theta_acc_{};  // θ̂ at Q55, rounded into theta_ (see LinkAccumulator)
  PeInvParam inv_rho_{}, inv_kappa_{};
  Mantissa inv_mantissa_{};      // 1/mantissa(m²) of the last step, the Newton step's start (0: none)
  int mantissa_shift_ = 0;       // m²'s exponent then (the Newton step needs the same one)
  WheelParams wheel_{};
  bool have_previous_ = false;   // tick k−1's memory below is valid
  bool filter_started_ = false;
  SeamError prev_e1_{}, prev_e2_{};
  Angle prev_e3_{};
  Speed prev_v_R_{};
  Rate prev_omega_R_{};
  Regressor prev_W_{};
  PeParams prev_theta_{};
  std::array<PeRate, 3> z_f_{};
  Regressor W_f_{};
  std::uint32_t projections_ = 0;

  [[nodiscard]] std::array<PeRate, 3> measured_regression(const Inputs& in, Saturation& sat) const;
  void set_estimates(PeParams before, Saturation& sat);  // 1/θ̂ and â1, â2 for the new θ̂
};

}  // namespace wmm::core
