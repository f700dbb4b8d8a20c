#pragma once
// Wheel encoders on two 16-bit timers in encoder mode 3 (count on both edges of both inputs).
// read() extends the 16-bit counters to 32 bits by their signed difference since the last
// read, so it must run at least once per 32768 counts (at 1 kHz: 32 M counts/s).
#include <array>
#include <cstdint>

#include "wmm/hal/roles.hpp"
#include "wmm/hal/stm32/regs.hpp"
#include "wmm/hal/stm32/timer_bits.hpp"

namespace wmm::hal::stm32 {

template <class Bus = Mmio>
class QuadratureEncoders {
 public:
  // invert_left: the left wheel is mirrored, so forward turns its encoder backwards.
  QuadratureEncoders(TimRegs& right, TimRegs& left, bool invert_left = true)
      : tim_{&right, &left}, invert_{false, invert_left} {}

  void start() {
    using namespace tim_bits;
    for (std::size_t i = 0; i < 2; ++i) {
      TimRegs& t = *tim_[i];
      Bus::write(t.CR1, 0);
      Bus::write(t.SMCR, kSmcrEncoder3);
      Bus::write(t.CCMR1, kCcmr1InputTi1Ti2 | kCcmr1Filter);
      Bus::write(t.CCER, invert_[i] ? kCcerCc2p : 0u);
      Bus::write(t.ARR, 0xFFFFu);
      Bus::write(t.CNT, 0);
      Bus::write(t.CR1, kCr1Cen);
      last_[i] = 0;
      extended_[i] = 0;
    }
  }

  std::array<std::int32_t, 2> read() {
    for (std::size_t i = 0; i < 2; ++i) {
      const auto now = static_cast<std::uint16_t>(Bus::read(tim_[i]->CNT) & 0xFFFFu);
      const auto delta = static_cast<std::int16_t>(static_cast<std::uint16_t>(now - last_[i]));
      last_[i] = now;
      // Unsigned add: the 32-bit count itself wraps without undefined behaviour.
      extended_[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(extended_[i]) +
                                               static_cast<std::uint32_t>(std::int32_t{delta}));
    }
    return extended_;
  }

 private:
  std::array<TimRegs*, 2> tim_;
  std::array<bool, 2> invert_;
  std::array<std::uint16_t, 2> last_{};
  std::array<std::int32_t, 2> extended_{};
};
static_assert(hal::WheelEncoders<QuadratureEncoders<>>);

}  // namespace wmm::hal::stm32
