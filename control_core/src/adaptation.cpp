// Step 5: the adaptation laws' public entry points (tick_adaptation.hpp) and the gains folded at
// construction.
#include "tick_adaptation.hpp"

namespace wmm::core {

DerivedGains derive_gains(const Config& cfg, Saturation& sat) {
  using InvGamma = fx::Fixed<27, u::One>;  // ±16, 7.5e-9: 1/γi (validation: γi > 1/16)
  DerivedGains g;
  for (std::size_t i = 0; i < 3; ++i) {
    const InvGamma inv = fx::recip_round<InvGamma>(cfg.gamma[i], sat);
    g.link_step[i] = fx::narrow<LinkStepGain>(cfg.period * inv, sat);
  }
  g.a1_step = fx::narrow<WheelStepGain>(cfg.period * cfg.gamma_p[0], sat);
  g.a2_step = fx::narrow<TurnStepGain>(cfg.period * cfg.gamma_p[1], sat);
  return g;
}

LinkUpdate link_adaptation(const std::array<LinkAccumulator, 3>& acc, const Inputs& in, const JointTrig& trig,
                           const PlatformCommand& platform, const std::array<Rate, 3>& theta_dot,
                           const DerivedGains& gains, const Robustness& rob, Saturation& sat) {
  // Accumulators from outside are settled first (laws.hpp): one out of its format saturates, counted.
  std::array<LinkAccumulator, 3> settled = acc;
  for (LinkAccumulator& a : settled) (void)tick::settle<Length>(a, sat);
  const tick::LinkStep r = tick::link_adaptation(settled, in, trig, platform, theta_dot, gains, rob, sat);
  return LinkUpdate{settled, r.links, r.projected};
}

PaperWheelUpdate wheel_adaptation_paper(const WheelAccumulator& acc, const Configuration& conf,
                                        const PlatformCommand& platform, const DerivedGains& gains, Saturation& sat) {
  WheelAccumulator settled = acc;
  (void)tick::settle<InvLength>(settled.a1, sat);
  (void)tick::settle<Ratio>(settled.a2, sat);
  const WheelParams params = tick::wheel_adaptation_paper(settled, conf, platform, gains, sat);
  return PaperWheelUpdate{settled, params};
}

}  // namespace wmm::core
