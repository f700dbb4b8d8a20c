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
  for (std::size_t i = 0; i < 2; ++i) {
    g.wheel_step[i] = fx::narrow<WheelStepGain>(cfg.period * cfg.gamma_p[i], sat);
  }
  return g;
}

LinkUpdate link_adaptation(const std::array<Length, 3>& links, const Inputs& in, const JointTrig& trig,
                           const PlatformCommand& platform, const std::array<Rate, 3>& theta_dot,
                           const DerivedGains& gains, const Robustness& rob, Saturation& sat) {
  // Ωi: platform turn rate plus the joint rates up to link i.
  const fx::Wide<26> o1 = platform.omega_Pd + theta_dot[0];
  const fx::Wide<26> o2 = o1 + theta_dot[1];
  const fx::Wide<26> o3 = o2 + theta_dot[2];
  const std::array<RateSum, 3> omega = {fx::narrow<RateSum>(o1, sat), fx::narrow<RateSum>(o2, sat),
                                        fx::narrow<RateSum>(o3, sat)};
  // e1·cos βi − e2·sin βi with β = (θ2+θ3, θ3, 0); Q63 holds |e|·|trig| sums below 1 m.
  const std::array<SeamError, 3> seam = {
      fx::narrow<SeamError>(in.e1 * trig.t23.cos - in.e2 * trig.t23.sin, sat),
      fx::narrow<SeamError>(in.e1 * trig.t3.cos - in.e2 * trig.t3.sin, sat),
      in.e1,
  };
  LinkUpdate out;
  for (std::size_t i = 0; i < 3; ++i) {
    const LinkStepAngle step = fx::narrow<LinkStepAngle>(gains.link_step[i] * omega[i], sat);
    // Q61 (±4 m): LinkStepAngle·SeamError is Q61.
    Length l = fx::narrow<Length>(up<61>(links[i]) + step * seam[i], sat);
    if (rob.project_links) {
      if (l < rob.link_min) {
        l = rob.link_min;
        out.projected = true;
      } else if (l > rob.link_max) {
        l = rob.link_max;
        out.projected = true;
      }
    }
    out.links[i] = l;
  }
  return out;
}

WheelParams wheel_adaptation_paper(const WheelParams& a, const Configuration& conf, const PlatformCommand& platform,
                                   const DerivedGains& gains, Saturation& sat) {
  WheelParams n;
  // â1 ← â1 + T·γP1·e4·v_Pd; Q50 (±8192 1/m).
  const SpeedProduct e4v = fx::narrow<SpeedProduct>(conf.e4 * platform.v_Pd, sat);
  n.a1 = fx::narrow<InvLength>(up<50>(a.a1) + gains.wheel_step[0] * e4v, sat);
  // â2 ← â2 + T·γP2·ω_Pd·(e6 − e4·D̂); the e6 − e4·D̂ mix is the paper's (section 4b note).
  const MixedError mix = fx::narrow<MixedError>(up<58>(conf.e6) - conf.e4 * conf.D_hat, sat);
  const MixedRate rate = fx::narrow<MixedRate>(platform.omega_Pd * mix, sat);
  n.a2 = fx::narrow<Ratio>(up<44>(a.a2) + gains.wheel_step[1] * rate, sat);
  return n;
}

}  // namespace wmm::core
