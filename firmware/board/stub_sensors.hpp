#pragma once
// Stub backends for running the board image under QEMU (`wmm_board_stub`, docs/firmware.md):
// QEMU's netduinoplus2 models neither a seam tracker on USART2 nor encoders, PWM or ADC
// conversions, so the board image would never see valid sensors and never track. These
// stand-ins replace the seam sensor, the joint servos, the wheel encoders and the H-bridges;
// everything else (clock set-up, USART1 telemetry and operator link, SysTick pacing, wheel PI,
// supervisor, control tick, watchdog, torch pin) is the board's own code.
//
// Each stub takes the constructor arguments of the register backend it replaces (and ignores
// them), so firmware/board/main.cpp switches backends with a type alias only.
//
//   StubSeam     valid every tick; e1, e2, e3 start at the paper's offsets (5 mm, 5 mm, 15°) and
//                decay by 1/512 per control tick (τ ≈ 5 s at 10 ms) plus a slow triangle wave
//                (±0.5 mm, ±5 mrad, 1024 ticks), v_R = 7.5 mm/s (the paper's), ω_R = 0. Integer
//                arithmetic on the raw words, one step per read (= per control tick): the same
//                sequence on every run.
//   StubJoints   ideal servos: the feedback is the last position set-point, which the control
//                tick integrated from the commanded joint rates (θ_d += θ̇_d T), starting from the
//                paper's initial pose (135°, -90°, 45°); the loop is closed inside the firmware.
//   StubPwm + StubEncoders
//                a static wheel model shared by the two: each inner step (1 kHz) the
//                encoder count advances by the wheel speed the last duty gives (kRadPerSecPerDuty,
//                47.5 rad/s at the 9500 duty limit), so the wheel PI closes its loop on counts
//                that integrate the wheel-speed set-points; brake and coast stop the wheel.
#include <array>
#include <cstdint>

#include "wmm/core/types.hpp"
#include "wmm/hal/roles.hpp"
#include "wmm/hal/stm32/regs.hpp"
#include "wmm/hal/stm32/servos.hpp"
#include "wmm/hal/stm32/usart.hpp"
#include "wmm/wire/frame.hpp"

namespace wmm::board {

class StubSeam {
 public:
  StubSeam(hal::stm32::Usart<>&, std::uint32_t) {}

  hal::SeamSample read() {
    const std::int32_t tri = triangle(n_);  // -256..256
    ++n_;
    hal::SeamSample s;
    s.e1 = core::SeamError::from_raw(static_cast<std::int32_t>(e1_ + tri * kE1Wobble));
    s.e2 = core::SeamError::from_raw(static_cast<std::int32_t>(e2_ - tri * kE2Wobble));
    s.e3 = core::Angle::from_raw(static_cast<std::int32_t>(e3_ + tri * kE3Wobble));
    s.v_R = core::Speed::from(0.0075);
    s.omega_R = core::Rate::zero();
    s.valid = true;
    e1_ -= e1_ / 512;
    e2_ -= e2_ / 512;
    e3_ -= e3_ / 512;
    return s;
  }

  // The seam link's counters (Status frame): a stub has no link, so no errors.
  [[nodiscard]] const wire::DecodeErrors& errors() const { return errors_; }
  [[nodiscard]] const wire::SequenceCheck& sequence() const { return seq_; }

 private:
  // Triangle wave of period 1024 ticks between -256 and 256.
  static constexpr std::int32_t triangle(std::uint32_t n) {
    const auto p = static_cast<std::int32_t>(n % 1024u);
    return p < 512 ? p - 256 : 768 - p;
  }
  // Raw words per triangle unit: 0.5 mm and 5 mrad at the peak (256).
  static constexpr std::int64_t kE1Wobble = core::SeamError::from(0.0005).raw() / 256;
  static constexpr std::int64_t kE2Wobble = core::SeamError::from(0.0005).raw() / 256;
  static constexpr std::int64_t kE3Wobble = core::Angle::from(0.005).raw() / 256;

  std::uint32_t n_ = 0;
  std::int64_t e1_ = core::SeamError::from(0.005).raw();
  std::int64_t e2_ = core::SeamError::from(0.005).raw();
  std::int64_t e3_ = core::Angle::from(0.2617993877991494).raw();  // 15°
  wire::DecodeErrors errors_{};
  wire::SequenceCheck seq_{};
};
static_assert(hal::SeamSensor<StubSeam>);

class StubJoints {
 public:
  StubJoints(hal::stm32::TimRegs&, hal::stm32::AdcRegs&, std::uint32_t,
             const std::array<hal::stm32::ServoCalibration, 3>&) {}

  void start() {}
  void set_targets(const std::array<core::Angle, 3>& theta, const std::array<core::Rate, 3>&) { theta_ = theta; }
  hal::JointReading read() { return {theta_, true}; }

 private:
  std::array<core::Angle, 3> theta_{core::Angle::from(2.356194490192345), core::Angle::from(-1.5707963267948966),
                                    core::Angle::from(0.7853981633974483)};
};
static_assert(hal::JointServos<StubJoints>);

// The simulated wheels both stubs act on (one board, one pair of wheels).
struct StubWheelModel {
  static constexpr float kRadPerSecPerDuty = 0.005f;
  static constexpr float kCountsPerRad = 318.31f;  // the PI's default (2000 counts/rev)
  static constexpr float kDt = 0.001f;             // one inner step
  std::array<float, 2> speed{};                    // rad/s
  std::array<float, 2> position{};                 // counts, not rounded
};
inline StubWheelModel g_stub_wheels;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables): the stub plant both stub backends (PWM in, encoders out) share, as the real wheels are

class StubPwm {
 public:
  StubPwm(hal::stm32::TimRegs&, std::uint32_t, std::uint32_t) {}
  void start() {}
  void set_duty(std::size_t wheel, hal::Duty d) {
    g_stub_wheels.speed[wheel] = static_cast<float>(d) * StubWheelModel::kRadPerSecPerDuty;
  }
  void brake(std::size_t wheel) { g_stub_wheels.speed[wheel] = 0.0f; }
  void coast(std::size_t wheel) { g_stub_wheels.speed[wheel] = 0.0f; }
};
static_assert(hal::WheelPwm<StubPwm>);

class StubEncoders {
 public:
  StubEncoders(hal::stm32::TimRegs&, hal::stm32::TimRegs&, bool = true) {}
  void start() {}
  // Called once per inner step (ClosedLoopWheels::inner_step): advance by one step, then read.
  std::array<std::int32_t, 2> read() {
    std::array<std::int32_t, 2> out{};
    for (std::size_t i = 0; i < 2; ++i) {
      g_stub_wheels.position[i] += g_stub_wheels.speed[i] * StubWheelModel::kCountsPerRad * StubWheelModel::kDt;
      out[i] = static_cast<std::int32_t>(g_stub_wheels.position[i]);
    }
    return out;
  }
};
static_assert(hal::WheelEncoders<StubEncoders>);

}  // namespace wmm::board
