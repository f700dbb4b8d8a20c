// Config validation names the bad field; an invalid Config gives zero, flagged set-points.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>

#include "support.hpp"

namespace wmm::core::test {
namespace {

TEST(ConfigValidation, PaperConfigIsValid) {
  EXPECT_EQ(validate(paper_config()), ConfigError::kOk);
  EXPECT_EQ(validate(paper_config(WheelLaw::pe)), ConfigError::kOk);
  EXPECT_STREQ(config_field_name(ConfigError::kOk), "ok");
}

TEST(ConfigValidation, EachBadFieldIsNamed) {
  struct Case {
    const char* what;
    std::function<void(Config&)> spoil;
    ConfigError expect;
    const char* name;
  };
  const Case cases[] = {
      {"zero period", [](Config& c) { c.period = Period::zero(); }, ConfigError::kPeriod, "period"},
      {"negative period", [](Config& c) { c.period = Period::from(-0.01); }, ConfigError::kPeriod, "period"},
      {"period too short", [](Config& c) { c.period = Period::from(0.0005); }, ConfigError::kPeriod, "period"},
      {"period too long", [](Config& c) { c.period = Period::from(0.6); }, ConfigError::kPeriod, "period"},
      {"k2 = 0", [](Config& c) { c.k14[1] = Gain::zero(); }, ConfigError::kGainK, "k14"},
      {"k5 < 0", [](Config& c) { c.k5 = CurvatureGain::from(-1.0); }, ConfigError::kGainK5, "k5"},
      {"k6 = 0", [](Config& c) { c.k6 = AngleGain::zero(); }, ConfigError::kGainK6, "k6"},
      {"γ3 = 0", [](Config& c) { c.gamma[2] = Gamma::zero(); }, ConfigError::kGamma, "gamma"},
      {"γ1 tiny", [](Config& c) { c.gamma[0] = Gamma::from(0.01); }, ConfigError::kGamma, "gamma"},
      {"γP2 < 0", [](Config& c) { c.gamma_p[1] = GammaP::from(-1.0); }, ConfigError::kGammaP, "gamma_p"},
      {"T·γP1 too big", [](Config& c) { c.gamma_p[0] = GammaP::from(30000.0); c.period = Period::from(0.1); },
       ConfigError::kGammaP, "gamma_p"},
      {"bad law", [](Config& c) { c.wheel_law = static_cast<WheelLaw>(7); }, ConfigError::kWheelLaw, "wheel_law"},
      {"τ = 0", [](Config& c) { c.pe.tau = TimeConstant::zero(); }, ConfigError::kPeTau, "pe.tau"},
      {"τ < T", [](Config& c) { c.pe.tau = TimeConstant::from(0.005); }, ConfigError::kPeTau, "pe.tau"},
      {"v_n = 0", [](Config& c) { c.pe.v_n = Speed::zero(); }, ConfigError::kPeVn, "pe.v_n"},
      {"λ = 0", [](Config& c) { c.pe.lambda = Gain::zero(); }, ConfigError::kPeLambda, "pe.lambda"},
      {"λT ≥ 1", [](Config& c) { c.pe.lambda = Gain::from(120.0); }, ConfigError::kPeLambda, "pe.lambda"},
      {"lo ≥ 1", [](Config& c) { c.pe.lo = Bound::from(1.0); }, ConfigError::kPeBounds, "pe.lo/pe.hi"},
      {"hi ≤ 1", [](Config& c) { c.pe.hi = Bound::from(0.9); }, ConfigError::kPeBounds, "pe.lo/pe.hi"},
      {"L̂2(0) = 0", [](Config& c) { c.initial.links[1] = Length::zero(); }, ConfigError::kInitialLinks, "initial.links"},
      {"â1(0) < 0", [](Config& c) { c.initial.a1 = InvLength::from(-37.0); }, ConfigError::kInitialA1, "initial.a1"},
      {"â2(0) = 0", [](Config& c) { c.initial.a2 = Ratio::zero(); }, ConfigError::kInitialA2, "initial.a2"},
      {"link bounds crossed", [](Config& c) { c.robustness.project_links = true; c.robustness.link_min = Length::from(0.5); c.robustness.link_max = Length::from(0.4); },
       ConfigError::kLinkBounds, "robustness.link_min/link_max"},
      {"guard threshold 0", [](Config& c) { c.robustness.singularity_guard = true; c.robustness.sin_theta2_min = Unit::zero(); },
       ConfigError::kSinTheta2Min, "robustness.sin_theta2_min"},
      {"joint limit 0", [](Config& c) { c.robustness.limit_joint_rates = true; c.robustness.joint_rate_max = Rate::zero(); },
       ConfigError::kJointRateMax, "robustness.joint_rate_max"},
      {"wheel limit < 0", [](Config& c) { c.robustness.limit_wheel_rates = true; c.robustness.wheel_rate_max = WheelRate::from(-1.0); },
       ConfigError::kWheelRateMax, "robustness.wheel_rate_max"},
  };
  for (const Case& k : cases) {
    Config c = paper_config();
    k.spoil(c);
    EXPECT_EQ(validate(c), k.expect) << k.what;
    EXPECT_STREQ(config_field_name(validate(c)), k.name) << k.what;
  }
  // Options that are off are not checked.
  Config c = paper_config();
  c.robustness.joint_rate_max = Rate::zero();
  EXPECT_EQ(validate(c), ConfigError::kOk);
}

TEST(ConfigValidation, InvalidConfigGivesZeroFlaggedOutputs) {
  Config c = paper_config();
  c.period = Period::zero();
  Controller ctl(c);
  EXPECT_EQ(ctl.config_error(), ConfigError::kPeriod);
  const Outputs o = ctl.step(inputs(kHome, 0.01, 0.01, 0.1, 0.0075, 0));
  EXPECT_EQ(o.flags, static_cast<std::uint32_t>(kFlagConfigInvalid));
  EXPECT_EQ(o.omega_rw, WheelRate::zero());
  EXPECT_EQ(o.v_P, Speed::zero());
  for (const Rate r : o.theta_dot) EXPECT_EQ(r, Rate::zero());
  EXPECT_EQ(ctl.estimates().links[0], c.initial.links[0]);
}

}  // namespace
}  // namespace wmm::core::test
