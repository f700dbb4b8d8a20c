// Wheel law `pe` (control-law.md section 4b): filter, normalised gradient step, projection, skip rule.
#include "wmm/core/pe_identifier.hpp"

#include "tick_common.hpp"

namespace wmm::core {

using detail::up;
// The full product of two raws (one SMULL/SMLAL), for the sums below: fx's operator* hides its operands
// from GCC (against a full int64 multiply of a value just narrowed), at a register copy per reused
// operand; none is needed here (checked on the M4 code: every such product is a 32×32 multiply).
using fx::detail::mul_q31_full;

namespace {

using HornerTerm = fx::Fixed<30, u::One>;  // ±2, 9.3e-10: Horner partial sums of the α series
constexpr int kSeriesTerms = 13;           // remainder (λT)^13/13! < 1.7e-10 for λT < 1

// A positive Wide<56> as mantissa·2^exponent with the mantissa in [1, 2): the pe step divides by
// m², whose useful range (v_n² ≈ 6e-5 up to 10^3) is wider than any 32-bit format.
struct Normalised {
  Mantissa mantissa{};
  int shift = 0;  // raw(m²) ≈ raw(mantissa)·2^shift
};

Normalised normalise(fx::Wide<56> w) {
  // t = the top 32 bits of raw (bit 31 set), raw ∈ [t, t + 1)·2^(32 − z): shift = 33 − z, and
  // round(raw·2^-shift) = (t + 1) >> 1 (for z > 32, t is raw shifted left and even: exact).
  const auto u = static_cast<std::uint64_t>(w.raw());  // > 0: m² ≥ v_n² > 0
  const auto hi = static_cast<std::uint32_t>(u >> 32), lo = static_cast<std::uint32_t>(u);
  int z = 0;
  std::uint32_t t = 0;
  if (hi != 0u) {
    z = __builtin_clz(hi);
    t = (hi << z) | ((lo >> 1) >> (31 - z));  // lo >> (32 − z), also for z = 0
  } else {
    z = 32 + __builtin_clz(lo);
    t = lo << (z - 32);
  }
  std::uint32_t m = (t >> 1) + (t & 1u);
  int shift = 33 - z;
  if (m == (std::uint32_t{1} << 31)) {  // rounding carried into bit 31
    m >>= 1;
    ++shift;
  }
  return {Mantissa::from_raw(static_cast<std::int32_t>(m)), shift};
}

// round(raw(g)·2^-shift) as NormalisedGradient (the caller reads it as g/2^shift at Q24) for
// shift in [2, 32], in 32-bit steps: t = floor(raw·2^-(shift−1)) from the two words, and when t fits
// an int32, round(t/2) = (t >> 1) + (t & 1) does too. False when t does not fit (the caller then
// takes shifted() and narrow, which round the same way and saturate).
bool shifted_small(fx::Wide<56> g, int shift, NormalisedGradient& out) {
  const auto u = static_cast<std::uint64_t>(g.raw());
  const auto lo = static_cast<std::uint32_t>(u);
  const auto hi = static_cast<std::int32_t>(static_cast<std::uint32_t>(u >> 32));
  const int s = shift - 1;  // 1..31
  const auto t = static_cast<std::int32_t>((lo >> s) | (static_cast<std::uint32_t>(hi) << (32 - s)));
  if ((hi >> s) != (t < 0 ? -1 : 0)) return false;
  out = NormalisedGradient::from_raw((t >> 1) + (t & 1));
  return true;
}

// raw(w)·2^-shift rounded, as Wide<30> (the caller reads it as value·2^-30).
fx::Wide<30> shifted(fx::Wide<56> w, int shift, Saturation& sat) {
  const std::int64_t raw = w.raw();
  if (shift > 0) {
    const std::int64_t half = std::int64_t{1} << (shift - 1);
    std::int64_t r = 0;
    if (__builtin_add_overflow(raw, half, &r)) {
      sat.note();
      return fx::Wide<30>::from_raw(INT64_MAX >> shift);
    }
    return fx::Wide<30>::from_raw(r >> shift);
  }
  const std::int64_t limit = INT64_MAX >> -shift;
  if (raw > limit || raw < -limit) {
    sat.note();
    return fx::Wide<30>::from_raw(raw < 0 ? -limit : limit);
  }
  return fx::Wide<30>::from_raw(static_cast<std::int64_t>(static_cast<std::uint64_t>(raw) << -shift));
}

// The pe update's reciprocals, from the kernel fx::detail::recip_q64 alone (2^64/m, never above,
// at most 2 below), not correctly rounded as fx::recip_round (which costs twice the instructions):
// recip_q30: 1/x at Q30 for a mantissa x in [1, 2) (Q30); result in (1/2, 1], error ≤ 1 lsb
// (0.5 lsb of rounding plus at most 2^-1 lsb from the kernel).
Mantissa recip_q30(Mantissa x) {
  const std::uint64_t y = fx::detail::recip_q64(static_cast<std::uint32_t>(x.raw()) << 1);  // 2^63/x
  return Mantissa::from_raw(static_cast<std::int32_t>((y + 4u) >> 3));  // 2^60/x in (2^29, 2^30]
}
// recip_q27: 1/x at Q27 for x in (1/16, 16) (Q27); error ≤ 1 lsb as recip_q30. x ≤ 0 or below
// 1/16 (1/x at or beyond the format) saturates (counted), as fx::recip_round would.
template <class P>
P recip_q27(P x, Saturation& sat) {
  static_assert(P::kFrac == 27);
  if (x.raw() <= 0) {
    sat.note();
    return P::max();
  }
  const auto mag = static_cast<std::uint32_t>(x.raw());
  const int z = __builtin_clz(mag);
  const int e = 10 - z;  // 2^54/x = (2^(64-z)/x)·2^(z-10)
  if (e < 2) {           // x below 2^23 lsb (1/16): 1/x at or beyond the format
    sat.note();
    return P::max();
  }
  const std::uint64_t y = fx::detail::recip_q64(mag << z);
  const std::uint64_t q = (y + (std::uint64_t{1} << (e - 1))) >> e;
  if (q > static_cast<std::uint64_t>(INT32_MAX)) {
    sat.note();
    return P::max();
  }
  return P::from_raw(static_cast<std::int32_t>(q));
}

// recip_q30_newton: 1/x at Q30 by one Newton step y ← y + y·δ, δ = 1 − x·y, from last tick's y (Q30),
// for x at Q18..Q31 (x·y at Q48..Q61): the error becomes δ² plus the roundings (δ truncated to Q32:
// < 0.5 lsb; y·δ rounded: 0.5 lsb), within 1.5 lsb of Q30 for |δ| < 2^-16, and θ̂ (or m²'s mantissa)
// moves far less than that per tick. False (y unchanged) for |δ| ≥ 2^-16, or when the result would
// leave the format: the caller then takes recip_q30 or recip_q27.
template <class X>
bool recip_q30_newton(X x, fx::Fixed<30, u::One>& y) {
  constexpr int kF = X::kFrac + 30;  // x·y's format; δ·2^kF needs kF ≤ 61
  static_assert(kF >= 48 && kF <= 61);
  const std::int64_t e = (std::int64_t{1} << kF) - mul_q31_full(x, y);  // δ at Q(kF)
  const auto e_hi = static_cast<std::uint32_t>(static_cast<std::uint64_t>(e) >> 32);
  constexpr std::uint32_t kHalfRange = std::uint32_t{1} << (kF - 48);          // |δ| < 2^-16: |e_hi| < 2^(kF−48)
  if (e_hi + kHalfRange >= 2u * kHalfRange) return false;
  const auto e32 = static_cast<std::int32_t>(e >> (kF - 32));  // δ at Q32, |δ| ≤ 2^16 lsb
  const std::int32_t c = fx::detail::mul_q31_high_round(y.raw(), e32);  // y·δ, Q30
  std::int32_t out = 0;
  if (__builtin_add_overflow(y.raw(), c, &out)) return false;
  y = fx::Fixed<30, u::One>::from_raw(out);
  return true;
}

// One filter step a ← (1−α)·a + α·b, rounded once (half up, as narrow). With α ≥ 0 and
// (1−α) + α = 2^31 exactly (configure) the result lies between a and b: it cannot leave the
// format, so the sum is formed and rounded in plain int64 (|sum| ≤ 2^62), no saturation path.
PeRate filtered(PeRate a, PeRate b, FilterGain alpha, FilterGain one_minus_alpha) {
  const std::int64_t sum = std::int64_t{a.raw()} * one_minus_alpha.raw() + std::int64_t{b.raw()} * alpha.raw();
  return PeRate::from_raw(static_cast<std::int32_t>((sum + (std::int64_t{1} << 30)) >> 31));
}
// The same value as a + round(α·(b − a)): (1−α)·a + α·b = a·2^31 + α·(b − a) at Q31 and a is whole.
// With 2α < 2^31 (alpha2 = 2α at Q32) that is the rounded high word of alpha2·(b − a), one
// multiply-accumulate; when b − a leaves the int32 range, the form above.
PeRate filtered_by_difference(PeRate a, PeRate b, std::int32_t alpha2, FilterGain alpha, FilterGain one_minus_alpha) {
  std::int32_t d = 0;
  if (__builtin_sub_overflow(b.raw(), a.raw(), &d)) return filtered(a, b, alpha, one_minus_alpha);
  return PeRate::from_raw(fx::detail::mla_q31_high_round(a.raw(), d, alpha2));  // between a and b: no overflow
}

// |x| ≤ 2^b exactly when magnitude(x) < 2^b: it is x for x ≥ 0 and −x − 1 (= ~x) below.
std::uint32_t magnitude(std::int32_t x) { return static_cast<std::uint32_t>(x < 0 ? ~x : x); }
template <class T>
std::uint32_t magnitude(T x) {
  return magnitude(x.raw());
}

// a + b without the int64 overflow check, for sums whose bound (stated where they are formed) is
// below 2^63. A θ̂ component lies in [1/hi, 1/lo] ⊂ (1/4, 4) (projection), so 0 < raw(θ̂) < 2^31
// and any PeRate × θ̂ has |raw| < 2^31·2^31 = 2^62.
template <int F>
fx::Wide<F> plus_bounded(fx::Wide<F> a, fx::Wide<F> b) {
  return fx::Wide<F>::from_raw(a.raw() + b.raw(), a.overflow() || b.overflow());
}

// narrow<R>(w) for a w whose bound (shown where it is formed) keeps the rounded value inside R: the
// same rounding (half up), without the range check.
template <class R, int F>
R rounded_in_range(fx::Wide<F> w) {
  return R::from_raw(static_cast<std::int32_t>(fx::detail::round_off<F - R::kFrac>(w.raw())));
}

// −x at Q28: exact (x·4) for raw(x) in (−2^29, 2^29], where −x·4 fits an int32; otherwise narrow.
WMM_TICK_INLINE PeRate negated_rate(Rate x, Saturation& sat) {
  if ((std::uint32_t{1} << 29) - static_cast<std::uint32_t>(x.raw()) < (std::uint32_t{1} << 30)) {
    return PeRate::from_raw(-x.raw() * 4);
  }
  return fx::narrow<PeRate>(-x.wide(), sat);
}

}  // namespace

FilterGain filter_gain(Gain lambda, Period period, Saturation& sat) {
  const FilterGain x = fx::narrow<FilterGain>(lambda * period, sat);
  // 1 − e^(−x) = x·(1 − x/2·(1 − x/3·(1 − …))), evaluated from the innermost term out.
  HornerTerm h = HornerTerm::from(1.0);
  for (int n = kSeriesTerms; n >= 2; --n) {
    const HornerTerm xh = fx::narrow<HornerTerm>(x * h, sat);
    const std::int32_t q = (xh.raw() + n / 2) / n;  // xh ≥ 0 (0 ≤ x < 1, 0 < h ≤ 1)
    h = fx::narrow<HornerTerm>(HornerTerm::from(1.0).wide() - HornerTerm::from_raw(q).wide(), sat);
  }
  return fx::narrow<FilterGain>(x * h, sat);
}

namespace {
WMM_TICK_INLINE Regressor regressor_of(const Inputs& in, const Configuration& conf, const JointTrig& trig,
                       const PlatformCommand& platform, PeInvParam inv_rho, PeInvParam inv_kappa, Saturation& sat) {
  // sv = (â1/a1(0))·v_Pd, sw = (â2/a2(0))·ω_Pd. Below 2 m/s and 8 rad/s, v_Pd·4 and ω_Pd·4 fit their
  // int32 exactly and each product is its own high word (the same value as the narrow).
  Speed sv{};
  Rate sw{};
  if (((magnitude(platform.v_Pd) | magnitude(platform.omega_Pd)) >> 29) == 0) {
    sv = fx::mul_high_round<Speed>(fx::Fixed<30, u::MetrePerSecond>::from_raw(platform.v_Pd.raw() * 4), inv_rho);
    sw = fx::mul_high_round<Rate>(fx::Fixed<28, u::RadianPerSecond>::from_raw(platform.omega_Pd.raw() * 4), inv_kappa);
  } else {
    sv = fx::narrow<Speed>(platform.v_Pd * inv_rho, sat);
    sw = fx::narrow<Rate>(platform.omega_Pd * inv_kappa, sat);
  }
  const Trig c = trig.e6.cos, s = trig.e6.sin;
  // Lever arms of the turn-rate column.
  Length arm1{}, arm2{};
  if (((magnitude(conf.x_hat) | magnitude(conf.y_hat)) >> 29) == 0) {
    // |x̂|, |ŷ| ≤ 2^29 lsb (1 m): |ŷ·c − x̂·s| ≤ 2^29·(2^31 + 32) and e1,2 at Q59 < 2^57, so the sum at Q59
    // stays below 2^61 − 2^29: no overflow, and its rounding to Q29 fits the int32 (no range check).
    const auto p = [](Length a, Trig b) { return mul_q31_full(a, b); };
    using Q59 = fx::Wide<59>;
    // e·2^26 as a product with 2^26 (the empty asm is a code-generation aid, docs/benchmarks.md).
    std::int32_t q26 = std::int32_t{1} << 26;
    __asm__("" : "+r"(q26));
    const Trig ms = Trig::from_raw(-s.raw()), mc = Trig::from_raw(-c.raw());  // |s|, |c| ≤ 2^30 + 16
    arm1 = rounded_in_range<Length>(Q59::from_raw(std::int64_t{in.e2.raw()} * q26 + p(conf.y_hat, c) + p(conf.x_hat, ms)));
    arm2 = rounded_in_range<Length>(Q59::from_raw(std::int64_t{in.e1.raw()} * -q26 + p(conf.y_hat, ms) + p(conf.x_hat, mc)));
  } else {
    arm1 = fx::narrow<Length>(up<59>(in.e2) + conf.y_hat * c - conf.x_hat * s, sat);
    arm2 = fx::narrow<Length>(-up<59>(in.e1) - conf.y_hat * s - conf.x_hat * c, sat);
  }
  Regressor w;
  if (((magnitude(sv) >> 29) | (magnitude(sw) >> 26)) == 0) {
    // |sv| < 2 m/s and |sw| < 1 rad/s: sv·4 (Q30) and sw·32 (Q31) fit exactly, each entry a high word.
    const auto sv4 = fx::Fixed<30, u::MetrePerSecond>::from_raw(sv.raw() * 4);
    const auto sw32 = fx::Fixed<31, u::RadianPerSecond>::from_raw(sw.raw() * 32);
    w[0] = {fx::mul_high_round<PeRate>(sv4, Trig::from_raw(-c.raw())), fx::mul_high_round<PeRate>(sw32, arm1)};  // |c| ≤ 2^30 + 16
    w[1] = {fx::mul_high_round<PeRate>(sv4, s), fx::mul_high_round<PeRate>(sw32, arm2)};
  } else {
    w[0] = {fx::narrow<PeRate>(-(sv * c), sat), fx::narrow<PeRate>(sw * arm1, sat)};
    w[1] = {fx::narrow<PeRate>(sv * s, sat), fx::narrow<PeRate>(sw * arm2, sat)};
  }
  w[2] = {PeRate::zero(), negated_rate(sw, sat)};
  return w;
}
}  // namespace

Regressor pe_regressor(const Inputs& in, const Configuration& conf, const JointTrig& trig,
                       const PlatformCommand& platform, PeInvParam inv_rho, PeInvParam inv_kappa, Saturation& sat) {
  return regressor_of(in, conf, trig, platform, inv_rho, inv_kappa, sat);
}

void PeIdentifier::configure(const Config& cfg, Saturation& sat) {
  using InvTime = fx::Fixed<24, u::PerSecond>;  // ±128 1/s: 1/τ (validation: τ > T ≥ 1/128 s)
  alpha_ = filter_gain(cfg.pe.lambda, cfg.period, sat);
  one_minus_alpha_ = fx::narrow<FilterGain>(fx::Wide<31>::from_raw(std::int64_t{1} << 31) - alpha_.wide(), sat);
  alpha2_ = alpha_.raw() < (std::int32_t{1} << 30) ? alpha_.raw() * 2 : 0;  // 2α at Q32 when it fits (α < 1/2)
  step_gain_ = fx::narrow<StepGain>(cfg.period * fx::recip_round<InvTime>(cfg.pe.tau, sat), sat);
  inv_period_ = fx::recip_round<InvPeriod>(cfg.period, sat);
  // T/τ·4 at Q33 (exact) when T/τ < 1/4, so that the step gain is one high-word product; else 0.
  step_gain_q33_ = decltype(step_gain_q33_)::from_raw(step_gain_.raw() < (std::int32_t{1} << 29) ? step_gain_.raw() * 4 : 0);
  v_n_squared_ = cfg.pe.v_n * cfg.pe.v_n;  // Q56, exact
  lo_ = fx::recip_round<PeParam>(cfg.pe.hi, sat);
  hi_ = fx::recip_round<PeParam>(cfg.pe.lo, sat);
  theta_below_2_ = hi_ < PeParam::from(2.0);  // θ̂ ∈ [1/hi, 1/lo] = [lo_, hi_] (reset: 1 < hi_)
  acc_lo_ = fx::Wide<55>::from_raw(lo_.wide().align<55>().raw() - (std::int64_t{1} << 25));  // rounds to lo_ − 1 lsb below
  acc_hi_ = fx::Wide<55>::from_raw(hi_.wide().align<55>().raw() + (std::int64_t{1} << 25));  // rounds to hi_ + 1 lsb from here
  k_ = {cfg.k14[0], cfg.k14[1], cfg.k14[2]};
  // z's sums go unchecked for θ̂ < 2, k1, k2 < 16/s and k3 < 2/s (measured_regression's bounds).
  regression_bounded_ = theta_below_2_ && k_[0] < Gain::from(16.0) && k_[1] < Gain::from(16.0) && k_[2] < Gain::from(2.0) &&
                        inv_period_ < InvPeriod::from(128.0);  // 1/T at Q24 fits: T > 1/128 s
  k3_q29_ = K3::from_raw(regression_bounded_ ? k_[2].raw() * 32 : 0);  // exact; > 0 (validation)
  inv_period_q24_ = InvPeriodQ24::from_raw(regression_bounded_ ? inv_period_.raw() * 16 : 0);  // exact
  initial_ = {cfg.initial.a1, cfg.initial.a2};
  reset();
}

void PeIdentifier::reset() {
  theta_ = {PeParam::from(1.0), PeParam::from(1.0)};
  theta_acc_ = {theta_.rho.wide().align<55>(), theta_.kappa.wide().align<55>()};
  inv_rho_ = inv_kappa_ = PeInvParam::from(1.0);
  inv_mantissa_ = Mantissa::zero();  // δ = 1 outside the Newton step's range: the first step takes the reciprocal
  mantissa_shift_ = 0;
  wheel_ = initial_;
  have_previous_ = false;
  filter_started_ = false;
  z_f_ = {};
  W_f_ = {};
  prev_W_ = {};
  projections_ = 0;
}

[[gnu::always_inline]] inline std::array<PeRate, 3> PeIdentifier::measured_regression(const Inputs& in, Saturation& sat) const {
  // z = Δe/T − n_{k−1} + W_{k−1}·θ̂_{k−1}, with n = −K·e.
  // W's entry (3, 1) is zero by construction (pe_regressor): row 3 has the κ column only.
  // Rows 1, 2 at Q57 (±64 m/s): SeamError·InvPeriod is Q53, Gain·SeamError Q57.
  // Row 3 at Q57 (±64 rad/s): Angle·InvPeriod is Q48, Gain·Angle Q52.
  const auto& w = prev_W_;
  const PeParam rho = prev_theta_.rho, kappa = prev_theta_.kappa;
  std::int32_t d1 = 0, d2 = 0, d3 = 0;
  if (regression_bounded_ && !__builtin_sub_overflow(in.e1.raw(), prev_e1_.raw(), &d1) &&
      !__builtin_sub_overflow(in.e2.raw(), prev_e2_.raw(), &d2) &&
      !__builtin_sub_overflow(in.e3.raw(), prev_e3_.raw(), &d3) &&
      (((magnitude(d1) | magnitude(d2)) >> 27) | (magnitude(d3) >> 22)) == 0) {
    // Bounds on the raw sums (by regression_bounded_ 0 < θ̂ < 2^30, k1,2 < 2^28, k3 at Q29 < 2^30 and
    // 1/T at Q24 < 2^31 lsb; |W|, |e| ≤ 2^31), with |Δe1,2| < 2^27 (1/64 m) and |Δe3| < 2^22 lsb
    // (2^-6 rad, so Δe3 needs no wrap, and Δe3·32 fits an int32): rows 1, 2 below 2^58 + 2^59 +
    // 2·2^61, row 3 below 2^58 + 2·2^61, all below 2^63: the same sums without overflow checks.
    const std::int64_t inv_t = inv_period_q24_.raw();  // SeamError·(1/T at Q24) is Q57
    const auto row = [&](std::int32_t d, Gain k, SeamError e, std::size_t i) {
      return fx::Wide<57>::from_raw(std::int64_t{d} * inv_t + mul_q31_full(k, e) + mul_q31_full(w[i][0], rho) +
                                    mul_q31_full(w[i][1], kappa));
    };
    const fx::Wide<57> z3 = fx::Wide<57>::from_raw(std::int64_t{static_cast<std::int32_t>(d3 * 32)} * inv_t +
                                                   mul_q31_full(k3_q29_, prev_e3_) +
                                                   mul_q31_full(w[2][1], kappa));
    return {fx::narrow<PeRate>(row(d1, k_[0], prev_e1_, 0), sat), fx::narrow<PeRate>(row(d2, k_[1], prev_e2_, 1), sat),
            fx::narrow<PeRate>(z3, sat)};
  }
  const SeamError de1 = fx::narrow<SeamError>(in.e1 - prev_e1_, sat);
  const SeamError de2 = fx::narrow<SeamError>(in.e2 - prev_e2_, sat);
  const Angle de3 = fx::wrap_angle(in.e3 - prev_e3_);
  const auto model = [&](std::size_t i) {
    // Q57; two products below 2^62 each (θ̂ > 0, plus_bounded): |sum| < 2^63.
    return plus_bounded(w[i][0] * rho, w[i][1] * kappa);
  };
  const fx::Wide<57> z1 = up<57>(de1 * inv_period_) + k_[0] * prev_e1_ + model(0);
  const fx::Wide<57> z2 = up<57>(de2 * inv_period_) + k_[1] * prev_e2_ + model(1);
  const fx::Wide<57> z3 = up<57>(de3 * inv_period_) + up<57>(k_[2] * prev_e3_) + w[2][1] * kappa;
  return {fx::narrow<PeRate>(z1, sat), fx::narrow<PeRate>(z2, sat), fx::narrow<PeRate>(z3, sat)};
}

[[gnu::always_inline]] inline void PeIdentifier::set_estimates(PeParams before, Saturation& sat) {
  // A component that did not move keeps its 1/θ̂ and â (converged, or held by the projection: the
  // usual case). Otherwise one Newton step from last tick's 1/θ̂ (recip_q30_newton), or, if that fails,
  // both from one reciprocal: 1/(ρ̂κ̂) times κ̂ and ρ̂. With θ̂ in [1/hi, 1/lo] and 1/4 < lo < 1 < hi < 4
  // (validation), ρ̂κ̂ < 16 and 1/(ρ̂κ̂) < 16: both fit Q27 (±16).
  bool new_rho = theta_.rho != before.rho, new_kappa = theta_.kappa != before.kappa;
  if ((new_rho && !recip_q30_newton(theta_.rho, inv_rho_)) || (new_kappa && !recip_q30_newton(theta_.kappa, inv_kappa_))) {
    using Product = fx::Fixed<27, u::One>;  // ±16, 7.5e-9
    const Product p = fx::narrow<Product>(theta_.rho * theta_.kappa, sat);
    const Product inv_p = recip_q27(p, sat);
    inv_rho_ = fx::narrow<PeInvParam>(theta_.kappa * inv_p, sat);
    inv_kappa_ = fx::narrow<PeInvParam>(theta_.rho * inv_p, sat);
    new_rho = new_kappa = true;
  }
  if (new_rho) wheel_.a1 = fx::narrow<InvLength>(initial_.a1 * inv_rho_, sat);
  if (new_kappa) wheel_.a2 = fx::narrow<Ratio>(initial_.a2 * inv_kappa_, sat);
}

PeIdentifier::Result PeIdentifier::update(const Inputs& in, const Configuration& conf, const JointTrig& trig,
                                          const PlatformCommand& platform, Saturation& sat) {
  Result r;
  const Regressor w_now = regressor_of(in, conf, trig, platform, inv_rho_, inv_kappa_, sat);
  const PeParams theta_now = theta_;
  r.skipped = !have_previous_ || in.v_R != prev_v_R_ || in.omega_R != prev_omega_R_;
  if (!r.skipped) {
    const std::array<PeRate, 3> z = measured_regression(in, sat);
    if (!filter_started_) {
      z_f_ = z;
      W_f_ = prev_W_;
      filter_started_ = true;
    } else {
      const auto filter = [this, &z](auto f) {
        z_f_ = {f(z_f_[0], z[0]), f(z_f_[1], z[1]), f(z_f_[2], z[2])};
        W_f_[0] = {f(W_f_[0][0], prev_W_[0][0]), f(W_f_[0][1], prev_W_[0][1])};
        W_f_[1] = {f(W_f_[1][0], prev_W_[1][0]), f(W_f_[1][1], prev_W_[1][1])};
        W_f_[2][1] = f(W_f_[2][1], prev_W_[2][1]);  // W(3, 1) = 0, so W_f(3, 1) stays 0
      };
      if (alpha2_ != 0) {
        filter([this](PeRate a, PeRate b) { return filtered_by_difference(a, b, alpha2_, alpha_, one_minus_alpha_); });
      } else {
        filter([this](PeRate a, PeRate b) { return filtered(a, b, alpha_, one_minus_alpha_); });
      }
    }
    // ε = z_f − W_f·θ̂_k; S = diag(1, 1, D̂²) is applied by scaling row 3 with D̂ (Q57, ±64).
    std::array<PeRate, 3> eps{};
    const Regressor& w = W_f_;
    const std::uint32_t w_bits =
        magnitude(w[0][0]) | magnitude(w[0][1]) | magnitude(w[1][0]) | magnitude(w[1][1]) | magnitude(w[2][1]);
    if (w_bits < (std::uint32_t{1} << 28)) {
      // |W_f| < 1: each W_f·θ̂ is a high word (fx::mul_round_in_range); ε is z_f minus those, each subtraction
      // saturating (counted): within 1 lsb of the whole sum rounded once.
      for (std::size_t i = 0; i < 2; ++i) {
        const PeRate first = fx::sub(z_f_[i], fx::mul_round_in_range<PeRate>(w[i][0], theta_now.rho), sat);
        eps[i] = fx::sub(first, fx::mul_round_in_range<PeRate>(w[i][1], theta_now.kappa), sat);
      }
      eps[2] = fx::sub(z_f_[2], fx::mul_round_in_range<PeRate>(w[2][1], theta_now.kappa), sat);
    } else if (theta_below_2_) {
      // Each W_f·θ̂ < 2^31·2^30 (θ̂ < 2), so −W_f·θ̂ (Q57) sums without overflow checks; z_f is whole at
      // Q28, so narrow(z_f − W_f·θ̂) = z_f + narrow(−W_f·θ̂), saturating where it would (the add), unless
      // W_f·θ̂ alone leaves ±8: then the one narrow of the whole (|z_f·2^29| < 2^60, |sum| < 2^60 + 2^62).
      const auto p = [](PeRate a, PeParam b) { return mul_q31_full(a, b); };
      const auto minus = [&sat](PeRate zf, std::int64_t model) {
        Saturation beyond;
        const PeRate m = fx::narrow<PeRate>(fx::Wide<57>::from_raw(-model), beyond);
        if (beyond.any()) return fx::narrow<PeRate>(fx::Wide<57>::from_raw(up<57>(zf).raw() - model), sat);
        return fx::add(zf, m, sat);
      };
      for (std::size_t i = 0; i < 2; ++i) {
        eps[i] = minus(z_f_[i], p(W_f_[i][0], theta_now.rho) + p(W_f_[i][1], theta_now.kappa));
      }
      eps[2] = minus(z_f_[2], p(W_f_[2][1], theta_now.kappa));
    } else {
      for (std::size_t i = 0; i < 2; ++i) {
        eps[i] = fx::narrow<PeRate>(up<57>(z_f_[i]) - W_f_[i][0] * theta_now.rho - W_f_[i][1] * theta_now.kappa, sat);
      }
      eps[2] = fx::narrow<PeRate>(up<57>(z_f_[2]) - W_f_[2][1] * theta_now.kappa, sat);  // W_f(3, 1) = 0
    }
    PeRate ws21{};  // D̂·W_f(3, 2): row 3 of W_f·S^(1/2)
    if (((magnitude(w[2][1]) | magnitude(eps[2])) >> 28) == 0) {
      ws21 = fx::mul_round_in_range<PeRate>(w[2][1], conf.D_hat);  // both below 1 (rad/s)
      eps[2] = fx::mul_round_in_range<PeRate>(eps[2], conf.D_hat);
    } else {
      ws21 = fx::narrow<PeRate>(conf.D_hat * w[2][1], sat);
      eps[2] = fx::narrow<PeRate>(conf.D_hat * eps[2], sat);
    }
    // m² = v_n² + Σ S_ii·|row i of W_f|² and g = W_fᵀ·S·ε, both exact at Q56 (±128).
    fx::Wide<56> m2 = v_n_squared_;
    std::array<fx::Wide<56>, 2> g{};
    // Every entry of W_f·S within [−2, 2), i.e. |raw| ≤ 2^29: the OR of their magnitudes is below 2^29 then.
    const bool bounded = (w_bits | magnitude(ws21)) < (std::uint32_t{1} << 29);
    if (bounded) {
      // Every entry of W_f·S |raw| ≤ 2^29 and |ε| ≤ 2^31: m² ≤ 2^62 (v_n² < 64) + 5·2^58 and
      // |g_j| ≤ 3·2^60, both below 2^63, so the sums are formed without overflow checks (same values).
      const auto p = [](PeRate a, PeRate b) { return mul_q31_full(a, b); };
      m2 = fx::Wide<56>::from_raw(v_n_squared_.raw() + p(w[0][0], w[0][0]) + p(w[0][1], w[0][1]) +
                                  p(w[1][0], w[1][0]) + p(w[1][1], w[1][1]) + p(ws21, ws21));
      g[0] = fx::Wide<56>::from_raw(p(w[0][0], eps[0]) + p(w[1][0], eps[1]));
      g[1] = fx::Wide<56>::from_raw(p(w[0][1], eps[0]) + p(w[1][1], eps[1]) + p(ws21, eps[2]));
    } else {
      for (std::size_t i = 0; i < 2; ++i) {
        for (std::size_t j = 0; j < 2; ++j) {
          m2 = m2 + w[i][j] * w[i][j];
          g[j] = g[j] + w[i][j] * eps[i];
        }
      }
      m2 = m2 + ws21 * ws21;  // row 3: its first entry is zero
      g[1] = g[1] + ws21 * eps[2];
      if (m2.overflow() || g[0].overflow() || g[1].overflow()) sat.note();  // far outside the envelope
    }
    // θ̂ ← θ̂_k + (T/τ)·g/m², with m² = mantissa·2^shift (raw) so that g/m² loses no precision.
    const Normalised n = normalise(m2);
    // m² is a sum of filtered terms: its mantissa, like θ̂, moves little per tick (same shift).
    if (n.shift != mantissa_shift_ || !recip_q30_newton(n.mantissa, inv_mantissa_)) {
      inv_mantissa_ = recip_q30(n.mantissa);
      mantissa_shift_ = n.shift;
    }
    const StepGain gain = step_gain_q33_.raw() != 0 ? fx::mul_high_round<StepGain>(step_gain_q33_, inv_mantissa_)
                                                    : fx::narrow<StepGain>(step_gain_ * inv_mantissa_, sat);
    // g_j·2^-shift read at Q30 and then rounded to Q24, done as one shift by shift + 6 (one rounding).
    const int gshift = n.shift + 6;
    const bool word_shift = gshift >= 2 && gshift <= 32;
    std::array<PeParam, 2> next{};
    for (std::size_t j = 0; j < 2; ++j) {
      NormalisedGradient ratio{};
      if (!(word_shift && shifted_small(g[j], gshift, ratio))) {
        ratio = fx::narrow<NormalisedGradient>(fx::Wide<24>::from_raw(shifted(g[j], gshift, sat).raw()), sat);
      }
      // Q55 (±256): |θ̂ accumulator| < 2^57 (it lies in [lo_, hi_]·2^26 ⊂ (1/4, 4), or is reset to
      // one) and |ratio·gain| ≤ 2^62, so the sum stays below 2^63 without a check.
      const std::int64_t acc = theta_acc_[j].raw() + (ratio * gain).raw();
      // Projection on the accumulator: below acc_lo_ it would round to less than lo_, from acc_hi_ on
      // to more than hi_; in between its Q29 rounding lies in [lo_, hi_] and needs no range check.
      if (acc < acc_lo_.raw() || acc >= acc_hi_.raw()) {
        next[j] = acc < acc_lo_.raw() ? lo_ : hi_;
        theta_acc_[j] = next[j].wide().align<55>();  // exact
        r.projected = true;
      } else {
        theta_acc_[j] = fx::Wide<55>::from_raw(acc);
        next[j] = rounded_in_range<PeParam>(theta_acc_[j]);
      }
    }
    projections_ += r.projected ? 1u : 0u;
    theta_ = {next[0], next[1]};
    set_estimates(theta_now, sat);
  }
  // Memory for tick k+1: this tick's e, reference, W_k and θ̂_k (before the update).
  prev_e1_ = in.e1;
  prev_e2_ = in.e2;
  prev_e3_ = in.e3;
  prev_v_R_ = in.v_R;
  prev_omega_R_ = in.omega_R;
  prev_W_ = w_now;
  prev_theta_ = theta_now;
  have_previous_ = true;
  return r;
}

}  // namespace wmm::core
