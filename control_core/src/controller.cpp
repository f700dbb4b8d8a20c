// Controller::step(): the equation groups of laws.hpp chained in the order of control-law.md §4.
#include "wmm/core/controller.hpp"

#include "tick_adaptation.hpp"
#include "tick_commands.hpp"
#include "tick_geometry.hpp"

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
  for (std::size_t i = 0; i < 3; ++i) link_acc_[i] = estimates_.links[i].wide().align<59>();
  wheel_acc_ = {estimates_.a1.wide().align<50>(), estimates_.a2.wide().align<52>()};
  pe_.reset();
}

const Estimates& Controller::estimates() const { return estimates_; }
const Config& Controller::config() const { return config_; }

Outputs Controller::step(const Inputs& in) {
  if (config_error_ != ConfigError::kOk) {
    Outputs out;
    out.used = estimates_;
    out.flags = kFlagConfigInvalid;
    return out;
  }
  const Robustness& rob = config_.robustness;
  Saturation sat;
  // Built member by member at the end (no zero-fill of the whole struct first).
  const Estimates used = estimates_;
  std::uint32_t flags = 0;

  // Outputs of this tick (steps 1–4) with the estimates of this tick.
  const JointTrig trig = tick::joint_trig(in.theta);
  const Configuration conf = tick::configuration_error(trig, estimates_.links, sat);
  const TorchCommand torch = tick::torch_velocity(in, fx::sincos(in.e3), config_, sat);
  const PlatformCommand platform = tick::platform_law(torch, conf, trig, config_, sat);
  const ArmTarget target = tick::arm_target(torch, platform, conf, trig, sat);
  const JointRates solved = tick::joint_rates(trig, estimates_.links, target, rob, sat);
  std::array<Rate, 3> rates = solved.rates;
  if (solved.guarded) flags |= kFlagSingularityGuard;
  if (rob.limit_joint_rates) {
    bool limited = false;
    for (Rate& r : rates) limited = clamp_symmetric(r, rob.joint_rate_max) || limited;
    if (limited) flags |= kFlagJointRateLimited;
  }
  WheelCommand wheels = tick::wheel_map(platform, estimates_, sat);
  if (rob.limit_wheel_rates) {
    const bool right = clamp_symmetric(wheels.right, rob.wheel_rate_max);
    const bool left = clamp_symmetric(wheels.left, rob.wheel_rate_max);
    if (right || left) flags |= kFlagWheelRateLimited;
  }

  // Step 5: adaptation with this tick's values; the next tick sees the updated estimates.
  const tick::LinkStep links = tick::link_adaptation(link_acc_, in, trig, platform, rates, gains_, rob, sat);
  if (links.projected) flags |= kFlagLinkProjected;
  switch (config_.wheel_law) {
    case WheelLaw::paper: {
      const WheelParams a = tick::wheel_adaptation_paper(wheel_acc_, conf, platform, gains_, sat);
      estimates_.a1 = a.a1;
      estimates_.a2 = a.a2;
      break;
    }
    case WheelLaw::pe: {
      const PeIdentifier::Result r = pe_.update(in, conf, trig, platform, sat);
      if (r.skipped) flags |= kFlagPeSkipped;
      if (r.projected) flags |= kFlagWheelProjected;
      estimates_.a1 = pe_.wheel_params().a1;
      estimates_.a2 = pe_.wheel_params().a2;
      break;
    }
    case WheelLaw::frozen:
      break;
  }
  estimates_.links = links.links;

  const std::uint32_t saturations = sat.count() + construction_saturations_;
  if (saturations != 0) flags |= kFlagSaturated;
  return Outputs{rates, platform.v_Pd, platform.omega_Pd, wheels.right, wheels.left, conf.e4, conf.e5, conf.e6,
                 used, flags, saturations};
}

}  // namespace wmm::core
