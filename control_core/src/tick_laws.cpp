// Steps 1–4 of the tick: torch velocity command, platform law, arm law target, wheel map.
#include "wide_sum.hpp"
#include "wmm/core/laws.hpp"

namespace wmm::core {

using detail::up;

TorchCommand torch_velocity(const Inputs& in, const SinCos& e3, const Config& cfg, Saturation& sat) {
  const Gain k1 = cfg.k14[0], k2 = cfg.k14[1], k3 = cfg.k14[2];
  TorchCommand t;
  t.omega_E = fx::narrow<Rate>(up<52>(in.omega_R) + k3 * in.e3, sat);
  // Q59 (±16 m/s): Speed·Trig is Q58, Gain·SeamError Q57, Rate·SeamError Q59.
  t.u = fx::narrow<Speed>(up<59>(in.v_R * e3.cos) + up<59>(k1 * in.e1) + t.omega_E * in.e2, sat);
  t.w = fx::narrow<Speed>(up<59>(in.v_R * e3.sin) + up<59>(k2 * in.e2) - t.omega_E * in.e1, sat);
  return t;
}

PlatformCommand platform_law(const TorchCommand& torch, const Configuration& conf, const JointTrig& trig,
                             const Config& cfg, Saturation& sat) {
  PlatformCommand p;
  const CurvatureError k5e5 = fx::narrow<CurvatureError>(cfg.k5 * conf.e5, sat);
  // Q54 (±512 rad/s): CurvatureError·Speed is Q52, AngleGain·Trig Q54.
  p.omega_Pd = fx::narrow<Rate>(up<54>(torch.omega_E) + up<54>(k5e5 * torch.u) + cfg.k6 * trig.e6.sin, sat);
  // Q58 (±32 m/s): Length·Rate is Q55, Speed·Trig Q58, Gain·Length Q53.
  p.v_Pd = fx::narrow<Speed>(up<58>(conf.D_hat * p.omega_Pd) + torch.u * trig.e6.cos +
                                 up<58>(cfg.k14[3] * conf.e4),
                             sat);
  return p;
}

ArmTarget arm_target(const TorchCommand& torch, const PlatformCommand& platform, const Configuration& conf,
                     const JointTrig& trig, Saturation& sat) {
  // Rot(θ1+θ2+θ3 − π/2) = Rot(e6); Q58 (±32 m/s).
  const Trig c = trig.e6.cos, s = trig.e6.sin;
  ArmTarget a;
  a.x_dot = fx::narrow<Speed>(c * torch.u - s * torch.w - up<58>(platform.v_Pd) +
                                  up<58>(platform.omega_Pd * conf.y_hat),
                              sat);
  a.y_dot = fx::narrow<Speed>(s * torch.u + c * torch.w - up<58>(platform.omega_Pd * conf.x_hat), sat);
  a.phi_dot = fx::narrow<Rate>(torch.omega_E - platform.omega_Pd, sat);
  return a;
}

WheelCommand wheel_map(const PlatformCommand& platform, const Estimates& est, Saturation& sat) {
  // Q52 (±2048 rad/s): InvLength·Speed is Q52, Ratio·Rate Q50.
  const fx::Wide<52> along = est.a1 * platform.v_Pd;
  const fx::Wide<52> turn = up<52>(est.a2 * platform.omega_Pd);
  return {fx::narrow<WheelRate>(along + turn, sat), fx::narrow<WheelRate>(along - turn, sat)};
}

}  // namespace wmm::core
