#pragma once
// Joint trigonometry, configuration error (eqs. 30, 31) and the closed-form Ĵ⁻¹ solve (eq. 13).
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
using detail::negated;

inline constexpr Angle kHalfPi = Angle::from(1.5707963267948966);
inline constexpr Trig kSinQuarterPi = Trig::from(0.70710678118654752);  // sin(π/4) = sin(3π/4)

// sin/cos of a + b from those of a and b (angle addition): the Q60 sums of two Q30·Q30 products
// are exact (|sum| ≤ 2^61) and rounded once to Q30 (half up). 4 multiplies instead of a sincos.
WMM_TICK_INLINE SinCos angle_sum(const SinCos& a, const SinCos& b) {
  const std::int64_t as = a.sin.raw(), ac = a.cos.raw(), bs = b.sin.raw(), bc = b.cos.raw();
  constexpr std::int64_t kHalf = std::int64_t{1} << 29;
  const std::int64_t s = as * bc + ac * bs;
  const std::int64_t c = ac * bc - as * bs;
  return {Trig::from_raw(static_cast<std::int32_t>((s + kHalf) >> 30)),
          Trig::from_raw(static_cast<std::int32_t>((c + kHalf) >> 30))};
}

WMM_TICK_INLINE JointTrig joint_trig(const std::array<Angle, 3>& theta) {
  JointTrig t;
  t.t1 = fx::sincos(theta[0]);
  t.t2 = fx::sincos(theta[1]);
  t.t3 = fx::sincos(theta[2]);
  // The recurring sums share these three evaluations (each error ≤ 7e-10; a sum adds ≤ 0.5 lsb).
  t.t12 = angle_sum(t.t1, t.t2);
  t.t23 = angle_sum(t.t2, t.t3);
  t.t123 = angle_sum(t.t12, t.t3);
  // In 32 bits when no step overflows and the sum is already in (−π, π] (wrap_angle returns it as is).
  constexpr auto kPi = static_cast<std::uint32_t>(fx::detail::pi_raw(Angle::kFrac));
  std::int32_t e6 = 0;
  if (!__builtin_add_overflow(theta[0].raw(), theta[1].raw(), &e6) &&
      !__builtin_add_overflow(e6, theta[2].raw(), &e6) && !__builtin_sub_overflow(e6, kHalfPi.raw(), &e6) &&
      static_cast<std::uint32_t>(e6) + (kPi - 1u) < 2u * kPi) {
    t.e6_angle = Angle::from_raw(e6);
  } else {
    const auto sum = bounded<28>(theta[0]) + bounded<28>(theta[1]) + bounded<28>(theta[2]) - bounded<28>(kHalfPi);
    t.e6_angle = fx::wrap_angle(sum.wide());
  }
  // e6 = θ1+θ2+θ3 − π/2 (mod 2π): sin e6 = −c123, cos e6 = s123.
  t.e6.sin = negated(t.t123.cos);
  t.e6.cos = t.t123.sin;
  return t;
}

WMM_TICK_INLINE Configuration configuration_error(const JointTrig& trig, const std::array<Length, 3>& L, Saturation& sat) {
  // Sums of Length·Trig products at Q59 (±16 m), exact, each rounded once.
  const auto lt = [](Length l, Trig t) { return bounded<59, kAnyRaw, kTrigRaw>(l, t); };
  const auto x = lt(L[0], trig.t1.cos) + lt(L[1], trig.t12.cos) + lt(L[2], trig.t123.cos);
  const auto y = lt(L[0], trig.t1.sin) + lt(L[1], trig.t12.sin) + lt(L[2], trig.t123.sin);
  const auto d = lt(L[0], kSinQuarterPi) + lt(L[1], kSinQuarterPi) + bounded<59>(L[2]);
  Configuration c;
  c.x_hat = fx::narrow<Length>(x.wide(), sat);
  c.y_hat = fx::narrow<Length>(y.wide(), sat);
  c.D_hat = fx::narrow<Length>(d.wide(), sat);
  c.e4 = c.x_hat;
  c.e5 = fx::sub(c.y_hat, c.D_hat, sat);  // of the rounded values: within 1 lsb of the exact difference
  c.e6 = trig.e6_angle;
  return c;
}

WMM_TICK_INLINE JointRates joint_rates(const JointTrig& trig, const std::array<Length, 3>& L, const ArmTarget& t,
                       const Robustness& rob, Saturation& sat) {
  bool guarded = false;
  Trig s2 = trig.t2.sin;
  if (rob.singularity_guard && s2 < rob.sin_theta2_min && negated(s2) < rob.sin_theta2_min) {
    s2 = (s2 >= Trig::zero()) ? rob.sin_theta2_min : negated(rob.sin_theta2_min);
    guarded = true;
  }
  // Ĵ's third row gives θ̇3 = φ̇ − (θ̇1 + θ̇2); with it, rows 1, 2 are a 2×2 system in θ̇1 and
  // θ̇1 + θ̇2 whose determinant is L̂1·L̂2·sin θ2:
  //   θ̇1 = (ẋ c12 + ẏ s12 + L̂3 s3·φ̇) / (L̂1 sin θ2),
  //   θ̇1 + θ̇2 = −(ẋ c1 + ẏ s1 + L̂3 s23·φ̇) / (L̂2 sin θ2).
  // Numerators at Q55 (±256 m/s; Length·Rate is Q55, the Speed·Trig pair summed at Q58 and floored
  // to it once), denominators Length·Trig at Q59, exact; each quotient is formed at Rate's Q26 from
  // their normalised mantissas.
  const Length l3s3 = fx::mul_round<Length>(L[2], trig.t3.sin, sat);  // one high word for L̂3 below 1 m
  const Length l3s23 = fx::mul_round<Length>(L[2], trig.t23.sin, sat);
  const auto st = [](Speed v, Trig c) { return bounded<58, kAnyRaw, kTrigRaw>(v, c); };
  const auto n1 = (st(t.x_dot, trig.t12.cos) + st(t.y_dot, trig.t12.sin)).coarser<3>() + bounded<55>(l3s3, t.phi_dot);
  const auto n2 = (st(t.x_dot, trig.t1.cos) + st(t.y_dot, trig.t1.sin)).coarser<3>() + bounded<55>(l3s23, t.phi_dot);
  const Rate r1 = fx::quotient_round<Rate>(n1.wide(), L[0] * s2, sat);             // θ̇1
  const Rate r12 = fx::quotient_round<Rate>(n2.wide(), L[1] * negated(s2), sat);  // θ̇1 + θ̇2
  // θ̇2 and θ̇3 from the rounded θ̇1 and θ̇1 + θ̇2: the three rates sum to φ̇ exactly (Ĵ row 3).
  return {{r1, fx::sub(r12, r1, sat), fx::sub(t.phi_dot, r12, sat)}, guarded};
}

}  // namespace wmm::core::tick
