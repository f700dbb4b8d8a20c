// Wheel law `pe` (control-law.md §4b): α in fixed point, the skip rule, the identifier against the double
// reference tick by tick, and the projection with its counter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <tuple>

#include "support.hpp"
#include "wmm/core/pe_identifier.hpp"

namespace wmm::core::test {
namespace {

TEST(PeFilterGain, SeriesMatchesExp) {
  struct Case {
    Gain lambda;
    Period T;
  };
  for (const Case c : {Case{Gain::from(5.0), Period::from(0.01)}, Case{Gain::from(5.0), Period::from(0.05)},
                       Case{Gain::from(1.0), Period::from(0.001)}, Case{Gain::from(50.0), Period::from(0.0199)},
                       Case{Gain::from(0.1), Period::from(0.01)}}) {
    Saturation sat;
    const double x = to_double(c.lambda) * to_double(c.T);
    const double alpha = to_double(filter_gain(c.lambda, c.T, sat));
    // λT is rounded to Q31 (2.3e-10) and each Horner step to Q30: a few 1e-10 in all.
    EXPECT_NEAR(alpha, 1.0 - std::exp(-x), 2e-9) << "λT = " << x;
    EXPECT_EQ(sat.count(), 0u);
  }
  Controller ctl(paper_config(WheelLaw::pe));
  EXPECT_NEAR(to_double(ctl.pe_filter_gain()), 1.0 - std::exp(-5.0 * to_double(Period::from(0.01))), 2e-9);
}

// A deterministic smooth sequence: decaying seam error, joints moving near home.
Inputs sequence_inputs(int k, double vR, double wR) {
  const double t = 0.01 * k;
  const double d = std::exp(-t / 2.0);
  return inputs({kHome[0] + 0.05 * std::sin(0.7 * t), kHome[1] + 0.04 * std::sin(0.5 * t + 1),
                 kHome[2] + 0.03 * std::cos(0.3 * t)},
                0.004 * d * std::cos(1.3 * t) + 0.0004, 0.003 * d * std::sin(0.9 * t), 0.2 * d * std::cos(0.4 * t), vR, wR);
}

TEST(PeSkipRule, FirstTickAndReferenceChangesSkip) {
  Controller ctl(paper_config(WheelLaw::pe));
  auto step = [&](int k, double vR, double wR) { return ctl.step(sequence_inputs(k, vR, wR)); };
  EXPECT_NE(step(0, 0.0075, 0.0).flags & kFlagPeSkipped, 0u);  // first tick: no previous
  EXPECT_EQ(step(1, 0.0075, 0.0).flags & kFlagPeSkipped, 0u);
  EXPECT_EQ(step(2, 0.0075, 0.0).flags & kFlagPeSkipped, 0u);
  const Estimates before = ctl.estimates();
  EXPECT_NE(step(3, 0.0075, 0.05).flags & kFlagPeSkipped, 0u);  // ω_R changed: segment junction
  EXPECT_EQ(ctl.estimates().a1, before.a1);                     // no wheel update on a skipped tick
  EXPECT_EQ(ctl.estimates().a2, before.a2);
  EXPECT_EQ(step(4, 0.0075, 0.05).flags & kFlagPeSkipped, 0u);
  EXPECT_NE(step(5, 0.0, 0.0).flags & kFlagPeSkipped, 0u);      // v_R changed: seam end
  EXPECT_EQ(step(6, 0.0, 0.0).flags & kFlagPeSkipped, 0u);
  ctl.reset();
  EXPECT_NE(step(7, 0.0, 0.0).flags & kFlagPeSkipped, 0u);      // reset forgets the previous tick
  // Other laws never raise the pe flag.
  Controller paper(paper_config(WheelLaw::paper));
  EXPECT_EQ(paper.step(sequence_inputs(0, 0.0075, 0)).flags & kFlagPeSkipped, 0u);
}

// Runs the core and the double pe reference side by side; the reference gets the core's own
// tick values (x̂_E, ŷ_E, D̂, e6, v_Pd, ω_Pd) so only the identifier's arithmetic is compared.
// The double pe identifier with the parameters of c.
ref::Pe reference_pe(const Config& c) {
  ref::Pe pe;
  pe.a10 = to_double(c.initial.a1);
  pe.a20 = to_double(c.initial.a2);
  pe.tau = to_double(c.pe.tau);
  pe.vn = to_double(c.pe.v_n);
  pe.lambda = to_double(c.pe.lambda);
  pe.lo = to_double(c.pe.lo);
  pe.hi = to_double(c.pe.hi);
  return pe;
}

struct SideBySide {
  Config cfg;
  Controller ctl;
  ref::Pe pe;
  explicit SideBySide(const Config& c) : cfg(c), ctl(c), pe(reference_pe(c)) {}
  std::array<bool, 2> step(const Inputs& in, Outputs& o) {
    o = ctl.step(in);
    const ref::Est est = est_of(o.used);
    ref::Tick t = ref::outputs(in_of(in), est, gains_of(cfg));
    t.xE = to_double(o.e4);
    t.D = est.L[0] * std::sin(3 * ref::kPi / 4) + est.L[1] * std::sin(ref::kPi / 4) + est.L[2];
    t.yE = to_double(o.e5) + t.D;
    t.e6 = to_double(o.e6);
    t.vP = to_double(o.v_P);
    t.wP = to_double(o.omega_P);
    return pe.update(in_of(in), t, gains_of(cfg));
  }
};

TEST(PeIdentifier, MatchesDoubleReferenceTickByTick) {
  SideBySide s(paper_config(WheelLaw::pe));
  double worst_a1 = 0, worst_a2 = 0;
  for (int k = 0; k < 6000; ++k) {
    const double wR = (k >= 2000 && k < 4000) ? 0.05 : 0.0;  // two junctions
    Outputs o;
    const auto r = s.step(sequence_inputs(k, 0.0075, wR), o);
    ASSERT_EQ((o.flags & kFlagPeSkipped) != 0, r[0]) << "tick " << k;
    ASSERT_EQ(o.saturations, 0u) << "tick " << k;
    const Estimates& e = s.ctl.estimates();
    worst_a1 = std::max(worst_a1, std::fabs(to_double(e.a1) - s.pe.a1()) / s.pe.a1());
    worst_a2 = std::max(worst_a2, std::fabs(to_double(e.a2) - s.pe.a2()) / s.pe.a2());
  }
  // The estimates really moved (the synthetic errors are not those of the true plant) ...
  EXPECT_GT(std::fabs(s.pe.rho - 1.0), 1e-3);
  // ... and the fixed-point identifier follows the double one: W, z, ε carry 3.7e-9 (Q28) on
  // signals ~1e-3..1e-2, i.e. ~1e-6 relative per step, filtered and integrated with gain T/τ.
  std::printf("pe fixed vs double over 6000 ticks: max relative |Δâ1| %.3g, |Δâ2| %.3g\n", worst_a1, worst_a2);
  EXPECT_LT(worst_a1, 3e-6);
  EXPECT_LT(worst_a2, 3e-6);
}

// Hand-made tick values for the identifier alone.
struct HandTick {
  Inputs in;
  JointTrig trig;
  Configuration conf;
  PlatformCommand pc;
};
// The identifier alone (paper configuration, law pe) next to the double reference. tick(h) runs both
// on the same hand-made tick values: false if they disagree on the skip or anything saturated; it
// widens the worst relative |Δâ1|, |Δâ2|.
struct AloneVsReference {
  Config cfg = paper_config(WheelLaw::pe);
  Saturation sat;
  PeIdentifier pe;
  ref::Pe r = reference_pe(cfg);
  double worst_a1 = 0, worst_a2 = 0;

