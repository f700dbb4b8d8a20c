#pragma once
// The application's control tick, shared by the board and the QEMU images: sensors → supervisor
// → core → actuators, and the tick's actuator frame (telemetry on the board, the answer in PIL).
#include <array>
#include <cstdint>
#include <optional>

#include "wmm/core/controller.hpp"
#include "wmm/fw/board_limits.hpp"
#include "wmm/fw/input_checks.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/hal/roles.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::fw {

// The roles one control tick drives: members seam, joints, wheels and torch.
template <class Hal>
concept TickRoles = hal::SeamSensor<decltype(Hal::seam)> && hal::JointServos<decltype(Hal::joints)> &&
                    hal::WheelDrive<decltype(Hal::wheels)> && hal::TorchOutput<decltype(Hal::torch)>;

template <TickRoles Hal, class Ctrl = core::Controller>
class ControlApp {
 public:
  ControlApp(Hal& hal, const SupervisorLimits& limits) : hal_(hal), supervisor_(limits) {}

  // (Re)creates the controller; its estimates start from config.initial.
  void configure(const core::Config& config) {
    controller_.emplace(config);
    period_ = config.period;
  }
  [[nodiscard]] bool configured() const { return controller_.has_value(); }

  // The Config frame's limits for the supervisor and the input checks (the wheel loops' encoder
  // checks are the board's to apply); never while tracking.
  void set_limits(const wire::BoardLimits& limits) {
    supervisor_.set_limits(supervisor_limits(limits));
    reach_limit_ = limits.reach_limit;
    following_limit_ = limits.following_limit;
  }

  // One control tick. status carries the requests and faults known outside (link, monitor,
  // operator); event_flags (wire::FirmwareFlag) go into this tick's frame.
  const wire::ActuatorFrame& tick(std::uint32_t tick_no, TickStatus status, std::uint32_t event_flags) {
    const hal::SeamSample reading = hal_.seam.read();
    const hal::JointReading joints = hal_.joints.read();
    status.configured = configured();
    status.sensor_valid = static_cast<std::uint8_t>((reading.valid ? wire::kValidSeam : 0u) |
                                                    (joints.valid ? wire::kValidJoints : 0u) |
                                                    (hal_.wheels.feedback_valid() ? wire::kValidEncoders : 0u));
    // An invalid reading counts as invalid, not as out of range.
    status.seam_in_range = !reading.valid || seam_in_envelope(reading);
    status.arm_in_reach = !joints.valid || arm_in_envelope(joints.theta, reach_limit_);
    status.servos_following = !was_driving_ || !joints.valid || servos_following(theta_d_, joints.theta, following_limit_);
    if (reading.valid && status.seam_in_range) {
      good_seam_ = reading;
    }
    const Command cmd = supervisor_.begin_tick(status);
    // Riding through a bad seam reading: the core sees the last good one.
    const hal::SeamSample& seam = supervisor_.riding_through() ? good_seam_ : reading;

    wire::ActuatorFrame& f = frame_;
    f = {};
    f.tick = tick_no;
    f.fw_flags = event_flags;
    if ((status.sensor_valid & wire::kValidAll) != wire::kValidAll || !status.seam_in_range) {
      f.fw_flags |= wire::kFwSensorInvalid;
    }
    core::Outputs out{};
    inputs_ = core::Inputs{joints.theta, seam.e1, seam.e2, seam.e3, seam.v_R, seam.omega_R};
    sensor_valid_ = status.sensor_valid;
    stepped_ = cmd.step_controller;
    if (cmd.step_controller) {
      out = controller_->step(inputs_);
      supervisor_.end_tick(out.flags, estimates_in_envelope(out.used));
      f.core_flags = out.flags;
      f.saturations = out.saturations;
      for (std::size_t i = 0; i < 3; ++i) f.links[i] = out.used.links[i].raw();
      f.a1 = out.used.a1.raw();
      f.a2 = out.used.a2.raw();
      f.e4 = out.e4.raw();
      f.e5 = out.e5.raw();
      f.e6 = out.e6.raw();
    }
    // end_tick may have stopped the machine: only a tick still tracking drives.
    if (cmd.drive && supervisor_.state() == State::tracking) {
      if (!was_driving_) theta_d_ = joints.theta;
      fx::Saturation sat;
      for (std::size_t i = 0; i < 3; ++i) {
        theta_d_[i] = fx::narrow<core::Angle>(theta_d_[i].wide() + (out.theta_dot[i] * period_).template align<28>(), sat);
        f.theta_dot[i] = out.theta_dot[i].raw();
      }
      hal_.joints.set_targets(theta_d_, out.theta_dot);
      hal_.wheels.set_speeds({out.omega_rw, out.omega_lw});
      hal_.torch.set(true);
      f.omega_rw = out.omega_rw.raw();
      f.omega_lw = out.omega_lw.raw();
      f.v_P = out.v_P.raw();
      f.omega_P = out.omega_P.raw();
      f.fw_flags |= wire::kFwTorchOn;
      was_driving_ = true;
    } else {
      // Safe: wheels braked, servos holding where they are, torch off.
      if (was_driving_ || !held_) theta_d_ = joints.theta;
      held_ = true;
      hal_.joints.set_targets(theta_d_, {});
      hal_.wheels.brake();
      hal_.torch.set(false);
      f.fw_flags |= wire::kFwWheelsBraked | wire::kFwServosHolding;
      was_driving_ = false;
    }
    f.state = static_cast<std::uint8_t>(supervisor_.state());
    outputs_ = out;
    return f;
  }

  // The last tick as the flight recorder logs it (wire/log.hpp): what the core saw and answered.
  [[nodiscard]] const core::Inputs& last_inputs() const { return inputs_; }
  [[nodiscard]] const core::Outputs& last_outputs() const { return outputs_; }
  [[nodiscard]] bool last_stepped() const { return stepped_; }
  [[nodiscard]] std::uint8_t last_sensor_valid() const { return sensor_valid_; }

  // Events known only after the tick ran (e.g. the tick monitor's long-tick verdict after
  // tick_finished) go into the frame before it is sent.
  void add_fw_flags(std::uint32_t flags) { frame_.fw_flags |= flags; }

  [[nodiscard]] const Supervisor& supervisor() const { return supervisor_; }
  [[nodiscard]] const wire::ActuatorFrame& frame() const { return frame_; }
  [[nodiscard]] const std::array<core::Angle, 3>& joint_targets() const { return theta_d_; }

 private:
  Hal& hal_;
  Supervisor supervisor_;
  std::optional<Ctrl> controller_;
  core::Period period_ = core::Period::from(0.01);
  core::Angle reach_limit_ = wire::BoardLimits{}.reach_limit;
  core::Angle following_limit_ = wire::BoardLimits{}.following_limit;
  std::array<core::Angle, 3> theta_d_{};
  hal::SeamSample good_seam_{};  // the last valid, in-range seam reading
  bool was_driving_ = false;
  bool held_ = false;
  wire::ActuatorFrame frame_{};
  core::Inputs inputs_{};
  core::Outputs outputs_{};
  bool stepped_ = false;
  std::uint8_t sensor_valid_ = 0;
};

}  // namespace wmm::fw
