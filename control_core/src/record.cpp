// Config and Inputs as raw words, in the order docs/core.md gives.
#include "wmm/core/record.hpp"

namespace wmm::core::record {

namespace {
// Bits of the robustness-options word.
constexpr std::int32_t kProjectLinks = 1 << 0;
constexpr std::int32_t kSingularityGuard = 1 << 1;
constexpr std::int32_t kLimitJointRates = 1 << 2;
constexpr std::int32_t kLimitWheelRates = 1 << 3;
constexpr std::int32_t kAllOptions = (1 << 4) - 1;
}  // namespace

ConfigWords encode(const Config& c) {
  const Robustness& r = c.robustness;
  const std::int32_t options = (r.project_links ? kProjectLinks : 0) | (r.singularity_guard ? kSingularityGuard : 0) |
                               (r.limit_joint_rates ? kLimitJointRates : 0) |
                               (r.limit_wheel_rates ? kLimitWheelRates : 0);
  return {c.period.raw(),      c.k14[0].raw(),        c.k14[1].raw(),        c.k14[2].raw(),
          c.k14[3].raw(),      c.k5.raw(),            c.k6.raw(),            c.gamma[0].raw(),
          c.gamma[1].raw(),    c.gamma[2].raw(),      c.gamma_p[0].raw(),    c.gamma_p[1].raw(),
          static_cast<std::int32_t>(c.wheel_law),     c.pe.tau.raw(),        c.pe.v_n.raw(),
          c.pe.lambda.raw(),   c.pe.lo.raw(),         c.pe.hi.raw(),         options,
          r.link_min.raw(),    r.link_max.raw(),      r.sin_theta2_min.raw(), r.joint_rate_max.raw(),
          r.wheel_rate_max.raw(), c.initial.links[0].raw(), c.initial.links[1].raw(), c.initial.links[2].raw(),
          c.initial.a1.raw(),  c.initial.a2.raw()};
}

bool decode(const ConfigWords& w, Config& c) {
  if (w[12] < 0 || w[12] > 2 || (w[18] & ~kAllOptions) != 0) return false;
  c.period = Period::from_raw(w[0]);
  for (std::size_t i = 0; i < 4; ++i) c.k14[i] = Gain::from_raw(w[1 + i]);
  c.k5 = CurvatureGain::from_raw(w[5]);
  c.k6 = AngleGain::from_raw(w[6]);
  for (std::size_t i = 0; i < 3; ++i) c.gamma[i] = Gamma::from_raw(w[7 + i]);
  for (std::size_t i = 0; i < 2; ++i) c.gamma_p[i] = GammaP::from_raw(w[10 + i]);
  c.wheel_law = static_cast<WheelLaw>(w[12]);
  c.pe.tau = TimeConstant::from_raw(w[13]);
  c.pe.v_n = Speed::from_raw(w[14]);
  c.pe.lambda = Gain::from_raw(w[15]);
  c.pe.lo = Bound::from_raw(w[16]);
  c.pe.hi = Bound::from_raw(w[17]);
  Robustness& r = c.robustness;
  r.project_links = (w[18] & kProjectLinks) != 0;
  r.singularity_guard = (w[18] & kSingularityGuard) != 0;
  r.limit_joint_rates = (w[18] & kLimitJointRates) != 0;
  r.limit_wheel_rates = (w[18] & kLimitWheelRates) != 0;
  r.link_min = Length::from_raw(w[19]);
  r.link_max = Length::from_raw(w[20]);
  r.sin_theta2_min = Unit::from_raw(w[21]);
  r.joint_rate_max = Rate::from_raw(w[22]);
  r.wheel_rate_max = WheelRate::from_raw(w[23]);
  for (std::size_t i = 0; i < 3; ++i) c.initial.links[i] = Length::from_raw(w[24 + i]);
  c.initial.a1 = InvLength::from_raw(w[27]);
  c.initial.a2 = Ratio::from_raw(w[28]);
  return true;
}

InputWords encode(const Inputs& in) {
  return {in.theta[0].raw(), in.theta[1].raw(), in.theta[2].raw(), in.e1.raw(),
          in.e2.raw(),       in.e3.raw(),       in.v_R.raw(),      in.omega_R.raw()};
}

Inputs decode(const InputWords& w) {
  Inputs in;
  for (std::size_t i = 0; i < 3; ++i) in.theta[i] = Angle::from_raw(w[i]);
  in.e1 = SeamError::from_raw(w[3]);
  in.e2 = SeamError::from_raw(w[4]);
  in.e3 = Angle::from_raw(w[5]);
  in.v_R = Speed::from_raw(w[6]);
  in.omega_R = Rate::from_raw(w[7]);
  return in;
}

}  // namespace wmm::core::record
