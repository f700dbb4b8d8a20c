#pragma once
// Two H-bridges on TIM1: right wheel IN1/IN2 on CH1/CH2, left on CH3/CH4 (sign-magnitude).
// Forward drives IN1 with the duty and holds IN2 low; brake drives both high (low-side decay
// through the bridge); coast holds both low.
#include <array>
#include <cstddef>
#include <cstdint>

#include "wmm/hal/roles.hpp"
#include "wmm/hal/stm32/regs.hpp"
#include "wmm/hal/stm32/timer_bits.hpp"

namespace wmm::hal::stm32 {

template <class Bus = Mmio>
class HBridgePwm {
 public:
  // timer_hz / pwm_hz counts per PWM period (168 MHz / 20 kHz = 8400).
  HBridgePwm(TimRegs& t, std::uint32_t timer_hz, std::uint32_t pwm_hz)
      : t_(t), top_(timer_hz / pwm_hz > 0xFFFFu ? 0xFFFFu : timer_hz / pwm_hz) {}

  void start() {
    using namespace tim_bits;
    constexpr std::uint32_t oc = (kOcPwm1 << 4) | (1u << 3);  // OCxM, OCxPE (preload)
    Bus::write(t_.CR1, 0);
    Bus::write(t_.PSC, 0);
    Bus::write(t_.ARR, top_ - 1u);
    for (Reg* c : {&t_.CCR1, &t_.CCR2, &t_.CCR3, &t_.CCR4}) Bus::write(*c, 0);  // coast
    Bus::write(t_.CCMR1, oc | (oc << 8));
    Bus::write(t_.CCMR2, oc | (oc << 8));
    Bus::write(t_.CCER, (1u << 0) | (1u << 4) | (1u << 8) | (1u << 12));  // CC1E..CC4E
    Bus::write(t_.EGR, kEgrUg);
    Bus::write(t_.BDTR, kBdtrMoe);  // advanced timer: outputs stay off without MOE
    Bus::write(t_.CR1, kCr1Arpe | kCr1Cen);
  }

  // duty in ±kDutyFull; larger magnitudes are clipped.
  void set_duty(std::size_t wheel, Duty d) {
    if (d > kDutyFull) d = kDutyFull;
    if (d < -kDutyFull) d = -kDutyFull;
    const std::uint32_t mag = static_cast<std::uint32_t>(d < 0 ? -d : d);
    // mag ≤ 10^4 and top ≤ 2^16 keep the product in 32 bits: no 64-bit division in the ISR.
    const std::uint32_t cmp = (mag * top_) / static_cast<std::uint32_t>(kDutyFull);
    set_pair(wheel, d >= 0 ? cmp : 0u, d >= 0 ? 0u : cmp);
  }
  void brake(std::size_t wheel) { set_pair(wheel, top_, top_); }
  void coast(std::size_t wheel) { set_pair(wheel, 0, 0); }

  [[nodiscard]] std::uint32_t top() const { return top_; }

 private:
  void set_pair(std::size_t wheel, std::uint32_t in1, std::uint32_t in2) {
    if (wheel == kRight) {
      Bus::write(t_.CCR1, in1);
      Bus::write(t_.CCR2, in2);
    } else {
      Bus::write(t_.CCR3, in1);
      Bus::write(t_.CCR4, in2);
    }
  }

  TimRegs& t_;
  std::uint32_t top_;
};
static_assert(hal::WheelPwm<HBridgePwm<>>);

}  // namespace wmm::hal::stm32
