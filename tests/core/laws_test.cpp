// Each equation group of control-law.md §4 against a double evaluation of the spec formula, fed with the
// exact values of the group's fixed-point inputs. Tolerances: a few lsb of the result format plus
// the sin/cos error (≤ 1e-8, math.hpp) times the coefficient it multiplies.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support.hpp"
#include "wmm/core/laws.hpp"
#include "wmm/fixed/bounded_sum.hpp"

namespace wmm::core::test {
namespace {

constexpr double kTrig = 1e-8;  // sin/cos error bound of math.hpp

struct LawsTest : ::testing::Test {
  std::mt19937_64 rng{12345};
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  Inputs random_inputs() {
    return inputs({kHome[0] + uni(-0.3, 0.3), kHome[1] + uni(-0.3, 0.3), kHome[2] + uni(-0.3, 0.3)},
                  uni(-0.03, 0.03), uni(-0.03, 0.03), uni(-0.5, 0.5), uni(-0.05, 0.05), uni(-0.5, 0.5));
  }
  std::array<Length, 3> random_links() {
    return {to_fixed<Length>(uni(0.12, 0.3), "L1"), to_fixed<Length>(uni(0.12, 0.3), "L2"),
            to_fixed<Length>(uni(0.12, 0.3), "L3")};
  }
  Config cfg = paper_config();
};

// The tick's unchecked sums (wmm/fixed/bounded_sum.hpp) assume |raw| ≤ fx::kTrigRaw for every sine and
// cosine, including the angle sums built from them.
TEST_F(LawsTest, JointTrigStaysWithinTheTrigBound) {
  std::int64_t worst = 0;
  const auto check = [&worst](fx::SinCos s) {
    for (const std::int64_t r : {std::int64_t{s.sin.raw()}, std::int64_t{s.cos.raw()}}) worst = std::max(worst, r < 0 ? -r : r);
  };
  for (int n = 0; n < 200000; ++n) {
    std::array<Angle, 3> th{};
    for (Angle& a : th) a = Angle::from_raw(static_cast<std::int32_t>(rng()));
    if (n % 4 == 0) th[1] = Angle::from_raw(static_cast<std::int32_t>(-th[0].raw() + static_cast<std::int32_t>(rng() % 64) - 32));
    const JointTrig t = joint_trig(th);
    for (const fx::SinCos& s : {t.t1, t.t2, t.t3, t.t12, t.t23, t.t123, t.e6}) check(s);
  }
  EXPECT_LE(static_cast<std::uint64_t>(worst), fx::kTrigRaw);
}

TEST_F(LawsTest, JointTrigSharesAnglesAndWrapsE6) {
  for (int n = 0; n < 2000; ++n) {
    // Joints anywhere in the format (±8 rad), not only near home.
    const std::array<double, 3> th = {uni(-7.9, 7.9), uni(-7.9, 7.9), uni(-2.6, 2.6)};
    const Inputs in = inputs(th, 0, 0, 0, 0, 0);
    const ref::In r = in_of(in);
    const JointTrig t = joint_trig(in.theta);
    const double t123 = r.th[0] + r.th[1] + r.th[2];
    EXPECT_NEAR(to_double(t.t12.sin), std::sin(r.th[0] + r.th[1]), 2 * kTrig);
    EXPECT_NEAR(to_double(t.t23.cos), std::cos(r.th[1] + r.th[2]), 2 * kTrig);
    EXPECT_NEAR(to_double(t.t123.sin), std::sin(t123), 3 * kTrig);
    EXPECT_NEAR(to_double(t.t123.cos), std::cos(t123), 3 * kTrig);
    EXPECT_NEAR(to_double(t.e6_angle), ref::wrap(t123 - ref::kPi / 2), 1e-8);
    EXPECT_GT(to_double(t.e6_angle), -ref::kPi);
    EXPECT_LE(to_double(t.e6_angle), ref::kPi);
  }
}

TEST_F(LawsTest, ConfigurationErrorMatchesEq30) {
  Saturation sat;
  for (int n = 0; n < 2000; ++n) {
    const std::array<double, 3> th = {uni(-ref::kPi, ref::kPi), uni(-ref::kPi, ref::kPi), uni(-ref::kPi, ref::kPi)};
    const Inputs in = inputs(th, 0, 0, 0, 0, 0);
    const auto L = random_links();
    const ref::Est e = est_of({L, {}, {}});
    const ref::Tick r = ref::outputs(in_of(in), e, gains_of(cfg));
    const Configuration c = configuration_error(joint_trig(in.theta), L, sat);
    const double tol = 3 * 0.3 * 3 * kTrig + 2 * to_double(Length::lsb());
    EXPECT_NEAR(to_double(c.x_hat), r.xE, tol);
    EXPECT_NEAR(to_double(c.y_hat), r.yE, tol);
    EXPECT_NEAR(to_double(c.D_hat), r.D, 4 * to_double(Length::lsb()));
    EXPECT_NEAR(to_double(c.e4), r.e4, tol);
    EXPECT_NEAR(to_double(c.e5), r.e5, tol);
    EXPECT_NEAR(to_double(c.e6), r.e6, 1e-8);
  }
  EXPECT_EQ(sat.count(), 0u);
}

TEST_F(LawsTest, TorchVelocityMatchesStep1) {
  Saturation sat;
  for (int n = 0; n < 5000; ++n) {
    const Inputs in = random_inputs();
    const ref::In r = in_of(in);
    const ref::Gains g = gains_of(cfg);
    const TorchCommand t = torch_velocity(in, fx::sincos(in.e3), cfg, sat);
    const double wE = r.wR + g.k3 * r.e3;
    EXPECT_NEAR(to_double(t.omega_E), wE, to_double(Rate::lsb()));
    // u, w use the rounded ω_E, as the core does; the rest is one rounding plus sin/cos error.
    const double wEq = to_double(t.omega_E);
    const double tol = std::fabs(r.vR) * kTrig + to_double(Speed::lsb());
    EXPECT_NEAR(to_double(t.u), r.vR * std::cos(r.e3) + g.k1 * r.e1 + wEq * r.e2, tol);
    EXPECT_NEAR(to_double(t.w), r.vR * std::sin(r.e3) + g.k2 * r.e2 - wEq * r.e1, tol);
    // And against the unrounded ω_E within its rounding times |e|.
    EXPECT_NEAR(to_double(t.u), r.vR * std::cos(r.e3) + g.k1 * r.e1 + wE * r.e2, tol + 0.03 * to_double(Rate::lsb()));
  }
  EXPECT_EQ(sat.count(), 0u);
}

TEST_F(LawsTest, PlatformLawMatchesEqs36And37) {
  Saturation sat;
  for (int n = 0; n < 5000; ++n) {
    const Inputs in = random_inputs();
    const auto L = random_links();
    const JointTrig trig = joint_trig(in.theta);
    const Configuration c = configuration_error(trig, L, sat);
    const TorchCommand t = torch_velocity(in, fx::sincos(in.e3), cfg, sat);
    const PlatformCommand p = platform_law(t, c, trig, cfg, sat);
    const ref::Gains g = gains_of(cfg);
    const double e5 = to_double(c.e5), e6 = to_double(c.e6), vE = to_double(t.u);
    const double wP = to_double(t.omega_E) + g.k5 * e5 * vE + g.k6 * std::sin(e6);
    // k5·e5 is rounded to Q24 before it multiplies v_E.
    const double tol_w = g.k6 * kTrig + std::fabs(vE) * to_double(CurvatureError::lsb()) + to_double(Rate::lsb());
    EXPECT_NEAR(to_double(p.omega_Pd), wP, tol_w);
    const double vP = to_double(c.D_hat) * to_double(p.omega_Pd) + vE * std::cos(e6) + g.k4 * to_double(c.e4);
    EXPECT_NEAR(to_double(p.v_Pd), vP, std::fabs(vE) * kTrig + to_double(Speed::lsb()));
  }
  EXPECT_EQ(sat.count(), 0u);
}

TEST_F(LawsTest, ArmTargetMatchesEq13MovingFrame) {
  Saturation sat;
  for (int n = 0; n < 5000; ++n) {
    const Inputs in = random_inputs();
    const auto L = random_links();
    const JointTrig trig = joint_trig(in.theta);
    const Configuration c = configuration_error(trig, L, sat);
    const TorchCommand t = torch_velocity(in, fx::sincos(in.e3), cfg, sat);
    const PlatformCommand p = platform_law(t, c, trig, cfg, sat);
    const ArmTarget a = arm_target(t, p, c, trig, sat);
    const ref::In r = in_of(in);
    const double rot = r.th[0] + r.th[1] + r.th[2] - ref::kPi / 2;
    const double u = to_double(t.u), w = to_double(t.w), vP = to_double(p.v_Pd), wP = to_double(p.omega_Pd);
    const double tol = (std::fabs(u) + std::fabs(w)) * 2 * kTrig + to_double(Speed::lsb());
    EXPECT_NEAR(to_double(a.x_dot), std::cos(rot) * u - std::sin(rot) * w - vP + wP * to_double(c.y_hat), tol);
    EXPECT_NEAR(to_double(a.y_dot), std::sin(rot) * u + std::cos(rot) * w - wP * to_double(c.x_hat), tol);
    EXPECT_EQ(to_double(a.phi_dot), to_double(t.omega_E) - wP);  // exact difference
  }
  EXPECT_EQ(sat.count(), 0u);
}

TEST_F(LawsTest, WheelMapMatchesEq41) {
  Saturation sat;
  for (int n = 0; n < 5000; ++n) {
    const PlatformCommand p{to_fixed<Speed>(uni(-1.2, 1.2), "v"), to_fixed<Rate>(uni(-3, 3), "w")};
    const Estimates e{{}, to_fixed<InvLength>(uni(20, 66), "a1"), to_fixed<Ratio>(uni(2, 8), "a2")};
    const WheelCommand w = wheel_map(p, e, sat);
    const double a1 = to_double(e.a1), a2 = to_double(e.a2), v = to_double(p.v_Pd), o = to_double(p.omega_Pd);
    EXPECT_NEAR(to_double(w.right), a1 * v + a2 * o, to_double(WheelRate::lsb()) / 2);
    EXPECT_NEAR(to_double(w.left), a1 * v - a2 * o, to_double(WheelRate::lsb()) / 2);
  }
  EXPECT_EQ(sat.count(), 0u);
}

TEST_F(LawsTest, LinkAdaptationMatchesEq29) {
  Saturation sat;
  const DerivedGains dg = derive_gains(cfg, sat);
  const ref::Gains g = gains_of(cfg);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(to_double(dg.link_step[static_cast<std::size_t>(i)]), g.T / g.gamma[static_cast<std::size_t>(i)],
                2 * to_double(LinkStepGain::lsb()));
  }
  for (int n = 0; n < 5000; ++n) {
    const Inputs in = random_inputs();
    const auto L = random_links();
    const JointTrig trig = joint_trig(in.theta);
    const PlatformCommand p{to_fixed<Speed>(uni(-1, 1), "v"), to_fixed<Rate>(uni(-3, 3), "w")};
    const std::array<Rate, 3> thd = {to_fixed<Rate>(uni(-6, 6), "t1"), to_fixed<Rate>(uni(-6, 6), "t2"),
                                     to_fixed<Rate>(uni(-6, 6), "t3")};
    const std::array<LinkAccumulator, 3> acc = {L[0].wide().align<59>(), L[1].wide().align<59>(),
                                                L[2].wide().align<59>()};
    const LinkUpdate up = link_adaptation(acc, in, trig, p, thd, dg, cfg.robustness, sat);
    EXPECT_FALSE(up.projected);
    const ref::In r = in_of(in);
    const ref::Est est = est_of({L, {}, {}});
    ref::Tick t{};
    t.wP = to_double(p.omega_Pd);
    const auto expect = ref::link_update(r, est, t, g, {to_double(thd[0]), to_double(thd[1]), to_double(thd[2])});
    for (std::size_t i = 0; i < 3; ++i) {
      // T/γ (rel 6e-8), Ω·(e·cos − e·sin) rounded to Q31 and the projection to Q33, sin/cos
      // error on |e| ≤ 0.042 m, |Ω| ≤ 24 rad/s; then one rounding to Q29.
      const double step = std::fabs(expect[i] - est.L[i]);
      EXPECT_NEAR(to_double(up.links[i]), expect[i],
                  step * 1e-7 + 0.2 * (to_double(SeamRate::lsb()) + 24 * (to_double(SeamError::lsb()) + 0.042 * kTrig)) +
                      to_double(Length::lsb()));
    }
  }
  EXPECT_EQ(sat.count(), 0u);
}

// An estimate driven past its format saturates (counted) and its accumulator is set to it, so the
// next opposite step moves it back at once (no wind-up), and an accumulator handed in from outside
// its format is settled first instead of overflowing its update.
TEST_F(LawsTest, LinkAccumulatorsSettleAtTheirFormat) {
  Saturation sat;
  const DerivedGains dg = derive_gains(cfg, sat);
  const JointTrig trig = joint_trig(inputs(kHome, 0, 0, 0, 0, 0).theta);
  const PlatformCommand p{Speed::zero(), Rate::zero()};
  const std::array<Rate, 3> fast = {Rate::from(20.0), Rate::zero(), Rate::zero()};  // Ω1..3 = 20 rad/s
  Inputs push = inputs(kHome, 0.2, 0, 0, 0, 0);  // e1 = 0.2 m: drive Ωi·e1·… of several m/s
  std::array<LinkAccumulator, 3> acc = {Length::from(3.99).wide().align<59>(), Length::from(3.99).wide().align<59>(),
                                        Length::from(3.99).wide().align<59>()};
  LinkUpdate up{};
  for (int k = 0; k < 50; ++k) {
    up = link_adaptation(acc, push, trig, p, fast, dg, cfg.robustness, sat);
    acc = up.acc;
  }
  EXPECT_GT(sat.count(), 0u);
  bool any_saturated = false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (up.links[i] == Length::max()) {
      any_saturated = true;
      EXPECT_EQ(acc[i].raw(), Length::max().wide().align<59>().raw()) << "link " << i;
    }
    EXPECT_LE(acc[i].raw(), (std::int64_t{1} << 61) + (std::int64_t{1} << 29)) << "link " << i;
  }
  ASSERT_TRUE(any_saturated);
  // One step the other way leaves the saturated value at once.
  const Inputs pull = inputs(kHome, -0.2, 0, 0, 0, 0);
  const LinkUpdate back = link_adaptation(acc, pull, trig, p, fast, dg, cfg.robustness, sat);
  for (std::size_t i = 0; i < 3; ++i) {
    if (up.links[i] == Length::max()) {
      EXPECT_LT(back.links[i], Length::max()) << "link " << i;
    }
  }
  // From outside the format: settled (and counted), never wrapped to the other sign.
  Saturation outside;
  const std::array<LinkAccumulator, 3> huge = {LinkAccumulator::from_raw(INT64_MAX), LinkAccumulator::from_raw(INT64_MIN),
                                               LinkAccumulator::from_raw(std::int64_t{1} << 62)};
  const std::array<Rate, 3> still = {Rate::zero(), Rate::zero(), Rate::zero()};
  const LinkUpdate h = link_adaptation(huge, inputs(kHome, 0, 0, 0, 0, 0), trig, p, still, dg, cfg.robustness, outside);
  EXPECT_EQ(h.links[0], Length::max());
  EXPECT_EQ(h.links[1], Length::min());
  EXPECT_EQ(h.links[2], Length::max());
  EXPECT_GE(outside.count(), 3u);
}

