#pragma once
// Board wheel drive: the control tick sets wheel-speed set-points, the inner loop (called at
// the PI's rate) closes them on the encoders through the H-bridges.
#include <array>
#include <atomic>
#include <cstdint>

#include "wmm/core/types.hpp"
#include "wmm/fw/wheel_pi.hpp"
#include "wmm/hal/roles.hpp"

namespace wmm::fw {

template <hal::WheelEncoders Enc, hal::WheelPwm Pwm>
class ClosedLoopWheels {
 public:
  ClosedLoopWheels(Enc& enc, Pwm& pwm, const WheelPiConfig& pi) : enc_(enc), pwm_(pwm), pi_{WheelSpeedPi(pi), WheelSpeedPi(pi)} {}

  void set_speeds(const std::array<core::WheelRate, 2>& w) {
    for (std::size_t i = 0; i < 2; ++i) setpoint_[i] = static_cast<float>(w[i].raw()) * kRadPerSecondPerLsb;
    braked_ = false;
  }
  void brake() { braked_ = true; }
  // From the main loop: the inner loop takes the new checks at its next step, whole (the
  // interrupt never sees a half-written set).
  void set_encoder_checks(const EncoderChecks& e) {
    checks_ready_ = false;
    std::atomic_signal_fence(std::memory_order_seq_cst);
    checks_ = e;
    std::atomic_signal_fence(std::memory_order_seq_cst);
    checks_ready_ = true;
  }
  [[nodiscard]] bool feedback_valid() const { return started_ && !pi_[0].encoder_fault() && !pi_[1].encoder_fault(); }
  // Encoder counts of the last inner step (the flight recorder's wheel_counts).
  [[nodiscard]] std::array<std::int32_t, 2> counts() const { return {last_counts_[0], last_counts_[1]}; }

  // Inner loop period: encoders → PI → duty, or brake.
  void inner_step() {
    if (checks_ready_) {
      for (WheelSpeedPi& pi : pi_) pi.set_encoder_checks(checks_);
      checks_ready_ = false;
    }
    const std::array<std::int32_t, 2> now = enc_.read();
    last_counts_[0] = now[0];
    last_counts_[1] = now[1];
    started_ = true;
    for (std::size_t i = 0; i < 2; ++i) {
      if (braked_) {
        pi_[i].reset();
        pwm_.brake(i);
      } else {
        pwm_.set_duty(i, pi_[i].update(setpoint_[i], now[i]));
      }
    }
  }

 private:
  // One lsb of core::WheelRate in rad/s (2^-kFrac: exact in float).
  static constexpr float kRadPerSecondPerLsb = 1.0f / static_cast<float>(1u << core::WheelRate::kFrac);

  Enc& enc_;
  Pwm& pwm_;
  std::array<WheelSpeedPi, 2> pi_;
  std::array<float, 2> setpoint_{};
  volatile bool braked_ = true;
  EncoderChecks checks_{};
  volatile bool checks_ready_ = false;
  bool started_ = false;
  std::array<volatile std::int32_t, 2> last_counts_{0, 0};
};

}  // namespace wmm::fw
