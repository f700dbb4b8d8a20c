#pragma once
// The core's plain data: configuration, one tick's inputs and outputs (control-law.md section 4).
// Included by controller.hpp; split out so that the equation groups (laws.hpp) can use them.
#include <array>
#include <cstdint>

#include "wmm/core/types.hpp"

namespace wmm::core {

enum class WheelLaw : std::uint8_t { paper = 0, pe = 1, frozen = 2 };

// Parameters of the prediction-error identifier (section 4b).
struct PeConfig {
  TimeConstant tau = TimeConstant::from(0.5);
  Speed v_n = Speed::from(0.0075);
  Gain lambda = Gain::from(5.0);
  Bound lo = Bound::from(0.7);
  Bound hi = Bound::from(1.4);
};

// Robustness options; all off by default so that the paper law is computed exactly.
struct Robustness {
  bool project_links = false;  // clip L̂ into [link_min, link_max]
  Length link_min = Length::from(0.05);
  Length link_max = Length::from(1.0);
  bool singularity_guard = false;  // below sin_theta2_min, solve with ±sin_theta2_min (laws.hpp)
  Unit sin_theta2_min = Unit::from(0.05);
  bool limit_joint_rates = false;  // clamp each θ̇_d to ±joint_rate_max (the link law sees the clamped θ̇_d)
  Rate joint_rate_max = Rate::from(2.0);
  bool limit_wheel_rates = false;  // clamp ω_rw, ω_lw to ±wheel_rate_max
  WheelRate wheel_rate_max = WheelRate::from(60.0);
};

struct Estimates {
  std::array<Length, 3> links{};  // L̂1..L̂3
  InvLength a1{};                 // â1 = 1/r̂
  Ratio a2{};                     // â2 = b̂/r̂
};

struct Config {
  Period period = Period::from(0.01);
  std::array<Gain, 4> k14{};  // k1, k2, k3, k4
  CurvatureGain k5{};
  AngleGain k6{};
  std::array<Gamma, 3> gamma{};
  std::array<GammaP, 2> gamma_p{};
  WheelLaw wheel_law = WheelLaw::paper;
  PeConfig pe{};
  Robustness robustness{};
  Estimates initial{};
};

// What Config field validate() found wrong (kOk: none); config_field_name() spells it.
enum class ConfigError : std::uint8_t {
  kOk = 0,
  kPeriod,          // T must be in [1/1024, 0.5] s
  kGainK,           // k1..k4 must be > 0
  kGainK5,          // k5 must be > 0
  kGainK6,          // k6 must be > 0
  kGamma,           // γ1..γ3 must be > 1/16 (1/γi and T/γi fit their formats)
  kGammaP,          // γP1, γP2 must be > 0 with T·γP1 < 2048 s, T·γP2 < 8 s
  kWheelLaw,        // not one of paper, pe, frozen
  kPeTau,           // τ must be > T and > 1/64 s
  kPeVn,            // v_n must be > 0
  kPeLambda,        // λ must be > 0 with λT < 1
  kPeBounds,        // need 0.25 < lo < 1 < hi < 4
  kInitialLinks,    // L̂i(0) must be in [1/32, 2] m
  kInitialA1,       // â1(0) must be > 0
  kInitialA2,       // â2(0) must be > 0
  kLinkBounds,      // need 1/32 m ≤ link_min < link_max ≤ 2 m when project_links
  kSinTheta2Min,    // need 1/64 < sin_theta2_min < 1 when singularity_guard
  kJointRateMax,    // must be > 0 when limit_joint_rates
  kWheelRateMax,    // must be > 0 when limit_wheel_rates
  kSwitches,        // unknown robustness switch bits (wire decoding only; validate never returns it)
};
[[nodiscard]] ConfigError validate(const Config& config);
[[nodiscard]] const char* config_field_name(ConfigError error);

// One tick's inputs, sampled at t_k.
struct Inputs {
  std::array<Angle, 3> theta{};  // joint angles, any value in ±8 rad
  SeamError e1{}, e2{};          // seam error in the torch frame
  Angle e3{};                    // heading error, wrapped to (−π, π]
  Speed v_R{};                   // reference speed
  Rate omega_R{};                // reference turn rate v_R·κ
};

// Bits of Outputs::flags; kFlagNames below names each.
enum Flag : std::uint32_t {
  kFlagSaturated = 1u << 0,         // some intermediate saturated this tick (see saturations)
  kFlagSingularityGuard = 1u << 1,  // |sin θ2| below the threshold; the solve was damped
  kFlagLinkProjected = 1u << 2,     // an L̂ was clipped into its bounds
  kFlagWheelProjected = 1u << 3,    // the pe identifier clipped ρ̂ or κ̂
  kFlagJointRateLimited = 1u << 4,
  kFlagWheelRateLimited = 1u << 5,
  kFlagPeSkipped = 1u << 6,         // pe update skipped (reference changed, or first tick)
  kFlagConfigInvalid = 1u << 7,     // the Config failed validation: outputs are zero, no update
};

// The name of each Flag, as reports print it: kFlagNames[i] names bit i.
struct FlagName {
  Flag flag;
  const char* name;
};
inline constexpr std::array<FlagName, 8> kFlagNames{{
    {kFlagSaturated, "saturated"},
    {kFlagSingularityGuard, "singularity_guard"},
    {kFlagLinkProjected, "link_projected"},
    {kFlagWheelProjected, "wheel_projected"},
    {kFlagJointRateLimited, "joint_rate_limited"},
    {kFlagWheelRateLimited, "wheel_rate_limited"},
    {kFlagPeSkipped, "pe_skipped"},
    {kFlagConfigInvalid, "config_invalid"},
}};

// Name of Outputs::flags bit `bit`; nullptr for a bit no Flag defines.
constexpr const char* flag_name(unsigned bit) { return bit < kFlagNames.size() ? kFlagNames[bit].name : nullptr; }

constexpr bool flag_names_follow_bits() {
  for (unsigned i = 0; i < kFlagNames.size(); ++i) {
    if (kFlagNames[i].flag != (1u << i)) return false;
  }
  return true;
}
static_assert(flag_names_follow_bits(), "kFlagNames[i] names bit i of Outputs::flags");

struct Outputs {
  std::array<Rate, 3> theta_dot{};  // joint rate set-points θ̇_d
  Speed v_P{};                      // v_Pd
  Rate omega_P{};                   // ω_Pd
  WheelRate omega_rw{}, omega_lw{};
  Length e4{}, e5{};                // configuration errors of this tick
  Angle e6{};
  Estimates used{};                 // the estimates this tick used (before its update)
  std::uint32_t flags = 0;
  std::uint32_t saturations = 0;    // saturation events this tick
};

}  // namespace wmm::core
