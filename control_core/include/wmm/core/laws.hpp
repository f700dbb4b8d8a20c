#pragma once
// The equation groups of one control tick (control-law.md section 4), one function each, in
// the order the tick evaluates them. Controller::step() chains them; tests call them one by one.
#include <array>

#include "wmm/core/interface.hpp"
#include "wmm/core/formats.hpp"
#include "wmm/fixed/math.hpp"

namespace wmm::core {

using fx::Saturation;
using fx::SinCos;

// sin/cos of every angle the tick needs, each computed once.
struct JointTrig {
  SinCos t1, t2, t3;  // θ1, θ2, θ3
  SinCos t12, t23;    // θ1+θ2, θ2+θ3
  SinCos t123;        // θ1+θ2+θ3 (= e6 + π/2: c123 = −sin e6, s123 = cos e6)
  SinCos e6;          // e6 = θ1+θ2+θ3 − π/2, wrapped
  Angle e6_angle{};
};
[[nodiscard]] JointTrig joint_trig(const std::array<Angle, 3>& theta);

// Section 3, eqs. 30–31: estimated torch position in the moving frame and configuration error.
struct Configuration {
  Length x_hat{}, y_hat{};  // x̂_E, ŷ_E with L̂
  Length D_hat{};           // D̂ = L̂1·sin(3π/4) + L̂2·sin(π/4) + L̂3
  Length e4{}, e5{};
  Angle e6{};
};
[[nodiscard]] Configuration configuration_error(const JointTrig& trig, const std::array<Length, 3>& links,
                                                Saturation& sat);

// Step 1: commanded torch velocity in the torch frame.
struct TorchCommand {
  Rate omega_E{};  // ω_R + k3·e3
  Speed u{};       // forward (= v_E)
  Speed w{};       // lateral
};
[[nodiscard]] TorchCommand torch_velocity(const Inputs& in, const SinCos& e3, const Config& cfg,
                                          Saturation& sat);

// Step 2: platform law (eqs. 36, 37), ω first.
struct PlatformCommand {
  Speed v_Pd{};
  Rate omega_Pd{};
};
[[nodiscard]] PlatformCommand platform_law(const TorchCommand& torch, const Configuration& conf,
                                           const JointTrig& trig, const Config& cfg, Saturation& sat);

// Step 3: arm law (eq. 13). The moving-frame torch velocity the arm must produce ...
struct ArmTarget {
  Speed x_dot{}, y_dot{};
  Rate phi_dot{};
};
[[nodiscard]] ArmTarget arm_target(const TorchCommand& torch, const PlatformCommand& platform,
                                   const Configuration& conf, const JointTrig& trig, Saturation& sat);

// ... and θ̇_d = Ĵ⁻¹·(ẋ, ẏ, φ̇), solved in closed form (det Ĵ = L̂1·L̂2·sin θ2): Ĵ's third row
// (θ̇1 + θ̇2 + θ̇3 = φ̇) reduces rows 1, 2 to a 2×2 system, whose two quotients are formed from
// normalised mantissas (fx::quotient), so the precision does not depend on how close to the
// singular pose the arm is; only rates beyond the Rate format saturate (counted). With the
// singularity guard on and |sin θ2| < threshold, sin θ2 is replaced by ±threshold (sign of
// sin θ2, + at 0): the rates stay bounded near the singular pose at the price of an error along
// the lost direction.
struct JointRates {
  std::array<Rate, 3> rates{};
  bool guarded = false;  // the singularity guard acted
};
[[nodiscard]] JointRates joint_rates(const JointTrig& trig, const std::array<Length, 3>& links,
                                     const ArmTarget& target, const Robustness& rob, Saturation& sat);

// Step 4: wheel map (eq. 41).
struct WheelCommand {
  WheelRate right{}, left{};
};
[[nodiscard]] WheelCommand wheel_map(const PlatformCommand& platform, const Estimates& est, Saturation& sat);

// Constants folded from the Config at construction (no floating point, no division at run time).
struct DerivedGains {
  std::array<LinkStepGain, 3> link_step{};   // T/γi
  WheelStepGain a1_step{};                   // T·γP1
  TurnStepGain a2_step{};                    // T·γP2
};
[[nodiscard]] DerivedGains derive_gains(const Config& cfg, Saturation& sat);

// The estimates are integrated at more fraction bits than their boundary format, so increments
// below its lsb still add up as they do in the spec's law; each tick uses the rounded values.
// An accumulator whose estimate saturates is set to the saturated estimate (no wind-up), so it
// always lies within its estimate's format (which keeps its update free of int64 overflow).
using LinkAccumulator = fx::Wide<59>;  // L̂i at Q59 (±16 m)
struct WheelAccumulator {
  fx::Wide<50> a1{};  // â1 at Q50 (±8192 1/m)
  fx::Wide<52> a2{};  // â2 at Q52 (±2048)
};

// Step 5, link lengths (eq. 29): L̂i ← L̂i + (T/γi)·Ωi·(e1·cos βi − e2·sin βi).
// `projected` tells whether the robustness option clipped one.
struct LinkUpdate {
  std::array<LinkAccumulator, 3> acc{};
  std::array<Length, 3> links{};  // acc rounded: the estimates of the next tick
  bool projected = false;
};
[[nodiscard]] LinkUpdate link_adaptation(const std::array<LinkAccumulator, 3>& acc, const Inputs& in,
                                         const JointTrig& trig, const PlatformCommand& platform,
                                         const std::array<Rate, 3>& theta_dot, const DerivedGains& gains,
                                         const Robustness& rob, Saturation& sat);

// Step 5, wheel parameters, law `paper` (eqs. 47, 48 as printed).
struct WheelParams {
  InvLength a1{};
  Ratio a2{};
};
struct PaperWheelUpdate {
  WheelAccumulator acc{};
  WheelParams params{};  // acc rounded
};
[[nodiscard]] PaperWheelUpdate wheel_adaptation_paper(const WheelAccumulator& acc, const Configuration& conf,
                                                      const PlatformCommand& platform, const DerivedGains& gains,
                                                      Saturation& sat);

}  // namespace wmm::core