TEST_F(LawsTest, PaperWheelLawMatchesEqs47And48) {
  Saturation sat;
  const DerivedGains dg = derive_gains(cfg, sat);
  const ref::Gains g = gains_of(cfg);
  for (int n = 0; n < 5000; ++n) {
    Configuration c;
    c.e4 = to_fixed<Length>(uni(-0.2, 0.2), "e4");
    c.D_hat = to_fixed<Length>(uni(0.3, 0.7), "D");
    c.e6 = to_fixed<Angle>(uni(-0.9, 0.9), "e6");
    const PlatformCommand p{to_fixed<Speed>(uni(-1.2, 1.2), "v"), to_fixed<Rate>(uni(-3, 3), "w")};
    const WheelParams a{to_fixed<InvLength>(uni(20, 66), "a1"), to_fixed<Ratio>(uni(2, 8), "a2")};
    const WheelParams nw = wheel_adaptation_paper({a.a1.wide().align<50>(), a.a2.wide().align<52>()}, c, p, dg, sat).params;
    ref::Tick t{};
    t.e4 = to_double(c.e4);
    t.D = to_double(c.D_hat);
    t.e6 = to_double(c.e6);
    t.vP = to_double(p.v_Pd);
    t.wP = to_double(p.omega_Pd);
    const auto expect = ref::paper_update({{}, to_double(a.a1), to_double(a.a2)}, t, g);
    // T·γP rounded to Q20 / Q28, e4·v_Pd to Q30, the mix to Q28 and ω·mix to Q24.
    const double tg1 = g.T * g.gamma_p[0], tg2 = g.T * g.gamma_p[1];
    EXPECT_NEAR(to_double(nw.a1), expect[0],
                tg1 * to_double(SpeedProduct::lsb()) + 0.24 * to_double(WheelStepGain::lsb()) + to_double(InvLength::lsb()));
    EXPECT_NEAR(to_double(nw.a2), expect[1],
                tg2 * (to_double(MixedRate::lsb()) + 3 * to_double(MixedError::lsb())) +
                    3.2 * to_double(TurnStepGain::lsb()) + to_double(Ratio::lsb()));
  }
  EXPECT_EQ(sat.count(), 0u);
}

}  // namespace
}  // namespace wmm::core::test
