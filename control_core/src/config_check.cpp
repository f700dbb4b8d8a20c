// Config validation: the first field that is out of the range the core's formats are built for.
#include "wmm/core/interface.hpp"

namespace wmm::core {

namespace {
template <class T>
constexpr bool positive(T x) {
  return x > T::zero();
}
}  // namespace

ConfigError validate(const Config& c) {
  if (!(c.period >= Period::from(1.0 / 1024.0) && c.period <= Period::from(0.5))) return ConfigError::kPeriod;
  for (const Gain k : c.k14) {
    if (!positive(k)) return ConfigError::kGainK;
  }
  if (!positive(c.k5)) return ConfigError::kGainK5;
  if (!positive(c.k6)) return ConfigError::kGainK6;
  for (const Gamma g : c.gamma) {
    if (!(g > Gamma::from(1.0 / 16.0))) return ConfigError::kGamma;
  }
  // T·γP1 < 2048 s and T·γP2 < 8 s (their formats), checked on the exact Q46 product.
  const std::int64_t tg1 = std::int64_t{c.gamma_p[0].raw()} * c.period.raw();
  const std::int64_t tg2 = std::int64_t{c.gamma_p[1].raw()} * c.period.raw();
  if (!positive(c.gamma_p[0]) || !positive(c.gamma_p[1]) || tg1 >= (std::int64_t{2048} << 46) ||
      tg2 >= (std::int64_t{8} << 46)) {
    return ConfigError::kGammaP;
  }
  if (c.wheel_law != WheelLaw::paper && c.wheel_law != WheelLaw::pe && c.wheel_law != WheelLaw::frozen) {
    return ConfigError::kWheelLaw;
  }
  // τ > T compared at Q30 (τ is Q24, T is Q30), and τ > 1/64 s so that 1/τ fits its format.
  if (!(std::int64_t{c.pe.tau.raw()} << 6 > std::int64_t{c.period.raw()}) || !(c.pe.tau > TimeConstant::from(1.0 / 64.0))) {
    return ConfigError::kPeTau;
  }
  if (!positive(c.pe.v_n)) return ConfigError::kPeVn;
  // 0 < λT < 1 (Q24·Q30 = Q54).
  if (!positive(c.pe.lambda) || std::int64_t{c.pe.lambda.raw()} * c.period.raw() >= (std::int64_t{1} << 54)) {
    return ConfigError::kPeLambda;
  }
  if (!(c.pe.lo > Bound::from(0.25) && c.pe.lo < Bound::from(1.0) && c.pe.hi > Bound::from(1.0) &&
        c.pe.hi < Bound::from(4.0))) {
    return ConfigError::kPeBounds;
  }
  for (const Length l : c.initial.links) {
    if (!(l >= Length::from(1.0 / 32.0) && l <= Length::from(2.0))) return ConfigError::kInitialLinks;
  }
  if (!positive(c.initial.a1)) return ConfigError::kInitialA1;
  if (!positive(c.initial.a2)) return ConfigError::kInitialA2;
  const Robustness& r = c.robustness;
  if (r.project_links && !(r.link_min >= Length::from(1.0 / 32.0) && r.link_min < r.link_max &&
                           r.link_max <= Length::from(2.0))) {
    return ConfigError::kLinkBounds;
  }
  if (r.singularity_guard && !(r.sin_theta2_min > Unit::from(1.0 / 64.0) && r.sin_theta2_min < Unit::from(1.0))) {
    return ConfigError::kSinTheta2Min;
  }
  if (r.limit_joint_rates && !positive(r.joint_rate_max)) return ConfigError::kJointRateMax;
  if (r.limit_wheel_rates && !positive(r.wheel_rate_max)) return ConfigError::kWheelRateMax;
  return ConfigError::kOk;
}

const char* config_field_name(ConfigError e) {
  switch (e) {
    case ConfigError::kOk: return "ok";
    case ConfigError::kPeriod: return "period";
    case ConfigError::kGainK: return "k14";
    case ConfigError::kGainK5: return "k5";
    case ConfigError::kGainK6: return "k6";
    case ConfigError::kGamma: return "gamma";
    case ConfigError::kGammaP: return "gamma_p";
    case ConfigError::kWheelLaw: return "wheel_law";
    case ConfigError::kPeTau: return "pe.tau";
    case ConfigError::kPeVn: return "pe.v_n";
    case ConfigError::kPeLambda: return "pe.lambda";
    case ConfigError::kPeBounds: return "pe.lo/pe.hi";
    case ConfigError::kInitialLinks: return "initial.links";
    case ConfigError::kInitialA1: return "initial.a1";
    case ConfigError::kInitialA2: return "initial.a2";
    case ConfigError::kLinkBounds: return "robustness.link_min/link_max";
    case ConfigError::kSinTheta2Min: return "robustness.sin_theta2_min";
    case ConfigError::kJointRateMax: return "robustness.joint_rate_max";
    case ConfigError::kWheelRateMax: return "robustness.wheel_rate_max";
    case ConfigError::kSwitches: return "robustness switches";
  }
  return "unknown";
}

}  // namespace wmm::core
