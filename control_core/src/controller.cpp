// Controller::step(): the equation groups of laws.hpp chained in the order of section 4.
#include "wmm/core/controller.hpp"

namespace wmm::core {

namespace {
template <class T>
bool clamp_symmetric(T& x, T limit) {
  const T low = T::from_raw(-limit.raw());
  if (x > limit) {
    x = limit;
    return true;
  }
  if (x < low) {
    x = low;
    return true;
  }
  return false;
}
}  // namespace

Controller::Controller(const Config& config) : config_(config), config_error_(validate(config)) {
  if (config_error_ == ConfigError::kOk) {
    Saturation sat;
    gains_ = derive_gains(config_, sat);
    pe_.configure(config_, sat);
    construction_saturations_ = sat.count();
  }
  reset();
}

void Controller::reset() {
  estimates_ = config_.initial;
  pe_.reset();
}

const Estimates& Controller::estimates() const { return estimates_; }
const Config& Controller::config() const { return config_; }

Outputs Controller::step(const Inputs& in) {
  Outputs out;
  out.used = estimates_;
  if (config_error_ != ConfigError::kOk) {
    out.flags = kFlagConfigInvalid;
    return out;
  }
  const Robustness& rob = config_.robustness;
  Saturation sat;

  // Outputs of this tick (steps 1–4) with the estimates of this tick.
  const JointTrig trig = joint_trig(in.theta);
  const Configuration conf = configuration_error(trig, estimates_.links, sat);
  const TorchCommand torch = torch_velocity(in, fx::sincos(in.e3), config_, sat);
  const PlatformCommand platform = platform_law(torch, conf, trig, config_, sat);
  const ArmTarget target = arm_target(torch, platform, conf, trig, sat);
  const JacobianInverse jinv = jacobian_inverse(trig, estimates_.links, rob, sat);
  std::array<Rate, 3> rates = joint_rates(jinv, target, sat);
  if (jinv.guarded) out.flags |= kFlagSingularityGuard;
  if (rob.limit_joint_rates) {
    bool limited = false;
    for (Rate& r : rates) limited = clamp_symmetric(r, rob.joint_rate_max) || limited;
    if (limited) out.flags |= kFlagJointRateLimited;
  }
  WheelCommand wheels = wheel_map(platform, estimates_, sat);
  if (rob.limit_wheel_rates) {
    const bool right = clamp_symmetric(wheels.right, rob.wheel_rate_max);
    const bool left = clamp_symmetric(wheels.left, rob.wheel_rate_max);
    if (right || left) out.flags |= kFlagWheelRateLimited;
  }
  out.theta_dot = rates;
  out.v_P = platform.v_Pd;
  out.omega_P = platform.omega_Pd;
  out.omega_rw = wheels.right;
  out.omega_lw = wheels.left;
  out.e4 = conf.e4;
  out.e5 = conf.e5;
  out.e6 = conf.e6;

  // Step 5: adaptation with this tick's values; the next tick sees the updated estimates.
  const LinkUpdate links = link_adaptation(estimates_.links, in, trig, platform, rates, gains_, rob, sat);
  if (links.projected) out.flags |= kFlagLinkProjected;
  switch (config_.wheel_law) {
    case WheelLaw::paper: {
      const WheelParams a = wheel_adaptation_paper({estimates_.a1, estimates_.a2}, conf, platform, gains_, sat);
      estimates_.a1 = a.a1;
      estimates_.a2 = a.a2;
      break;
    }
    case WheelLaw::pe: {
      const PeIdentifier::Result r = pe_.update(in, conf, trig, platform, sat);
      if (r.skipped) out.flags |= kFlagPeSkipped;
      if (r.projected) out.flags |= kFlagWheelProjected;
      estimates_.a1 = pe_.wheel_params().a1;
      estimates_.a2 = pe_.wheel_params().a2;
      break;
    }
    case WheelLaw::frozen:
      break;
  }
  estimates_.links = links.links;

  out.saturations = sat.count() + construction_saturations_;
  if (out.saturations != 0) out.flags |= kFlagSaturated;
  return out;
}

}  // namespace wmm::core
