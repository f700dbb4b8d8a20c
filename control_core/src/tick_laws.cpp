// Public entry points of tick_commands.hpp (the tests call the equation groups one by one).
#include "tick_commands.hpp"

namespace wmm::core {

TorchCommand torch_velocity(const Inputs& in, const SinCos& e3, const Config& cfg, Saturation& sat) {
  return tick::torch_velocity(in, e3, cfg, sat);
}

PlatformCommand platform_law(const TorchCommand& torch, const Configuration& conf, const JointTrig& trig,
                             const Config& cfg, Saturation& sat) {
  return tick::platform_law(torch, conf, trig, cfg, sat);
}

ArmTarget arm_target(const TorchCommand& torch, const PlatformCommand& platform, const Configuration& conf,
                     const JointTrig& trig, Saturation& sat) {
  return tick::arm_target(torch, platform, conf, trig, sat);
}

WheelCommand wheel_map(const PlatformCommand& platform, const Estimates& est, Saturation& sat) {
  return tick::wheel_map(platform, est, sat);
}

}  // namespace wmm::core
