#pragma once
// SITL's role backends for fw::LockstepNode (host_sim/pil/src/sitl_backend.cpp): the sensors come
// in the lockstep sensor frame, as in wmm_qemu; the servo, wheel and torch commands the firmware
// gives are recorded for the host plant's actuator models.
#include <array>

#include "wmm/core/types.hpp"
#include "wmm/hal/link/host_link.hpp"
#include "wmm/hal/roles.hpp"

namespace wmm::pil {

// What the plant's actuator models receive (the SITL tick's output is built from it).
struct PlantCommands {
  std::array<core::Rate, 3> joint_rates{};
  std::array<core::WheelRate, 2> wheel_speeds{};
  bool braked = true;
  bool torch = false;
};
struct SitlJoints {
  hal::FrameJoints in;
  PlantCommands* out;
  [[nodiscard]] hal::JointReading read() const { return in.read(); }
  void set_targets(const std::array<core::Angle, 3>&, const std::array<core::Rate, 3>& rates) { out->joint_rates = rates; }
};
struct SitlWheels {
  hal::FrameWheels in;
  PlantCommands* out;
  void set_speeds(const std::array<core::WheelRate, 2>& w) {
    out->wheel_speeds = w;
    out->braked = false;
  }
  void brake() {
    out->wheel_speeds = {};
    out->braked = true;
  }
  [[nodiscard]] bool feedback_valid() const { return in.feedback_valid(); }
};
struct SitlTorch {
  PlantCommands* out;
  void set(bool on) { out->torch = on; }
};
struct SitlHal {
  hal::FrameSeam seam;
  SitlJoints joints;
  SitlWheels wheels;
  SitlTorch torch;
  SitlHal(const wire::SensorFrame& f, PlantCommands& c) : seam{&f}, joints{{&f}, &c}, wheels{{&f}, &c}, torch{&c} {}
};
static_assert(hal::JointServos<SitlJoints> && hal::WheelDrive<SitlWheels> && hal::TorchOutput<SitlTorch>);

}  // namespace wmm::pil
