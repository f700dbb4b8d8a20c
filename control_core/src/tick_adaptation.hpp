#pragma once
// Step 5: link-length law (eq. 29) and wheel law `paper` (eqs. 47, 48 as printed).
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
using detail::up;

// The estimate of an accumulator (narrow); if it saturates, the accumulator is set to it, so that
// |raw(acc)| stays within the estimate's format shifted to G (see laws.hpp).
template <class R, int G>
WMM_TICK_INLINE R settle(fx::Wide<G>& acc, Saturation& sat) {
  R r;
  if (fx::narrow_to(acc, r, sat)) acc = up<G>(r);
  return r;
}
// |raw| of such an accumulator at G: the estimate's format plus the half lsb that rounds into it.
template <class R, int G>
inline constexpr std::uint64_t kSettledRaw = (fx::kAnyRaw + 1u) << (G - R::kFrac);

// acc + a·b for a settled accumulator: |acc| ≤ kSettledRaw and |a·b| ≤ 2^62 keep it in an int64.
template <class R, int G, int Fa, class Ua, int Fb, class Ub>
WMM_TICK_INLINE fx::Wide<G> integrate(fx::Wide<G> acc, fx::Fixed<Fa, Ua> a, fx::Fixed<Fb, Ub> b) {
  return (fx::BoundedSum<G, kSettledRaw<R, G>>::from_raw(acc.raw()) + bounded<G>(a, b)).wide();
}

// The rounded estimates of a law whose accumulators step() updates in place (no copies of them).
struct LinkStep {
  std::array<Length, 3> links{};
  bool projected = false;
};
WMM_TICK_INLINE LinkStep link_adaptation(std::array<LinkAccumulator, 3>& acc, const Inputs& in, const JointTrig& trig,
                                         const PlatformCommand& platform, const std::array<Rate, 3>& theta_dot,
                                         const DerivedGains& gains, const Robustness& rob, Saturation& sat) {
  // Ωi: platform turn rate plus the joint rates up to link i.
  // A saturating chain in 32 bits: each Ωi is the previous one plus θ̇i, saturated and counted.
  const Rate o1 = fx::add(platform.omega_Pd, theta_dot[0], sat);
  const Rate o2 = fx::add(o1, theta_dot[1], sat);
  const std::array<Rate, 3> omega = {o1, o2, fx::add(o2, theta_dot[2], sat)};
  // e1·cos βi − e2·sin βi with β = (θ2+θ3, θ3, 0); Q63 holds |e|·|trig| sums below 1 m.
  const auto et = [](SeamError e, Trig t) { return bounded<63, kAnyRaw, kTrigRaw>(e, t); };
  const std::array<SeamError, 3> seam = {
      fx::narrow<SeamError>((et(in.e1, trig.t23.cos) - et(in.e2, trig.t23.sin)).wide(), sat),
      fx::narrow<SeamError>((et(in.e1, trig.t3.cos) - et(in.e2, trig.t3.sin)).wide(), sat),
      in.e1,
  };
  // Q59 (±16 m): LinkStepGain·SeamRate is Q59. Aggregates built whole (no zero-fill first).
  const auto step = [&](std::size_t i) {
    const SeamRate drive = fx::mul_round<SeamRate>(seam[i], omega[i], sat);  // one high word below 1/64 m
    return integrate<Length>(acc[i], gains.link_step[i], drive);
  };
  acc = {step(0), step(1), step(2)};
  std::array<Length, 3> links = {settle<Length>(acc[0], sat), settle<Length>(acc[1], sat),
                                 settle<Length>(acc[2], sat)};
  bool projected = false;
  if (rob.project_links) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (links[i] < rob.link_min || links[i] > rob.link_max) {
        links[i] = (links[i] < rob.link_min) ? rob.link_min : rob.link_max;
        acc[i] = up<59>(links[i]);
        projected = true;
      }
    }
  }
  return LinkStep{links, projected};
}

WMM_TICK_INLINE WheelParams wheel_adaptation_paper(WheelAccumulator& acc, const Configuration& conf,
                                                   const PlatformCommand& platform, const DerivedGains& gains,
                                                   Saturation& sat) {
  // â1 ← â1 + T·γP1·e4·v_Pd (WheelStepGain·SpeedProduct is Q50).
  const SpeedProduct e4v = fx::mul_round<SpeedProduct>(conf.e4, platform.v_Pd, sat);  // one high word below 1/8 m
  acc.a1 = integrate<InvLength>(acc.a1, gains.a1_step, e4v);
  // â2 ← â2 + T·γP2·ω_Pd·(e6 − e4·D̂); the e6 − e4·D̂ mix is the paper's (control-law.md §4b, note on eq. 48).
  const MixedError mix = fx::narrow<MixedError>((bounded<58>(conf.e6) - bounded<58>(conf.e4, conf.D_hat)).wide(), sat);
  const MixedRate rate = fx::mul_round<MixedRate>(platform.omega_Pd, mix, sat);  // one high word below 8 rad/s
  acc.a2 = integrate<Ratio>(acc.a2, gains.a2_step, rate);  // TurnStepGain·MixedRate is Q52
  return {settle<InvLength>(acc.a1, sat), settle<Ratio>(acc.a2, sat)};
}

}  // namespace wmm::core::tick
