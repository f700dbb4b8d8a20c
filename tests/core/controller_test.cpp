// The whole tick: the core against the double reference run independently over thousands of
// ticks (outputs, then adaptation with this tick's values, next tick with updated estimates).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support.hpp"

namespace wmm::core::test {
namespace {

Inputs synthetic(int k) {
  const double t = 0.01 * k;
  const double d = std::exp(-t / 3.0);
  return inputs({kHome[0] + 0.08 * std::sin(0.6 * t), kHome[1] + 0.05 * std::sin(0.4 * t + 0.5),
                 kHome[2] - 0.06 * std::sin(0.3 * t)},
                0.005 * d * std::cos(0.8 * t), 0.005 * d * std::sin(1.1 * t), 0.26 * d, 0.0075,
                k < 3000 ? 0.0 : 0.05);
}

void run_against_reference(WheelLaw law) {
  const Config cfg = paper_config(law);
  Controller ctl(cfg);
  const ref::Gains g = gains_of(cfg);
  ref::Est est = est_of(cfg.initial);
  double worst_th = 0, worst_L = 0, worst_a1 = 0, worst_w = 0;
  for (int k = 0; k < 6000; ++k) {
    const Inputs in = synthetic(k);
    const Estimates used_before = ctl.estimates();
    const Outputs o = ctl.step(in);
    ASSERT_EQ(o.saturations, 0u) << "tick " << k;
    // The outputs carry the estimates this tick used, i.e. those before its update.
    ASSERT_EQ(o.used.links, used_before.links);
    ASSERT_EQ(o.used.a1, used_before.a1);
    const ref::In r = in_of(in);
    const ref::Tick t = ref::outputs(r, est, g);
    for (std::size_t i = 0; i < 3; ++i) worst_th = std::max(worst_th, std::fabs(to_double(o.theta_dot[i]) - t.thd[i]));
    worst_w = std::max(worst_w, std::fabs(to_double(o.omega_rw) - t.wr));
    // Adaptation of the reference with its own values of this tick.
    const auto L = ref::link_update(r, est, t, g, t.thd);
    if (law == WheelLaw::paper) {
      const auto a = ref::paper_update(est, t, g);
      est.a1 = a[0];
      est.a2 = a[1];
    }
    est.L = L;
    const Estimates& e = ctl.estimates();
    for (std::size_t i = 0; i < 3; ++i) worst_L = std::max(worst_L, std::fabs(to_double(e.links[i]) - est.L[i]));
    worst_a1 = std::max(worst_a1, std::fabs(to_double(e.a1) - est.a1));
    if (law == WheelLaw::frozen) {
      ASSERT_EQ(e.a1, cfg.initial.a1);
    }
  }
  std::printf("law %d, 6000 ticks, max |fixed − double|: θ̇ %.3g rad/s, ω_rw %.3g rad/s, L̂ %.3g m, â1 %.3g 1/m\n",
              static_cast<int>(law), worst_th, worst_w, worst_L, worst_a1);
  // The estimates really move in this run (else the comparison says little).
  EXPECT_GT(std::fabs(to_double(ctl.estimates().links[0]) - 0.195), 1e-5);
  // Per-tick output errors ~1e-7 relative (θ̇_d quotients, k5·e5) on |θ̇| ≤ 1 rad/s; the
  // estimates are integrated at Q59/Q50, so they carry only the per-tick rounding of their drive.
  EXPECT_LT(worst_th, 3e-7);
  EXPECT_LT(worst_w, 3e-6);
  EXPECT_LT(worst_L, 2e-8);
  EXPECT_LT(worst_a1, 2e-5);
}

TEST(Controller, PaperLawFollowsDoubleReference) { run_against_reference(WheelLaw::paper); }
TEST(Controller, FrozenLawFollowsDoubleReference) { run_against_reference(WheelLaw::frozen); }

TEST(Controller, ResetRestoresInitialEstimatesAndIsDeterministic) {
  Controller ctl(paper_config(WheelLaw::pe));
  std::array<Outputs, 200> first{};
  for (int k = 0; k < 200; ++k) first[static_cast<std::size_t>(k)] = ctl.step(synthetic(k));
  EXPECT_NE(ctl.estimates().links[0], paper_config().initial.links[0]);
  ctl.reset();
  EXPECT_EQ(ctl.estimates().links, paper_config().initial.links);
  for (int k = 0; k < 200; ++k) {
    const Outputs o = ctl.step(synthetic(k));
    const Outputs& f = first[static_cast<std::size_t>(k)];
    ASSERT_EQ(o.theta_dot, f.theta_dot);
    ASSERT_EQ(o.omega_rw, f.omega_rw);
    ASSERT_EQ(o.used.a1, f.used.a1);
    ASSERT_EQ(o.flags, f.flags);
  }
}

TEST(Controller, HomePoseOnSeamCommandsPureTracking) {
  // On the seam, at home, with exact-looking estimates: no arm motion, the platform drives at v_R.
  Config c = paper_config();
  Controller ctl(c);
  const Outputs o = ctl.step(inputs(kHome, 0, 0, 0, 0.0075, 0));
  // e4 = (L̂2 − L̂1)/√2 = 0, e5 = 0, e6 = 0 at home.
  EXPECT_NEAR(to_double(o.e4), 0.0, 2e-8);
  EXPECT_NEAR(to_double(o.e5), 0.0, 2e-8);
  EXPECT_NEAR(to_double(o.e6), 0.0, 1e-8);
  EXPECT_NEAR(to_double(o.v_P), 0.0075, 1e-8);
  EXPECT_NEAR(to_double(o.omega_P), 0.0, 1e-7);
  for (const Rate r : o.theta_dot) EXPECT_NEAR(to_double(r), 0.0, 1e-6);
  EXPECT_NEAR(to_double(o.omega_rw), 0.0075 / 0.027, 1e-6);
}

}  // namespace
}  // namespace wmm::core::test
