// Step 5: link-length law (eq. 29) and wheel law `paper` (eqs. 47, 48 as printed).
#include "wide_sum.hpp"
#include "wmm/core/laws.hpp"

namespace wmm::core {

using detail::up;

DerivedGains derive_gains(const Config& cfg, Saturation& sat) {
  using InvGamma = fx::Fixed<27, u::One>;  // ±16, 7.5e-9: 1/γi (validation: γi > 1/16)
  DerivedGains g;
  for (std::size_t i = 0; i < 3; ++i) {
    const InvGamma inv = fx::reciprocal<InvGamma>(cfg.gamma[i], sat);
    g.link_step[i] = fx::narrow<LinkStepGain>(cfg.period * inv, sat);
  }
  g.a1_step = fx::narrow<WheelStepGain>(cfg.period * cfg.gamma_p[0], sat);
  g.a2_step = fx::narrow<TurnStepGain>(cfg.period * cfg.gamma_p[1], sat);
  return g;
}

LinkUpdate link_adaptation(const std::array<LinkAccumulator, 3>& acc, const Inputs& in, const JointTrig& trig,
                           const PlatformCommand& platform, const std::array<Rate, 3>& theta_dot,
                           const DerivedGains& gains, const Robustness& rob, Saturation& sat) {
  // Ωi: platform turn rate plus the joint rates up to link i (sums of Rate words: exact).
  const fx::Wide<26> o1 = platform.omega_Pd + theta_dot[0];
  const fx::Wide<26> o2 = o1 + theta_dot[1];
  const fx::Wide<26> o3 = o2 + theta_dot[2];
  const std::array<Rate, 3> omega = {fx::narrow<Rate>(o1, sat), fx::narrow<Rate>(o2, sat), fx::narrow<Rate>(o3, sat)};
  // e1·cos βi − e2·sin βi with β = (θ2+θ3, θ3, 0); Q63 holds |e|·|trig| sums below 1 m.
  const std::array<SeamError, 3> seam = {
      fx::narrow<SeamError>(in.e1 * trig.t23.cos - in.e2 * trig.t23.sin, sat),
      fx::narrow<SeamError>(in.e1 * trig.t3.cos - in.e2 * trig.t3.sin, sat),
      in.e1,
  };
  // Q59 (±16 m): LinkStepGain·SeamRate is Q59. Aggregates built whole (no zero-fill first).
  const auto step = [&](std::size_t i) {
    const SeamRate drive = fx::narrow<SeamRate>(omega[i] * seam[i], sat);  // Q59
    return acc[i] + gains.link_step[i] * drive;
  };
  std::array<LinkAccumulator, 3> next = {step(0), step(1), step(2)};
  std::array<Length, 3> links = {fx::narrow<Length>(next[0], sat), fx::narrow<Length>(next[1], sat),
                                 fx::narrow<Length>(next[2], sat)};
  bool projected = false;
  if (rob.project_links) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (links[i] < rob.link_min || links[i] > rob.link_max) {
        links[i] = (links[i] < rob.link_min) ? rob.link_min : rob.link_max;
        next[i] = up<59>(links[i]);
        projected = true;
      }
    }
  }
  return LinkUpdate{next, links, projected};
}

PaperWheelUpdate wheel_adaptation_paper(const WheelAccumulator& acc, const Configuration& conf,
                                        const PlatformCommand& platform, const DerivedGains& gains, Saturation& sat) {
  // â1 ← â1 + T·γP1·e4·v_Pd (WheelStepGain·SpeedProduct is Q50).
  const SpeedProduct e4v = fx::narrow<SpeedProduct>(conf.e4 * platform.v_Pd, sat);
  const fx::Wide<50> a1 = acc.a1 + gains.a1_step * e4v;
  // â2 ← â2 + T·γP2·ω_Pd·(e6 − e4·D̂); the e6 − e4·D̂ mix is the paper's (section 4b note).
  const MixedError mix = fx::narrow<MixedError>(up<58>(conf.e6) - conf.e4 * conf.D_hat, sat);
  const MixedRate rate = fx::narrow<MixedRate>(platform.omega_Pd * mix, sat);
  const fx::Wide<52> a2 = acc.a2 + gains.a2_step * rate;  // TurnStepGain·MixedRate is Q52
  return PaperWheelUpdate{{a1, a2}, {fx::narrow<InvLength>(a1, sat), fx::narrow<Ratio>(a2, sat)}};
}

}  // namespace wmm::core
