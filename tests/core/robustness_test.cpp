// Robustness options: off by default (the paper law exactly), each raises its flag when it acts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support.hpp"

namespace wmm::core::test {
namespace {

Inputs near_home() { return inputs({kHome[0] + 0.1, kHome[1] - 0.1, kHome[2]}, 0.01, -0.01, 0.2, 0.0075, 0.0); }

TEST(Robustness, OffByDefaultAndNoFlags) {
  const Config c = paper_config();
  EXPECT_FALSE(c.robustness.project_links);
  EXPECT_FALSE(c.robustness.singularity_guard);
  EXPECT_FALSE(c.robustness.limit_joint_rates);
  EXPECT_FALSE(c.robustness.limit_wheel_rates);
  Controller ctl(c);
  EXPECT_EQ(ctl.step(near_home()).flags, 0u);
}

TEST(Robustness, SingularityGuardRaisesFlagAndBoundsRates) {
  Config c = paper_config();
  const Inputs singular = inputs({2.0, 0.001, 0.5}, 0.01, 0.0, 0.0, 0.0075, 0.0);
  Controller plain(c);
  const Outputs p = plain.step(singular);
  EXPECT_EQ(p.flags & kFlagSingularityGuard, 0u);
  // Without the guard the solve is exact even here (θ̇1 ≈ −2.14, θ̇2 ≈ 2.06 rad/s): nothing saturates.
  EXPECT_EQ(p.saturations, 0u);
  c.robustness.singularity_guard = true;
  Controller guarded(c);
  const Outputs o = guarded.step(singular);
  EXPECT_NE(o.flags & kFlagSingularityGuard, 0u);
  // sin θ2 = 0.001 replaced by 0.05: θ̇1 and θ̇2, which carry 1/sin θ2, shrink about 50-fold
  // (θ̇3 = φ̇ − θ̇1 − θ̇2 stays near φ̇).
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT(std::fabs(to_double(o.theta_dot[i])) * 20, std::fabs(to_double(p.theta_dot[i]))) << i;
  }
  EXPECT_EQ(guarded.step(near_home()).flags & kFlagSingularityGuard, 0u);
}

TEST(Robustness, JointRateLimitClampsAndFlags) {
  Config c = paper_config();
  c.robustness.limit_joint_rates = true;
  c.robustness.joint_rate_max = Rate::from(0.05);
  Controller ctl(c);
  const Outputs o = ctl.step(near_home());
  EXPECT_NE(o.flags & kFlagJointRateLimited, 0u);
  for (const Rate r : o.theta_dot) {
    EXPECT_LE(r, Rate::from(0.05));
    EXPECT_GE(r, Rate::from(-0.05));
  }
  c.robustness.joint_rate_max = Rate::from(30.0);
  Controller wide(c);
  EXPECT_EQ(wide.step(near_home()).flags & kFlagJointRateLimited, 0u);
}

TEST(Robustness, WheelRateLimitClampsAndFlags) {
  Config c = paper_config();
  c.robustness.limit_wheel_rates = true;
  c.robustness.wheel_rate_max = WheelRate::from(0.5);
  Controller ctl(c);
  const Outputs o = ctl.step(near_home());
  EXPECT_NE(o.flags & kFlagWheelRateLimited, 0u);
  EXPECT_LE(o.omega_rw, WheelRate::from(0.5));
  EXPECT_GE(o.omega_lw, WheelRate::from(-0.5));
  EXPECT_GE(o.omega_rw, WheelRate::from(-0.5));
  EXPECT_LE(o.omega_lw, WheelRate::from(0.5));
}

TEST(Robustness, LinkProjectionClipsAndFlags) {
  Config c = paper_config();
  c.robustness.project_links = true;
  c.robustness.link_min = Length::from(0.19499);
  c.robustness.link_max = Length::from(0.19501);
  Controller ctl(c);
  bool flagged = false;
  for (int k = 0; k < 50; ++k) {
    flagged = (ctl.step(near_home()).flags & kFlagLinkProjected) != 0 || flagged;
    for (const Length l : ctl.estimates().links) {
      EXPECT_GE(l, c.robustness.link_min);
      EXPECT_LE(l, c.robustness.link_max);
    }
  }
  EXPECT_TRUE(flagged);
  // Without the option the same ticks move L̂ outside that band.
  Controller free(paper_config());
  for (int k = 0; k < 50; ++k) (void)free.step(near_home());
  bool outside = false;
  for (const Length l : free.estimates().links) outside = outside || l < c.robustness.link_min || l > c.robustness.link_max;
  EXPECT_TRUE(outside);
}

TEST(Robustness, SaturationIsCountedAndFlagged) {
  // Far outside the envelope (seam error 0.2 m, heading error π, arm folded): outputs saturate.
  Controller ctl(paper_config());
  const Outputs o = ctl.step(inputs({0.0, 0.02, 0.0}, 0.2, 0.2, 3.1, 0.05, 0.5));
  EXPECT_GT(o.saturations, 0u);
  EXPECT_NE(o.flags & kFlagSaturated, 0u);
}

}  // namespace
}  // namespace wmm::core::test
