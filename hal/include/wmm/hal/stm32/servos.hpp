#pragma once
// Joint servos: 50 Hz position pulses on TIM5 CH1..CH3 (1 µs per count) and position feedback
// from the servos' potentiometers on ADC1's injected group (channels 10..12). A conversion is
// started at the end of each read and collected at the next, so no tick waits for the ADC.
#include <array>
#include <cstdint>

#include "wmm/core/types.hpp"
#include "wmm/hal/roles.hpp"
#include "wmm/hal/stm32/regs.hpp"
#include "wmm/hal/stm32/timer_bits.hpp"

namespace wmm::hal::stm32 {

// Linear map of one joint: pulse = centre_us + (θ − θ_centre)·us_per_rad, clipped, and
// θ = θ_centre + (adc − adc_centre)·rad_per_count.
struct ServoCalibration {
  core::Angle theta_centre{};
  std::int32_t centre_us = 1500;
  std::int32_t us_per_rad = 637;  // 180° over 2000 µs
  std::int32_t min_us = 500, max_us = 2500;
  std::int32_t adc_centre = 2048;
  core::Angle rad_per_count = core::Angle::from(0.0015);
};

namespace adc_bits {
constexpr std::uint32_t kSrJeoc = 1u << 2;
constexpr std::uint32_t kCr1Scan = 1u << 8;
constexpr std::uint32_t kCr2Adon = 1u << 0, kCr2Jswstart = 1u << 22;
}  // namespace adc_bits

template <class Bus = Mmio>
class PwmServos {
 public:
  PwmServos(TimRegs& t, AdcRegs& adc, std::uint32_t timer_hz, const std::array<ServoCalibration, 3>& cal)
      : t_(t), adc_(adc), timer_hz_(timer_hz), cal_(cal) {}

  void start() {
    using namespace tim_bits;
    constexpr std::uint32_t oc = (kOcPwm1 << 4) | (1u << 3);
    Bus::write(t_.CR1, 0);
    Bus::write(t_.PSC, timer_hz_ / 1'000'000u - 1u);  // 1 µs per count
    Bus::write(t_.ARR, 20'000u - 1u);                 // 50 Hz frame
    for (std::size_t j = 0; j < 3; ++j) Bus::write(*ccr(j), static_cast<std::uint32_t>(cal_[j].centre_us));
    Bus::write(t_.CCMR1, oc | (oc << 8));
    Bus::write(t_.CCMR2, oc);
    Bus::write(t_.CCER, (1u << 0) | (1u << 4) | (1u << 8));
    Bus::write(t_.EGR, kEgrUg);
    Bus::write(t_.CR1, kCr1Arpe | kCr1Cen);
    // Injected sequence of 3: JL = 2, JSQ2..4 = channels 10, 11, 12 (3 conversions fill JSQ2..4).
    Bus::write(adc_.CR1, adc_bits::kCr1Scan);
    Bus::write(adc_.SMPR1, 0x1FFu);  // channels 10..12: 480 cycles, the servo pots are slow
    Bus::write(adc_.JSQR, (2u << 20) | (10u << 5) | (11u << 10) | (12u << 15));
    Bus::write(adc_.CR2, adc_bits::kCr2Adon);
    Bus::write(adc_.CR2, adc_bits::kCr2Adon | adc_bits::kCr2Jswstart);
  }

  // Pulse for θ_d; the rate set-point is not used by position-pulse servos.
  void set_targets(const std::array<core::Angle, 3>& theta, const std::array<core::Rate, 3>&) {
    for (std::size_t j = 0; j < 3; ++j) Bus::write(*ccr(j), static_cast<std::uint32_t>(pulse_us(j, theta[j])));
  }

  JointReading read() {
    JointReading out = last_;
    if ((Bus::read(adc_.SR) & adc_bits::kSrJeoc) != 0u) {
      const std::array<const Reg*, 3> jdr{&adc_.JDR1, &adc_.JDR2, &adc_.JDR3};
      for (std::size_t j = 0; j < 3; ++j) {
        const std::int64_t counts = std::int64_t{static_cast<std::int32_t>(Bus::read(*jdr[j]) & 0xFFFu)} -
                                    cal_[j].adc_centre;
        out.theta[j] = core::Angle::from_raw(static_cast<std::int32_t>(
            cal_[j].theta_centre.raw() + counts * cal_[j].rad_per_count.raw()));
      }
      out.valid = true;
      Bus::write(adc_.SR, 0);
      stale_ = 0;
    } else if (++stale_ > 2u) {
      out.valid = false;  // the ADC stopped converting: the reading is no longer current
    }
    last_ = out;
    Bus::write(adc_.CR2, adc_bits::kCr2Adon | adc_bits::kCr2Jswstart);
    return out;
  }

  [[nodiscard]] std::int32_t pulse_us(std::size_t j, core::Angle theta) const {
    const ServoCalibration& c = cal_[j];
    const std::int64_t d = std::int64_t{theta.raw()} - c.theta_centre.raw();  // 2^-28 rad
    std::int64_t us = c.centre_us + ((d * c.us_per_rad + (std::int64_t{1} << 27)) >> 28);
    if (us < c.min_us) us = c.min_us;
    if (us > c.max_us) us = c.max_us;
    return static_cast<std::int32_t>(us);
  }

 private:
  Reg* ccr(std::size_t j) { return j == 0 ? &t_.CCR1 : (j == 1 ? &t_.CCR2 : &t_.CCR3); }

  TimRegs& t_;
  AdcRegs& adc_;
  std::uint32_t timer_hz_;
  std::array<ServoCalibration, 3> cal_;
  JointReading last_{};
  std::uint32_t stale_ = 0;
};
static_assert(hal::JointServos<PwmServos<>>);

}  // namespace wmm::hal::stm32