  AloneVsReference() { pe.configure(cfg, sat); }
  bool tick(const HandTick& h) {
    const PeIdentifier::Result res = pe.update(h.in, h.conf, h.trig, h.pc, sat);
    ref::Tick tk{};
    std::tie(tk.xE, tk.yE, tk.D) = std::tuple(to_double(h.conf.x_hat), to_double(h.conf.y_hat), to_double(h.conf.D_hat));
    std::tie(tk.e6, tk.vP, tk.wP) = std::tuple(to_double(h.trig.e6_angle), to_double(h.pc.v_Pd), to_double(h.pc.omega_Pd));
    const auto rr = r.update(in_of(h.in), tk, gains_of(cfg));
    worst_a1 = std::max(worst_a1, std::fabs(to_double(pe.wheel_params().a1) - r.a1()) / r.a1());
    worst_a2 = std::max(worst_a2, std::fabs(to_double(pe.wheel_params().a2) - r.a2()) / r.a2());
    return res.skipped == rr[0] && sat.count() == 0u;
  }
};

// The hand-made tick values of the identifier-alone tests, at a moderate speed (times v_scale).
HandTick moderate_values(int k, const Inputs& in, double v_scale = 1.0) {
  const double t = 0.01 * k;
  HandTick h{in, {}, {}, {}};
  h.trig.e6_angle = to_fixed<Angle>(0.4 + 0.1 * std::sin(0.8 * t), "e6");
  h.trig.e6 = fx::sincos(h.trig.e6_angle);
  h.conf.x_hat = to_fixed<Length>(0.5 + 0.05 * std::sin(t), "x");
  h.conf.y_hat = to_fixed<Length>(0.6 + 0.01 * std::cos(t), "y");
  h.conf.D_hat = to_fixed<Length>(0.8, "D");
  h.pc = {to_fixed<Speed>(v_scale * (0.5 + 0.3 * std::sin(0.5 * t)), "v"), to_fixed<Rate>(0.5 + 0.2 * std::cos(0.7 * t), "w")};
  return h;
}

// A platform speed of about 4.5 m/s (beyond what the wheel-rate formats allow the whole controller,
// hence the identifier alone with hand-made tick values): W_f(1, 1) = −v·cos e6/ρ̂ is beyond ±2,
// so m² and g take their overflow-checked sums (the unchecked ones need every factor within
// ±2; z's checked sums are the next test's), x̂_E = 2.1 m does the same for the lever arms (theirs need |x̂_E|, |ŷ_E| ≤ 2 m), and the
// identifier still follows the double reference without saturating.
TEST(PeIdentifier, LargeRegressorTakesCheckedSumsAndMatchesReference) {
  AloneVsReference s;
  for (int k = 0; k < 1000; ++k) {
    HandTick h = moderate_values(k, sequence_inputs(k, 4.0, 0.5));
    h.conf.x_hat = to_fixed<Length>(2.1, "x");  // beyond 2 m: the lever arms' checked sums too
    h.pc.v_Pd = to_fixed<Speed>(4.5 + 0.3 * std::sin(0.5 * 0.01 * k), "v");
    ASSERT_GT(std::fabs(to_double(h.pc.v_Pd) * to_double(h.trig.e6.cos)), 2.0 * 1.4);  // |W(1, 1)| > 2 for ρ̂ ≤ 1.4
    ASSERT_TRUE(s.tick(h)) << "tick " << k;
  }
  EXPECT_GT(std::fabs(s.r.rho - 1.0) + std::fabs(s.r.kappa - 1.0), 1e-3);  // the estimates moved
  std::printf("pe fixed vs double, v_P ≈ 4.5 m/s: max relative |Δâ1| %.3g, |Δâ2| %.3g\n", s.worst_a1, s.worst_a2);
  EXPECT_LT(s.worst_a1, 3e-6);
  EXPECT_LT(s.worst_a2, 3e-6);
}

// One tick of the identifier alone, with the hand-made tick values of moderate_values at a moderate
// speed, so that z, ε, m² and g stay within the ranges of their unchecked sums.
PeIdentifier::Result moderate_tick(PeIdentifier& pe, int k, const Inputs& in, Saturation& sat) {
  const HandTick h = moderate_values(k, in);
  return pe.update(h.in, h.conf, h.trig, h.pc, sat);
}

// The step divides by m² through 1/mantissa(m²), a Newton step from the last one while m²'s exponent
// stays and its mantissa moves by less than 2^-16, the full reciprocal otherwise. Platform speed
// steps (×0.6 → ×2.4 → ×0.3 of the moderate ticks' speed: m² moves by 16 and 1/64, through many exponents as W_f follows)
// take both paths, in turn and back; the identifier follows the double reference all along.
TEST(PeIdentifier, MantissaReciprocalNewtonAndFullAgreeWithReference) {
  AloneVsReference s;
  for (int k = 0; k < 3000; ++k) {
    const double v = k < 1000 ? 0.6 : (k < 2000 ? 2.4 : 0.3);  // × (0.5 + 0.3 sin): 0.12 .. 1.92 m/s
    const HandTick h = moderate_values(k, sequence_inputs(k, v, 0.2), v);
    ASSERT_TRUE(s.tick(h)) << "tick " << k;
  }
  EXPECT_GT(std::fabs(s.r.rho - 1.0) + std::fabs(s.r.kappa - 1.0), 1e-3);  // the estimates moved
  std::printf("pe fixed vs double, speed steps: max relative |Δâ1| %.3g, |Δâ2| %.3g\n", s.worst_a1, s.worst_a2);
  EXPECT_LT(s.worst_a1, 3e-6);
  EXPECT_LT(s.worst_a2, 3e-6);
}

// With lo < 1/2 the bound 1/lo of θ̂ is above 2, so z and ε take their overflow-checked sums
// (the unchecked ones rely on θ̂ < 2); on a run that never reaches that bound both identifiers
// compute the same θ̂ and â to the bit. A jump of e1 by 0.2 m in one tick (Δe1/T = 20 m/s, beyond
// PeRate's ±8) sends the first one to its checked sums too: both saturate and count alike.
// On the way, â = a(0)/θ̂ to a few lsb.
TEST(PeIdentifier, UncheckedAndCheckedSumsAgreeAndSaturateAlike) {
  Config fast_cfg = paper_config(WheelLaw::pe);
  Config checked_cfg = fast_cfg;
  checked_cfg.pe.lo = Bound::from(0.45);
  Saturation fast_sat, checked_sat;
  PeIdentifier fast, checked;
  fast.configure(fast_cfg, fast_sat);
  checked.configure(checked_cfg, checked_sat);
  for (int k = 0; k < 2000; ++k) {
    const Inputs in = sequence_inputs(k, 0.5, 0.5);
    const PeIdentifier::Result a = moderate_tick(fast, k, in, fast_sat);
    const PeIdentifier::Result b = moderate_tick(checked, k, in, checked_sat);
    ASSERT_EQ(a.skipped, b.skipped) << "tick " << k;
    ASSERT_EQ(fast.params().rho, checked.params().rho) << "tick " << k;
    ASSERT_EQ(fast.params().kappa, checked.params().kappa) << "tick " << k;
    ASSERT_EQ(fast.wheel_params().a1, checked.wheel_params().a1) << "tick " << k;
    ASSERT_EQ(fast.wheel_params().a2, checked.wheel_params().a2) << "tick " << k;
    // â = a(0)/θ̂ whether 1/θ̂ came from the Newton step or the full reciprocal (θ̂ moves fast at first):
    // within 1 lsb of Q27 (1/(ρ̂κ̂)) times a(0)·κ̂, about 5 lsb of â's Q24.
    const double rho = to_double(fast.params().rho), kappa = to_double(fast.params().kappa);
    ASSERT_NEAR(to_double(fast.wheel_params().a1), to_double(fast_cfg.initial.a1) / rho, 5.0 / (1 << 24)) << k;
    ASSERT_NEAR(to_double(fast.wheel_params().a2), to_double(fast_cfg.initial.a2) / kappa, 5.0 / (1 << 24)) << k;
  }
  EXPECT_EQ(fast.projections(), 0u);
  EXPECT_EQ(checked.projections(), 0u);
  EXPECT_EQ(fast_sat.count(), 0u);
  EXPECT_EQ(checked_sat.count(), 0u);
  EXPECT_GT(std::fabs(to_double(fast.params().rho) - 1.0) + std::fabs(to_double(fast.params().kappa) - 1.0), 1e-3);
  Inputs jump = sequence_inputs(2000, 0.5, 0.5);
  jump.e1 = to_fixed<SeamError>(to_double(jump.e1) + 0.2, "e1");
  EXPECT_FALSE(moderate_tick(fast, 2000, jump, fast_sat).skipped);
  EXPECT_FALSE(moderate_tick(checked, 2000, jump, checked_sat).skipped);
  EXPECT_GT(fast_sat.count(), 0u);
  EXPECT_EQ(fast_sat.count(), checked_sat.count());
  EXPECT_EQ(fast.params().rho, checked.params().rho);
  EXPECT_EQ(fast.params().kappa, checked.params().kappa);
}

// W(3, 2) = −ω_Pd/κ̂ at Q28 (±8): exact for ω_Pd/κ̂ in (−8, 8] rad/s, saturated (and counted) beyond.
TEST(PeRegressor, TurnRateEntrySaturatesBeyondItsFormat) {
  const Inputs in = sequence_inputs(0, 0.0075, 0.0);
  JointTrig trig{};
  trig.e6 = fx::sincos(Angle::from(0.3));
  const Configuration conf{};
  const PeInvParam one = PeInvParam::from(1.0);
  for (const double w : {7.9, -7.9, 8.0, -8.0 + 1.0 / (1 << 26)}) {
    Saturation sat;
    const Regressor r = pe_regressor(in, conf, trig, PlatformCommand{Speed::zero(), to_fixed<Rate>(w, "w")}, one, one, sat);
    EXPECT_EQ(r[2][1].raw(), -to_fixed<Rate>(w, "w").raw() * 4) << w;
    EXPECT_EQ(sat.count(), 0u) << w;
  }
  for (const double w : {-8.0, 9.0, -9.0, 31.0}) {
    Saturation sat;
    const Regressor r = pe_regressor(in, conf, trig, PlatformCommand{Speed::zero(), to_fixed<Rate>(w, "w")}, one, one, sat);
    EXPECT_EQ(r[2][1], w > 0 ? PeRate::min() : PeRate::max()) << w;
    EXPECT_EQ(sat.count(), 1u) << w;
  }
}

// W_k as section 4b writes it, each entry one narrow of its exact product or sum (the plain form the
// identifier's high-word and unchecked paths must reproduce bit for bit).
Regressor plain_regressor(const Inputs& in, const Configuration& conf, const JointTrig& trig, const PlatformCommand& pc,
                          PeInvParam inv_rho, PeInvParam inv_kappa, Saturation& sat) {
  const Speed sv = fx::narrow<Speed>(pc.v_Pd * inv_rho, sat);
  const Rate sw = fx::narrow<Rate>(pc.omega_Pd * inv_kappa, sat);
  const Trig c = trig.e6.cos, s = trig.e6.sin;
  const Length arm1 = fx::narrow<Length>(in.e2.wide().align<59>() + conf.y_hat * c - conf.x_hat * s, sat);
  const Length arm2 = fx::narrow<Length>(-in.e1.wide().align<59>() - conf.y_hat * s - conf.x_hat * c, sat);
  Regressor w;
  w[0] = {fx::narrow<PeRate>(-(sv * c), sat), fx::narrow<PeRate>(sw * arm1, sat)};
  w[1] = {fx::narrow<PeRate>(sv * s, sat), fx::narrow<PeRate>(sw * arm2, sat)};
  w[2] = {PeRate::zero(), fx::narrow<PeRate>(-sw.wide(), sat)};
  return w;
}

// Random tick values at every scale of their formats, on both sides of each shortcut's bound (|v_Pd| 2 m/s,
// |ω_Pd| 8 rad/s, |sv| 2 m/s, |sw| 1 rad/s, |x̂|, |ŷ| 1 m): the regressor equals the plain form, saturations too.
TEST(PeRegressor, HighWordEntriesEqualThePlainNarrows) {
  std::mt19937_64 rng(7);
  const auto any = [&rng](int max_shift) {
    const auto raw = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng()));
    return raw >> static_cast<int>(rng() % static_cast<std::uint64_t>(max_shift + 1));
  };
  int fast = 0;
  for (int i = 0; i < 200'000; ++i) {
    Inputs in{};
    in.e1 = SeamError::from_raw(any(31));
    in.e2 = SeamError::from_raw(any(31));
    Configuration conf{};
    conf.x_hat = Length::from_raw(any(8));
    conf.y_hat = Length::from_raw(any(8));
    JointTrig trig{};
    trig.e6 = fx::sincos(Angle::from_raw(any(2)));
    const PlatformCommand pc{Speed::from_raw(any(12)), Rate::from_raw(any(12))};
    const PeInvParam inv_rho = PeInvParam::from_raw(static_cast<std::int32_t>((1u << 29) + rng() % (3u << 29)));
    const PeInvParam inv_kappa = PeInvParam::from_raw(static_cast<std::int32_t>((1u << 29) + rng() % (3u << 29)));
    Saturation sat, plain_sat;
    const Regressor w = pe_regressor(in, conf, trig, pc, inv_rho, inv_kappa, sat);
    const Regressor p = plain_regressor(in, conf, trig, pc, inv_rho, inv_kappa, plain_sat);
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t c = 0; c < 2; ++c) ASSERT_EQ(w[r][c].raw(), p[r][c].raw()) << "draw " << i << " entry " << r << c;
    }
    ASSERT_EQ(sat.count(), plain_sat.count()) << "draw " << i;
    fast += std::abs(to_double(pc.v_Pd)) < 1.0 && std::abs(to_double(pc.omega_Pd)) < 0.5 &&
            std::abs(to_double(conf.x_hat)) < 1.0 && std::abs(to_double(conf.y_hat)) < 1.0;
  }
  EXPECT_GT(fast, 20'000);  // the shortcuts were taken often, and so were the plain paths
  EXPECT_LT(fast, 180'000);
}

TEST(PeIdentifier, ProjectionClipsAndCounts) {
  Config c = paper_config(WheelLaw::pe);
  c.pe.lo = Bound::from(0.999);
  c.pe.hi = Bound::from(1.001);
  SideBySide s(c);
  std::uint32_t flagged = 0;
  for (int k = 0; k < 3000; ++k) {
    Outputs o;
    const auto r = s.step(sequence_inputs(k, 0.0075, 0.0), o);
    const bool clipped = (o.flags & kFlagWheelProjected) != 0;
    EXPECT_EQ(clipped, r[1]) << "tick " << k;
    if (clipped) ++flagged;
    const double a1 = to_double(s.ctl.estimates().a1), a10 = to_double(c.initial.a1);
    EXPECT_GE(a1, 0.999 * a10 * (1 - 1e-8));
    EXPECT_LE(a1, 1.001 * a10 * (1 + 1e-8));
  }
  EXPECT_GT(flagged, 100u);
  EXPECT_EQ(s.ctl.pe_projections(), flagged);
  EXPECT_EQ(static_cast<int>(flagged), s.pe.clips);
  s.ctl.reset();
  EXPECT_EQ(s.ctl.pe_projections(), 0u);
}

}  // namespace
}  // namespace wmm::core::test
