// Public entry points of tick_geometry.hpp (the tests call the equation groups one by one).
#include "tick_geometry.hpp"

namespace wmm::core {

JointTrig joint_trig(const std::array<Angle, 3>& theta) { return tick::joint_trig(theta); }

Configuration configuration_error(const JointTrig& trig, const std::array<Length, 3>& L, Saturation& sat) {
  return tick::configuration_error(trig, L, sat);
}

JointRates joint_rates(const JointTrig& trig, const std::array<Length, 3>& L, const ArmTarget& t,
                       const Robustness& rob, Saturation& sat) {
  return tick::joint_rates(trig, L, t, rob, sat);
}

}  // namespace wmm::core
