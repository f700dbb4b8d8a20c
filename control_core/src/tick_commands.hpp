#pragma once
// Steps 1–4 of the tick: torch velocity command, platform law, arm law target, wheel map.
// Defined here, inline, so that Controller::step() compiles as one function (the public
// functions of laws.hpp wrap these for the tests); internal to control_core.
#include <cstdint>

#include "wmm/fixed/bounded_sum.hpp"
#include "tick_common.hpp"
#include "wmm/core/laws.hpp"

namespace wmm::core::tick {

using fx::bounded;
using fx::kAnyRaw;
using fx::kTrigRaw;

// Each sum is formed in a format whose bound (checked at compile time, bounded_sum.hpp) keeps it
// inside an int64 for any operand values; the one rounding is narrow()'s.
WMM_TICK_INLINE TorchCommand torch_velocity(const Inputs& in, const SinCos& e3, const Config& cfg, Saturation& sat) {
  const Gain k1 = cfg.k14[0], k2 = cfg.k14[1], k3 = cfg.k14[2];
  TorchCommand t;
  t.omega_E = fx::narrow<Rate>((bounded<52>(in.omega_R) + bounded<52>(k3, in.e3)).wide(), sat);
  // Q57 (±64 m/s): Gain·SeamError is Q57; Speed·Trig (Q58) and Rate·SeamError (Q59) are floored to it.
  t.u = fx::narrow<Speed>(
      (bounded<57, kAnyRaw, kTrigRaw>(in.v_R, e3.cos) + bounded<57>(k1, in.e1) + bounded<57>(t.omega_E, in.e2)).wide(), sat);
  t.w = fx::narrow<Speed>(
      (bounded<57, kAnyRaw, kTrigRaw>(in.v_R, e3.sin) + bounded<57>(k2, in.e2) - bounded<57>(t.omega_E, in.e1)).wide(), sat);
  return t;
}

WMM_TICK_INLINE PlatformCommand platform_law(const TorchCommand& torch, const Configuration& conf, const JointTrig& trig,
                                             const Config& cfg, Saturation& sat) {
  PlatformCommand p;
  const CurvatureError k5e5 = fx::narrow<CurvatureError>(cfg.k5 * conf.e5, sat);
  // Q52 (±2048 rad/s): CurvatureError·Speed is Q52, AngleGain·Trig (Q54) is floored to it.
  p.omega_Pd = fx::narrow<Rate>(
      (bounded<52>(torch.omega_E) + bounded<52>(k5e5, torch.u) + bounded<52, kAnyRaw, kTrigRaw>(cfg.k6, trig.e6.sin)).wide(),
      sat);
  // Q53 (±1024 m/s): Gain·Length is Q53; Length·Rate (Q55) and Speed·Trig (Q58) are floored to it.
  p.v_Pd = fx::narrow<Speed>((bounded<53>(conf.D_hat, p.omega_Pd) + bounded<53, kAnyRaw, kTrigRaw>(torch.u, trig.e6.cos) +
                              bounded<53>(cfg.k14[3], conf.e4))
                                 .wide(),
                             sat);
  return p;
}

WMM_TICK_INLINE ArmTarget arm_target(const TorchCommand& torch, const PlatformCommand& platform,
                                     const Configuration& conf, const JointTrig& trig, Saturation& sat) {
  // Rot(θ1+θ2+θ3 − π/2) = Rot(e6); Q55 (±256 m/s): Rate·Length is Q55; each Trig·Speed pair is summed
  // at Q58 (|sum| < 2^63) and floored to it once: one 64-bit shift instead of two.
  const Trig c = trig.e6.cos, s = trig.e6.sin;
  ArmTarget a;
  const auto tv = [](Trig t, Speed v) { return bounded<58, kTrigRaw>(t, v); };
  a.x_dot = fx::narrow<Speed>(((tv(c, torch.u) - tv(s, torch.w)).coarser<3>() - bounded<55>(platform.v_Pd) +
                               bounded<55>(platform.omega_Pd, conf.y_hat))
                                  .wide(),
                              sat);
  a.y_dot = fx::narrow<Speed>(
      ((tv(s, torch.u) + tv(c, torch.w)).coarser<3>() - bounded<55>(platform.omega_Pd, conf.x_hat)).wide(), sat);
  a.phi_dot = fx::sub(torch.omega_E, platform.omega_Pd, sat);
  return a;
}

WMM_TICK_INLINE WheelCommand wheel_map(const PlatformCommand& platform, const Estimates& est, Saturation& sat) {
  // Q50 (±8192 rad/s): Ratio·Rate is Q50, InvLength·Speed (Q52) is floored to it.
  const auto along = bounded<50>(est.a1, platform.v_Pd);
  const auto turn = bounded<50>(est.a2, platform.omega_Pd);
  return {fx::narrow<WheelRate>((along + turn).wide(), sat), fx::narrow<WheelRate>((along - turn).wide(), sat)};
}

}  // namespace wmm::core::tick
